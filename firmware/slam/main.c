/* slam: the robot's main loop (issue 5). Both OV7720 cameras free-run; the wheel encoders latch at
 * every left-camera frame start and the firmware integrates the odometry there. When the robot has
 * moved far enough (or for the first keyframe) the latch handler arms one single-frame capture per
 * camera; the next latch, the captured frame's start, closes the motion (u_r, u_beta). With both
 * frames in DDR2: Harris left and right (RTL core, interrupt), the relaxation matcher, midpoint
 * triangulation, camera point -> (z_r, z_alpha, z_z), EKF predict and update (front-end here,
 * O(n^2) part on the EKF engine, interrupt), then a record in slam_report. Every wait is a WFI.
 * See README.md for the exchange with the VP (slam_shared.h) and the error codes. */
#include <math.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "cam_rx.h"
#include "ekf_engine.h"
#include "ekf_slam.h"
#include "encoders.h"
#include "harris.h"
#include "harris_subpixel.h"
#include "odometry.h"
#include "ov7720.h"
#include "plic.h"
#include "rvp_address_map.h"
#include "rvp_csr.h"
#include "rvp_encoders_regs.h"
#include "rvp_mmio.h"
#include "sccb.h"
#include "simctl.h"
#include "slam_shared.h"
#include "slam_telemetry.h"
#include "overlay.h"
#include "stereo_match.h"
#include "trap.h"
#include "triangulate.h"

#define MAX_WIDTH 640u
#define MAX_HEIGHT 480u
#define CORNER_CAPACITY STEREO_MAX_CORNERS /* the matcher takes no more per image */
#define MAX_OBSERVATIONS STEREO_MAX_CORNERS

/* Filled by the VP before the CPU starts: in .data (crt0 zeroes .bss, and would wipe it). */
__attribute__((section(".data.slam_params"), used)) struct slam_params slam_params;
/* Read by the VP when the run ends (DDR2: about 160 KiB). */
/* harris.subpixel != off: the core writes its corner map here and the CPU refines each corner on it.
 * Defined first: GCC lays these out last, so the thesis path's buffers keep their DDR2 addresses. */
static int32_t harris_map[MAX_WIDTH * MAX_HEIGHT] RVP_DDR2;
static rvp_harris_subpixel_offset corner_offsets[2][CORNER_CAPACITY] RVP_DDR2;
struct slam_report slam_report RVP_DDR2;

static uint16_t frames[2][RVP_CAM_RX_MAX_BUFFERS][MAX_WIDTH * MAX_HEIGHT] RVP_DDR2;
static uint8_t harris_store[MAX_WIDTH * MAX_HEIGHT * 6u] RVP_DDR2;
static rvp_harris_corner corners[2][CORNER_CAPACITY] RVP_DDR2;
static struct stereo_match_workspace match_workspace RVP_DDR2;
static struct stereo_match matches[MAX_OBSERVATIONS] RVP_DDR2;
static struct ekf_slam_observation observations[MAX_OBSERVATIONS] RVP_DDR2;
static uint32_t observation_match[MAX_OBSERVATIONS] RVP_DDR2; /* index into matches[] */
static struct ekf_slam_outcome outcomes[MAX_OBSERVATIONS] RVP_DDR2;
/* The EKF store when ekf.sigma = ddr2 (capacity 303: 185,436 bytes). */
static uint32_t ddr2_state_store[3u + 3u * SLAM_MAX_LANDMARKS +
                                 (3u + 3u * SLAM_MAX_LANDMARKS) * (4u + 3u * SLAM_MAX_LANDMARKS) / 2u] RVP_DDR2;

static struct ekf_slam ekf;
static rvp_odometry odometry;
static uint64_t main_wfi_ns;
static uint32_t keyframe_engine_cycles;

static rvp_cam_rx_channel cameras[2] = RVP_CAM_RX_CHANNELS;

/* The keyframe cycle, advanced by the latch handler (IDLE -> ARMED -> CAPTURING) and by main
 * (CAPTURING -> PROCESSING -> IDLE). */
enum keyframe_state { KF_IDLE, KF_ARMED, KF_CAPTURING, KF_PROCESSING };
static volatile enum keyframe_state kf_state = KF_IDLE;
static volatile uint32_t capture_target[2];    /* frames_done each camera must reach */
static volatile uint32_t capture_drop_seen[2]; /* dropped count when the capture was armed */
static volatile rvp_odometry_motion kf_motion;
static volatile int32_t kf_encoder_left, kf_encoder_right;
static uint32_t previous_left, previous_right; /* counts at the last latch (0 at reset: t = 0) */
static volatile uint32_t keyframes_started;

static void fail(int32_t status, int32_t detail, const char* what) {
    slam_report.status = status;
    slam_report.error_detail = detail;
    printf("slam: %s (status %ld, detail %ld)\n", what, (long)status, (long)detail);
}

/* Sleeps until `ready()` holds; interrupts are off while it is tested so no wake-up is lost. */
static void wait_until(bool (*ready)(void)) {
    for (;;) {
        rvp_interrupts_disable();
        if (ready()) break;
        const uint64_t asleep = rvp_simctl_time_ns();
        rvp_wait_for_interrupt();
        main_wfi_ns += rvp_simctl_time_ns() - asleep;
        rvp_interrupts_enable();
        slam_telemetry_poll(); /* image requests and chunks while the robot waits */
    }
    rvp_interrupts_enable();
}

static void on_frame(uint32_t source) { rvp_cam_rx_count_status(source == cameras[0].irq ? &cameras[0] : &cameras[1]); }

static bool keyframe_due(void) {
    if (keyframes_started == 0) return true;
    const float distance = sqrtf(odometry.x * odometry.x + odometry.y * odometry.y);
    const float turn = fabsf(odometry.heading);
    if (slam_params.keyframe_distance_mm <= 0.0f && slam_params.keyframe_angle_rad <= 0.0f)
        return true; /* both 0: every frame the CPU can take */
    return distance > slam_params.keyframe_distance_mm || turn > slam_params.keyframe_angle_rad;
}

/* Left-camera frame start: integrate the odometry, arm or close a keyframe. */
static void on_latch(uint32_t source) {
    (void)source;
    const uint32_t status = rvp_encoders_take_status();
    if (status & ENCODERS_STATUS_OVERRUN_MASK) slam_report.latch_overruns++;
    if (!(status & ENCODERS_STATUS_LATCHED_MASK)) return;
    const rvp_encoders_sample s = rvp_encoders_read_latched();
    rvp_odometry_add(&odometry, rvp_encoders_delta(s.left, previous_left), rvp_encoders_delta(s.right, previous_right));
    previous_left = s.left;
    previous_right = s.right;
    slam_report.frames_seen++;
    if (kf_state == KF_ARMED) {
        /* This frame is the captured one: its start closes the motion. */
        const rvp_odometry_motion m = rvp_odometry_take(&odometry);
        kf_motion.u_r = m.u_r;
        kf_motion.u_beta = m.u_beta;
        kf_encoder_left = (int32_t)s.left;
        kf_encoder_right = (int32_t)s.right;
        kf_state = KF_CAPTURING;
        rvp_simctl_phase(SLAM_PHASE_CAPTURE);
    } else if (kf_state == KF_IDLE && keyframe_due()) {
        /* Capture from the next frame start on, one frame each. */
        for (unsigned i = 0; i < 2; ++i) {
            capture_target[i] = cameras[i].frames_done + 1u;
            capture_drop_seen[i] = cameras[i].dropped;
            rvp_cam_rx_start(cameras[i].base, true, true);
        }
        keyframes_started++;
        kf_state = KF_ARMED;
    }
}

static void on_harris(uint32_t source) {
    (void)source;
    rvp_harris_on_interrupt();
}

/* Both frames of the armed keyframe are in DDR2, or a camera dropped or faulted. */
static bool capture_settled(void) {
    if (kf_state != KF_CAPTURING) return false;
    for (unsigned i = 0; i < 2; ++i)
        if (cameras[i].errors || cameras[i].dropped != capture_drop_seen[i]) return true;
    for (unsigned i = 0; i < 2; ++i)
        if (cameras[i].frames_done < capture_target[i]) return false;
    return true;
}

static int engine_backend(void* context, const struct ekf_slam_engine_command* command) {
    (void)context;
    if (command->capacity != slam_report.state_capacity) return -1;
    rvp_ekf_engine_op op;
    op.op = command->op;
    op.size = command->size;
    op.slot = command->slot;
    memcpy(op.m, command->m, sizeof op.m);
    memcpy(op.psi_inv, command->psi_inv, sizeof op.psi_inv);
    memcpy(op.nu, command->nu, sizeof op.nu);
    const int result = rvp_ekf_engine_run(&op);
    keyframe_engine_cycles += rvp_ekf_engine_last_cycles();
    return result;
}

/* slam.accelerate = association: the front-end's rows to the unit's table, ASSOCIATE, its result. */
static void unit_load_row(void* context, uint32_t slot, const struct ekf_slam_association_row* row) {
    (void)context;
    rvp_ekf_assoc_load_row(slot, row->h, row->nu, row->skip != 0);
}

static int unit_associate(void* context, uint32_t capacity, uint32_t size, const float q_diag[3],
                          struct ekf_slam_association_result* result) {
    (void)context;
    if (capacity != slam_report.state_capacity) return -1;
    rvp_ekf_assoc_result r;
    const int status = rvp_ekf_assoc_run(size, q_diag, &r);
    keyframe_engine_cycles += rvp_ekf_engine_last_cycles();
    if (status != 0) return status;
    result->best = r.best;
    result->second = r.second;
    result->best_pi = r.best_pi;
    result->second_pi = r.second_pi;
    memcpy(result->best_psi_inv, r.best_psi_inv, sizeof result->best_psi_inv);
    return 0;
}

static int check_params(const struct slam_params* p) {
    if (p->magic != SLAM_PARAMS_MAGIC) return -1;
    if (p->width == 0 || p->width > MAX_WIDTH || p->height == 0 || p->height > MAX_HEIGHT) return -2;
    if (p->fps == 0 || p->xclk_hz == 0) return -3;
    if (p->max_landmarks == 0 || p->max_landmarks > SLAM_MAX_LANDMARKS) return -4;
    if (!(p->keyframe_distance_mm >= 0.0f) || !(p->keyframe_angle_rad >= 0.0f)) return -5;
    if (p->undistort_iterations == 0 || p->undistort_iterations > 1000u) return -6;
    if (p->harris_subpixel > RVP_HARRIS_SUBPIXEL_CENTROID) return -9;
    if (p->accelerate > SLAM_ACCELERATE_ASSOCIATION) return -10;
    int32_t which = 0;
    if (stereo_match_validate(&p->matcher, &which) != STEREO_OK) return -100 - which;
    return 0;
}

static void set_up_ekf(void) {
    const struct slam_params* p = &slam_params;
    const struct ekf_slam_config config = {p->max_landmarks,
                                           p->parametrisation,
                                           p->gate,
                                           p->new_landmark_threshold,
                                           p->k1,
                                           p->k2,
                                           p->k3,
                                           p->k4,
                                           p->sigma_range_mm,
                                           p->sigma_bearing_rad,
                                           p->sigma_height_mm,
                                           p->cell_range_mm,
                                           p->cell_height_mm,
                                           p->cell_angle_deg};
    const uint32_t capacity = 3u + 3u * p->max_landmarks;
    uint32_t* store = p->state_in_bram ? (uint32_t*)(uintptr_t)RVP_EKF_BRAM_BASE : ddr2_state_store;
    slam_report.state_addr = (uint32_t)(uintptr_t)store;
    slam_report.state_capacity = capacity;
    const struct ekf_slam_engine engine = {engine_backend, NULL};
    const char* bad = NULL;
    if (ekf_slam_store_words(capacity) * 4u > (p->state_in_bram ? RVP_EKF_BRAM_SIZE : sizeof ddr2_state_store)) {
        fail(SLAM_ERR_PARAMS, (int32_t)capacity, "EKF store does not fit its memory");
        return;
    }
    if (ekf_slam_init(&ekf, &config, store, engine, &bad) != EKF_SLAM_OK) {
        printf("slam: slam_params.%s\n", bad);
        fail(SLAM_ERR_PARAMS, -7, "EKF parameters out of range");
        return;
    }
    if (rvp_ekf_engine_init((uintptr_t)store, capacity, 1) != 0)
        fail(SLAM_ERR_ENGINE, 0, "cannot attach the EKF engine interrupt");
    if (p->accelerate == SLAM_ACCELERATE_ASSOCIATION)
        ekf_slam_set_associator(&ekf, (struct ekf_slam_associator){unit_load_row, unit_associate, NULL});
}

static int set_up_devices(void) {
    const struct slam_params* p = &slam_params;
    rvp_trap_install(RVP_MTVEC_VECTORED);
    rvp_plic_set_threshold(0);
    rvp_trap_set_interrupt_handler(RVP_IRQ_MACHINE_EXTERNAL, rvp_plic_dispatch);
    /* The latch handler arms captures at a frame start: highest priority. */
    if (rvp_sccb_use_interrupt(1) != 0 || rvp_plic_attach(RVP_HARRIS_IRQ, 3, on_harris) != 0 ||
        rvp_plic_attach(RVP_ENCODERS_IRQ, 5, on_latch) != 0) {
        fail(SLAM_ERR_CAMERA, 0, "cannot attach interrupts");
        return -1;
    }
    rvp_interrupts_enable();
    for (unsigned i = 0; i < 2; ++i) {
        uint8_t pid = 0, ver = 0;
        if (rvp_ov7720_probe(cameras[i].sccb_bus, &pid, &ver) != 0) {
            fail(SLAM_ERR_CAMERA, (int32_t)i, "camera probe failed");
            return -1;
        }
    }
    /* A camera's frame timing starts at its reset. Right first, then left, back to back: the right
     * camera's frames then start 1.4 ms (one reset and its settling) before the left's, so a capture
     * armed at a left frame start takes the right frame of the same (next) stereo pair. */
    for (int i = 1; i >= 0; --i) {
        if (rvp_ov7720_reset(cameras[i].sccb_bus) != 0) {
            fail(SLAM_ERR_CAMERA, i, "camera reset failed");
            return -1;
        }
    }
    for (int i = 1; i >= 0; --i) {
        uint32_t pclk = 0;
        if (rvp_ov7720_configure_rgb555_vga(cameras[i].sccb_bus, p->xclk_hz, p->fps, false, &pclk) != 0) {
            fail(SLAM_ERR_CAMERA, i, "camera configuration failed");
            return -1;
        }
    }
    for (unsigned i = 0; i < 2; ++i) {
        rvp_cam_rx_channel* c = &cameras[i];
        const unsigned ring_size = rvp_cam_rx_ring_size(c->base);
        const void* ring[RVP_CAM_RX_MAX_BUFFERS];
        for (unsigned b = 0; b < ring_size && b < RVP_CAM_RX_MAX_BUFFERS; ++b) ring[b] = frames[i][b];
        if (ring_size == 0 || ring_size > RVP_CAM_RX_MAX_BUFFERS ||
            rvp_cam_rx_set_buffers(c->base, ring, ring_size, p->width * 2u) != 0 ||
            rvp_plic_attach(c->irq, 4, on_frame) != 0) {
            fail(SLAM_ERR_CAMERA, (int32_t)i, "cannot set up the capture");
            return -1;
        }
    }
    if (rvp_odometry_init(&odometry, p->counts_per_rev, p->wheel_radius_mm, p->wheel_separation_mm) != 0) {
        fail(SLAM_ERR_PARAMS, -8, "encoder geometry out of range");
        return -1;
    }
    set_up_ekf();
    if (slam_report.status < 0) return -1;
    rvp_encoders_configure(RVP_ENCODERS_LATCH_ON_FRAME, 0, true);
    return 0;
}

static bool harris_done(void) { return rvp_harris_done(); }

/* Harris on one captured frame, then the sub-pixel stage on its corner map; returns the corner
 * count or -1. */
static int32_t find_corners(unsigned i) {
    const bool subpixel = slam_params.harris_subpixel != RVP_HARRIS_SUBPIXEL_OFF;
    const rvp_harris_buffers buffers = {(uintptr_t)harris_store, subpixel ? (uintptr_t)harris_map : 0u, corners[i],
                                        CORNER_CAPACITY};
    rvp_harris_init(&buffers, slam_params.width, slam_params.height);
    if (rvp_harris_start((uintptr_t)frames[i][cameras[i].last_buffer]) != 0) {
        fail(SLAM_ERR_HARRIS, (int32_t)i, "Harris core busy");
        return -1;
    }
    wait_until(harris_done);
    if (rvp_harris_failed()) {
        fail(SLAM_ERR_HARRIS, (int32_t)i, "Harris core refused the run");
        return -1;
    }
    const uint32_t found = rvp_harris_corner_count();
    const uint32_t count = found < CORNER_CAPACITY ? found : CORNER_CAPACITY;
    if (subpixel) {
        const uint32_t window = rvp_harris_nms_window();
        for (uint32_t c = 0; c < count; ++c)
            corner_offsets[i][c] =
                rvp_harris_refine_corner(harris_map, slam_params.width, slam_params.height, window,
                                         slam_params.harris_subpixel, corners[i][c].x, corners[i][c].y);
    }
    return (int32_t)count;
}

/* Corner c of camera i for triangulation and the report: sub-pixel, or (off) the integer pixel. */
static float corner_x(unsigned i, uint32_t c) {
    const float x = (float)corners[i][c].x;
    if (slam_params.harris_subpixel == RVP_HARRIS_SUBPIXEL_OFF) return x;
    return x + (float)corner_offsets[i][c].dx / (float)RVP_HARRIS_SUBPIXEL_UNITS;
}
static float corner_y(unsigned i, uint32_t c) {
    const float y = (float)corners[i][c].y;
    if (slam_params.harris_subpixel == RVP_HARRIS_SUBPIXEL_OFF) return y;
    return y + (float)corner_offsets[i][c].dy / (float)RVP_HARRIS_SUBPIXEL_UNITS;
}

/* A keyframe stage ends: its time for the record, and the next stage's name for the VP's trace
 * (simctl PHASE; NULL ends the keyframe). */
static uint64_t stage_done(const char* next_phase) {
    rvp_simctl_phase(next_phase);
    return rvp_simctl_time_ns();
}

/* Matches and triangulates; returns the observation count (0 when the matcher refused). */
static uint32_t observe(const uint32_t corner_count[2], struct slam_frame_record* rec) {
    const struct slam_params* p = &slam_params;
    const struct stereo_frame left = {(const uint8_t*)frames[0][cameras[0].last_buffer], (uint16_t)p->width,
                                      (uint16_t)p->height};
    const struct stereo_frame right = {(const uint8_t*)frames[1][cameras[1].last_buffer], (uint16_t)p->width,
                                       (uint16_t)p->height};
    struct stereo_match_result result;
    /* rvp_harris_corner and stereo_corner are the same 8-byte record. */
    const int status = stereo_match_corners(&left, &right, (const struct stereo_corner*)corners[0], corner_count[0],
                                            (const struct stereo_corner*)corners[1], corner_count[1], &p->matcher,
                                            &p->rig, &match_workspace, matches, MAX_OBSERVATIONS, &result);
    rec->t_matched_ns = stage_done(SLAM_PHASE_TRIANGULATE);
    if (status != STEREO_OK) {
        slam_report.matcher_failures++;
        printf("slam: keyframe %lu: matcher: %s\n", (unsigned long)slam_report.keyframes,
               stereo_match_status_text(status));
        rec->t_triangulated_ns = stage_done(SLAM_PHASE_PREDICT);
        return 0;
    }
    rec->matches = result.count;
    uint32_t count = 0;
    for (uint32_t m = 0; m < result.count; ++m) {
        const uint32_t l = matches[m].left, r = matches[m].right;
        struct stereo_point point;
        if (!stereo_triangulate_pixels(&p->rig, corner_x(0, l), corner_y(0, l), corner_x(1, r), corner_y(1, r),
                                       (int)p->undistort_iterations, &point))
            continue;
        const struct ekf_slam_observation z = ekf_slam_camera_point_to_observation(
            point.x, point.y, point.z, p->camera_forward_mm, p->camera_left_mm, p->camera_height_mm);
        if (!isfinite(z.z_r) || !isfinite(z.z_alpha) || !isfinite(z.z_z)) continue;
        observations[count] = z;
        observation_match[count] = m;
        count++;
    }
    rec->t_triangulated_ns = stage_done(SLAM_PHASE_PREDICT);
    return count;
}

static struct slam_overlay_keyframe overlay_view;

/* One keyframe from the captured pair to its record; 0, or -1 after fail(). */
static int process_keyframe(void) {
    const uint32_t k = slam_report.keyframes;
    struct slam_frame_record scratch;
    struct slam_frame_record* rec = k < SLAM_MAX_FRAMES ? &slam_report.frames[k] : &scratch;
    memset(rec, 0, sizeof *rec);
    rec->t_captured_ns = stage_done(SLAM_PHASE_HARRIS_LEFT);
    rec->left_frame = rvp_cam_rx_read(cameras[0].base, CAM_RX_FRAME_COUNT);
    rec->right_frame = rvp_cam_rx_read(cameras[1].base, CAM_RX_FRAME_COUNT);
    rec->u_r = kf_motion.u_r;
    rec->u_beta = kf_motion.u_beta;
    rec->encoder_left = kf_encoder_left;
    rec->encoder_right = kf_encoder_right;
    keyframe_engine_cycles = 0;

    bool dropped = false;
    for (unsigned i = 0; i < 2; ++i) {
        if (cameras[i].errors) {
            fail(SLAM_ERR_CAMERA, (int32_t)rvp_cam_rx_read(cameras[i].base, CAM_RX_ERROR_CODE), "capture error");
            return -1;
        }
        dropped = dropped || cameras[i].dropped != capture_drop_seen[i] || cameras[i].frames_done < capture_target[i];
    }
    uint32_t count = 0;
    if (dropped) {
        /* Keep the pose consistent with the odometry: predict only. */
        slam_report.capture_drops++;
        for (unsigned i = 0; i < 2; ++i) rvp_cam_rx_stop(cameras[i].base);
        rec->t_corners_ns = rec->t_matched_ns = rec->t_triangulated_ns = stage_done(SLAM_PHASE_PREDICT);
    } else {
        uint32_t corner_count[2];
        for (unsigned i = 0; i < 2; ++i) {
            if (i == 1) rvp_simctl_phase(SLAM_PHASE_HARRIS_RIGHT);
            const int32_t n = find_corners(i);
            if (n < 0) return -1;
            corner_count[i] = (uint32_t)n;
        }
        rec->corners_left = corner_count[0];
        rec->corners_right = corner_count[1];
        rec->t_corners_ns = stage_done(SLAM_PHASE_MATCH);
        count = observe(corner_count, rec);
    }
    rec->observations = count;

    if (ekf_slam_predict(&ekf, rec->u_r, rec->u_beta) != EKF_SLAM_OK) {
        fail(SLAM_ERR_ENGINE, (int32_t)rvp_ekf_engine_error_addr(), "EKF predict failed");
        return -1;
    }
    rec->t_predicted_ns = stage_done(SLAM_PHASE_UPDATE);
    const struct ekf_slam_stats before = ekf.stats;
    const int status = ekf_slam_update(&ekf, observations, count, outcomes, NULL);
    if (status != EKF_SLAM_OK) {
        fail(SLAM_ERR_ENGINE, (int32_t)rvp_ekf_engine_error_addr(), "EKF update failed");
        return -1;
    }
    rec->t_updated_ns = stage_done(NULL);

    rec->matched = ekf.stats.matched - before.matched;
    rec->added = ekf.stats.added - before.added;
    rec->dropped_ambiguous = ekf.stats.dropped_ambiguous - before.dropped_ambiguous;
    rec->dropped_by_cell = ekf.stats.dropped_by_cell - before.dropped_by_cell;
    rec->dropped_full = ekf.stats.dropped_full - before.dropped_full;
    rec->dropped_degenerate = ekf.stats.dropped_degenerate - before.dropped_degenerate;
    rec->landmarks = ekf.landmark_count;
    rec->engine_cycles = keyframe_engine_cycles;
    for (uint32_t i = 0; i < 3u; ++i) rec->pose[i] = ekf_slam_mean(&ekf, i);
    uint32_t e = 0;
    for (uint32_t r = 0; r < 3u; ++r)
        for (uint32_t c = r; c < 3u; ++c) rec->pose_cov[e++] = ekf_slam_sigma(&ekf, r, c);

    for (uint32_t j = 0; j < count; ++j)
        if (outcomes[j].kind == EKF_SLAM_NEW) {
            struct slam_landmark_record* lm = &slam_report.landmarks[outcomes[j].landmark];
            const uint32_t left = matches[observation_match[j]].left;
            lm->first_keyframe = k;
            lm->first_left_px[0] = corner_x(0, left);
            lm->first_left_px[1] = corner_y(0, left);
        }
    for (uint32_t s = 0; s < ekf.landmark_count; ++s) slam_report.landmarks[s].updates = ekf.updates[s];
    slam_report.landmark_count = ekf.landmark_count;
    slam_report.state_full_drops = ekf.stats.dropped_full;
    slam_report.keyframes = k + 1u;
    slam_report.wfi_ns = main_wfi_ns + rvp_ekf_engine_wfi_ns();
    /* What the monitor will show, drawn by the main loop once the next keyframe can be armed. */
    const struct slam_overlay_keyframe view = {(const uint8_t*)frames[0][cameras[0].last_buffer],
                                               (const uint8_t*)frames[1][cameras[1].last_buffer],
                                               slam_params.width,
                                               slam_params.height,
                                               {corners[0], corners[1]},
                                               {rec->corners_left, rec->corners_right},
                                               matches,
                                               rec->matches,
                                               &ekf};
    overlay_view = view;
    slam_telemetry_keyframe(k, rec, &ekf, frames[0][cameras[0].last_buffer], frames[1][cameras[1].last_buffer]);
    return 0;
}

static void print_summary(void) {
    const float* pose =
        slam_report.keyframes
            ? slam_report
                  .frames[(slam_report.keyframes < SLAM_MAX_FRAMES ? slam_report.keyframes : SLAM_MAX_FRAMES) - 1u]
                  .pose
            : NULL;
    printf("slam: %lu keyframes of %lu frames, %lu landmarks (%lu dropped: state full), %lu matched, %lu new\n",
           (unsigned long)slam_report.keyframes, (unsigned long)slam_report.frames_seen,
           (unsigned long)slam_report.landmark_count, (unsigned long)slam_report.state_full_drops,
           (unsigned long)ekf.stats.matched, (unsigned long)ekf.stats.added);
    if (pose)
        printf("slam: pose r=%ld mm alpha=%ld mrad beta=%ld mrad; engine %lu cycles; WFI %lu us\n",
               (long)lroundf(pose[0]), (long)lroundf(pose[1] * 1000.0f), (long)lroundf(pose[2] * 1000.0f),
               (unsigned long)rvp_ekf_engine_total_cycles(), (unsigned long)(slam_report.wfi_ns / 1000u));
}

/* slam_params.stop_after_ns has passed: the scenario's drive is over. Checked at every wake-up (the
 * encoder latch interrupts at the frame rate), so the run ends even when the robot stands still. */
static bool run_time_over(void) {
    return slam_params.stop_after_ns != 0 && rvp_simctl_time_ns() >= slam_params.stop_after_ns;
}

static bool keyframe_captured(void) { return capture_settled() || slam_report.status < 0 || run_time_over(); }

int main(void) {
    memset(&slam_report, 0, offsetof(struct slam_report, frames));
    slam_report.magic = SLAM_REPORT_MAGIC;
    const int param_check = check_params(&slam_params);
    if (param_check != 0) {
        fail(SLAM_ERR_PARAMS, param_check, "slam_params not filled or out of range");
        return 1;
    }
    if (set_up_devices() != 0) return 2;
    if (slam_params.monitor) slam_overlay_start(); /* without a monitor the robot runs on */
    slam_telemetry_init();                         /* without xbee_host.enable the link stays off */

    for (;;) {
        wait_until(keyframe_captured);
        if (!capture_settled() && slam_report.status >= 0)
            break; /* run time over while no keyframe was being captured */
        kf_state = KF_PROCESSING;
        if (process_keyframe() != 0) break;
        if ((slam_params.keyframes > 0 && slam_report.keyframes >= slam_params.keyframes) || run_time_over()) break;
        kf_state = KF_IDLE;
        slam_overlay_keyframe(&overlay_view); /* the monitor shows this keyframe (at most 1 Hz) */
    }
    rvp_encoders_configure(RVP_ENCODERS_LATCH_ON_WRITE, 0, false);
    for (unsigned i = 0; i < 2; ++i) rvp_cam_rx_stop(cameras[i].base);
    if (slam_report.status < 0) return 3;
    slam_report.wfi_ns = main_wfi_ns + rvp_ekf_engine_wfi_ns();
    slam_report.status = 1;
    print_summary();
    return 0;
}
