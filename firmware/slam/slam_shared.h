/* What the SLAM firmware (firmware/slam) and the VP exchange through memory, as C structs both
 * compile (RV32 ilp32f and x86-64 lay them out alike: 4- and 8-byte fields only, 8-byte ones
 * naturally aligned).
 * - `slam_params`: the VP fills the ELF symbol of that name from the scenario before the CPU starts
 *   (keys of models ekf, matcher, encoders and the stereo calibration), so one firmware serves every
 *   scenario and the estimates use exactly the scenario's parameters.
 * - `slam_report`: the firmware writes its per-keyframe records and its map there; the VP reads the
 *   ELF symbol of that name when the run ends and compares them with the ground truth. */
#ifndef SLAM_SHARED_H
#define SLAM_SHARED_H

#include <stdint.h>

#include "../common/shared_layout.h"
#include "stereo_match.h"
#include "triangulate.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SLAM_PARAMS_MAGIC 0x534C4D50u /* "SLMP": the VP filled the block */
#define SLAM_REPORT_MAGIC 0x534C4D52u /* "SLMR" */
#define SLAM_MAX_LANDMARKS 100u       /* the firmware's capacity; ekf.max_landmarks may not exceed it */
#define SLAM_MAX_FRAMES 1024u         /* keyframe records kept; later keyframes are counted only */

enum slam_parametrisation { SLAM_CYLINDRICAL = 0, SLAM_CARTESIAN = 1 };

struct slam_params {
    uint32_t magic;
    uint32_t keyframes;         /* keyframes to process, then exit 0; 0 = run until the time limit */
    float keyframe_distance_mm; /* a frame becomes a keyframe when odometry since the last one */
    float keyframe_angle_rad;   /* exceeds either (both 0: every frame the CPU can take) */
    /* model ekf (rtl/ekf/ref/ekf_keys.cpp); landmark_init is inverse_jacobian */
    uint32_t max_landmarks;
    uint32_t parametrisation; /* enum slam_parametrisation */
    float gate, new_landmark_threshold;
    float k1, k2, k3, k4;
    float sigma_range_mm, sigma_bearing_rad, sigma_height_mm;
    float cell_range_mm, cell_height_mm, cell_angle_deg;
    float camera_forward_mm, camera_left_mm, camera_height_mm;
    uint32_t state_in_bram; /* ekf.sigma: 1 = the store in EKF_BRAM, 0 = in DDR2 */
    /* model encoders */
    uint32_t counts_per_rev;
    float wheel_radius_mm, wheel_separation_mm;
    /* models matcher and stereo */
    struct stereo_match_params matcher;
    struct stereo_rig rig;
    uint32_t undistort_iterations;
    /* cameras: frame size and the XCLK the firmware programs the PLL for */
    uint32_t width, height, fps, xclk_hz;
    uint64_t stop_after_ns;   /* exit 0 at the first keyframe decision after this simulated time (0: never) */
    uint32_t monitor;         /* 1: draw the DVI monitor picture (CH7301C + scan-out); 0: no DVI at all */
    uint32_t harris_subpixel; /* harris.subpixel: enum rvp_harris_subpixel_mode (0 = off, the thesis) */
    uint32_t accelerate;      /* slam.accelerate: enum slam_accelerate (0 = none, the thesis) */
};

/* What the firmware hands to hardware (slam.accelerate). */
enum slam_accelerate { SLAM_ACCELERATE_NONE = 0, SLAM_ACCELERATE_ASSOCIATION = 1 };

/* One keyframe. Times are simulated ns (simctl TIME) when the step finished. */
struct slam_frame_record {
    uint32_t left_frame, right_frame; /* cam_rx FRAME_COUNT after the capture: camera frame numbers + 1 */
    uint64_t t_captured_ns;           /* both frames in DDR2 */
    uint64_t t_corners_ns;            /* both Harris runs done */
    uint64_t t_matched_ns;
    uint64_t t_triangulated_ns;
    uint64_t t_predicted_ns;
    uint64_t t_updated_ns; /* EKF update with every observation done */
    uint32_t corners_left, corners_right, matches, observations;
    uint32_t matched, added, dropped_ambiguous, dropped_by_cell, dropped_full, dropped_degenerate;
    uint32_t landmarks;                  /* after the update */
    uint32_t engine_cycles;              /* EKF engine CYCLES summed over this keyframe's operations */
    int32_t encoder_left, encoder_right; /* latched counts at the left VSYNC of this keyframe */
    float u_r, u_beta;                   /* motion since the previous keyframe (predict input) */
    float pose[3];                       /* r_r (mm), r_alpha, r_beta (rad) after the update */
    float pose_cov[6];                   /* Sigma_RR upper triangle: 00 01 02 11 12 22 */
};

struct slam_landmark_record {
    uint32_t first_keyframe; /* index into frames[] of the keyframe that created it */
    float first_left_px[2];  /* left-image corner that created it (ground truth by ray cast) */
    uint32_t updates;        /* Kalman updates with it, creation excluded */
};

struct slam_report {
    uint32_t magic;       /* SLAM_REPORT_MAGIC once the firmware started */
    int32_t status;       /* 0 running, 1 finished, < 0 stopped on an error (enum slam_error) */
    uint32_t keyframes;   /* processed; records are kept for the first SLAM_MAX_FRAMES */
    uint32_t frames_seen; /* left camera frames the firmware was told of */
    uint32_t landmark_count;
    uint32_t state_full_drops; /* new landmarks refused because all max_landmarks slots were used */
    uint32_t state_addr;       /* the EKF state store: mean, then packed Sigma (rtl/ekf/README.md) */
    uint32_t state_capacity;   /* 3 + 3 max_landmarks */
    uint64_t wfi_ns;           /* simulated time the CPU slept in WFI */
    uint32_t capture_drops;    /* keyframes whose capture a camera dropped (predict only, no update) */
    uint32_t latch_overruns;   /* encoder latches the firmware saw too late (counts stay exact) */
    uint32_t matcher_failures; /* keyframes the matcher refused (a capacity): predict only */
    int32_t error_detail;      /* with status < 0: the failing stage's own code (see README.md) */
    struct slam_frame_record frames[SLAM_MAX_FRAMES];
    struct slam_landmark_record landmarks[SLAM_MAX_LANDMARKS];
};

/* Keyframe stages as the firmware names them in simctl's PHASE register (trace track
 * firmware/phases), in order: "capture" (from the captured left frame's start, in the latch
 * handler), "harris left", "harris right", "match", "triangulate", "ekf predict", "ekf update";
 * the update's end ends the keyframe. A keyframe whose capture dropped goes from "capture" to
 * "ekf predict". */
#define SLAM_PHASE_CAPTURE "capture"
#define SLAM_PHASE_HARRIS_LEFT "harris left"
#define SLAM_PHASE_HARRIS_RIGHT "harris right"
#define SLAM_PHASE_MATCH "match"
#define SLAM_PHASE_TRIANGULATE "triangulate"
#define SLAM_PHASE_PREDICT "ekf predict"
#define SLAM_PHASE_UPDATE "ekf update"

enum slam_error {
    SLAM_ERR_PARAMS = -1, /* slam_params not filled or out of range */
    SLAM_ERR_CAMERA = -2, /* probe, configuration or capture failed */
    SLAM_ERR_HARRIS = -3,
    SLAM_ERR_MATCHER = -4,
    SLAM_ERR_ENGINE = -5 /* the EKF engine reported ERROR */
};

/* The byte layout both sides rely on, written once: the size of every struct exchanged and the
 * offset of every field. The firmware checks it with C11 _Static_assert below, the VP with
 * static_assert (vp/slam/firmware_structs.h), so a field added, moved or resized without updating
 * this table fails both builds instead of shifting the data the VP reads. With STEREO_REAL_DOUBLE
 * (the matcher's host-only double test) the nested stereo structs are larger; nothing is exchanged
 * then and no side checks. */
#define SLAM_SHARED_LAYOUT(SIZE, OFFSET)              \
    SIZE(slam_params, 336)                            \
    OFFSET(slam_params, magic, 0)                     \
    OFFSET(slam_params, keyframes, 4)                 \
    OFFSET(slam_params, keyframe_distance_mm, 8)      \
    OFFSET(slam_params, keyframe_angle_rad, 12)       \
    OFFSET(slam_params, max_landmarks, 16)            \
    OFFSET(slam_params, parametrisation, 20)          \
    OFFSET(slam_params, gate, 24)                     \
    OFFSET(slam_params, new_landmark_threshold, 28)   \
    OFFSET(slam_params, k1, 32)                       \
    OFFSET(slam_params, k2, 36)                       \
    OFFSET(slam_params, k3, 40)                       \
    OFFSET(slam_params, k4, 44)                       \
    OFFSET(slam_params, sigma_range_mm, 48)           \
    OFFSET(slam_params, sigma_bearing_rad, 52)        \
    OFFSET(slam_params, sigma_height_mm, 56)          \
    OFFSET(slam_params, cell_range_mm, 60)            \
    OFFSET(slam_params, cell_height_mm, 64)           \
    OFFSET(slam_params, cell_angle_deg, 68)           \
    OFFSET(slam_params, camera_forward_mm, 72)        \
    OFFSET(slam_params, camera_left_mm, 76)           \
    OFFSET(slam_params, camera_height_mm, 80)         \
    OFFSET(slam_params, state_in_bram, 84)            \
    OFFSET(slam_params, counts_per_rev, 88)           \
    OFFSET(slam_params, wheel_radius_mm, 92)          \
    OFFSET(slam_params, wheel_separation_mm, 96)      \
    OFFSET(slam_params, matcher, 100)                 \
    OFFSET(slam_params, rig, 160)                     \
    OFFSET(slam_params, undistort_iterations, 288)    \
    OFFSET(slam_params, width, 292)                   \
    OFFSET(slam_params, height, 296)                  \
    OFFSET(slam_params, fps, 300)                     \
    OFFSET(slam_params, xclk_hz, 304)                 \
    OFFSET(slam_params, stop_after_ns, 312)           \
    OFFSET(slam_params, monitor, 320)                 \
    OFFSET(slam_params, harris_subpixel, 324)         \
    OFFSET(slam_params, accelerate, 328)              \
    SIZE(slam_frame_record, 160)                      \
    OFFSET(slam_frame_record, left_frame, 0)          \
    OFFSET(slam_frame_record, right_frame, 4)         \
    OFFSET(slam_frame_record, t_captured_ns, 8)       \
    OFFSET(slam_frame_record, t_corners_ns, 16)       \
    OFFSET(slam_frame_record, t_matched_ns, 24)       \
    OFFSET(slam_frame_record, t_triangulated_ns, 32)  \
    OFFSET(slam_frame_record, t_predicted_ns, 40)     \
    OFFSET(slam_frame_record, t_updated_ns, 48)       \
    OFFSET(slam_frame_record, corners_left, 56)       \
    OFFSET(slam_frame_record, corners_right, 60)      \
    OFFSET(slam_frame_record, matches, 64)            \
    OFFSET(slam_frame_record, observations, 68)       \
    OFFSET(slam_frame_record, matched, 72)            \
    OFFSET(slam_frame_record, added, 76)              \
    OFFSET(slam_frame_record, dropped_ambiguous, 80)  \
    OFFSET(slam_frame_record, dropped_by_cell, 84)    \
    OFFSET(slam_frame_record, dropped_full, 88)       \
    OFFSET(slam_frame_record, dropped_degenerate, 92) \
    OFFSET(slam_frame_record, landmarks, 96)          \
    OFFSET(slam_frame_record, engine_cycles, 100)     \
    OFFSET(slam_frame_record, encoder_left, 104)      \
    OFFSET(slam_frame_record, encoder_right, 108)     \
    OFFSET(slam_frame_record, u_r, 112)               \
    OFFSET(slam_frame_record, u_beta, 116)            \
    OFFSET(slam_frame_record, pose, 120)              \
    OFFSET(slam_frame_record, pose_cov, 132)          \
    SIZE(slam_landmark_record, 16)                    \
    OFFSET(slam_landmark_record, first_keyframe, 0)   \
    OFFSET(slam_landmark_record, first_left_px, 4)    \
    OFFSET(slam_landmark_record, updates, 12)         \
    SIZE(slam_report, 165496)                         \
    OFFSET(slam_report, magic, 0)                     \
    OFFSET(slam_report, status, 4)                    \
    OFFSET(slam_report, keyframes, 8)                 \
    OFFSET(slam_report, frames_seen, 12)              \
    OFFSET(slam_report, landmark_count, 16)           \
    OFFSET(slam_report, state_full_drops, 20)         \
    OFFSET(slam_report, state_addr, 24)               \
    OFFSET(slam_report, state_capacity, 28)           \
    OFFSET(slam_report, wfi_ns, 32)                   \
    OFFSET(slam_report, capture_drops, 40)            \
    OFFSET(slam_report, latch_overruns, 44)           \
    OFFSET(slam_report, matcher_failures, 48)         \
    OFFSET(slam_report, error_detail, 52)             \
    OFFSET(slam_report, frames, 56)                   \
    OFFSET(slam_report, landmarks, 163896)            \
    SIZE(stereo_match_params, 60)                     \
    SIZE(stereo_rig, 128)                             \
    SIZE(stereo_camera, 40)

/* The layout holds for the float build; the matcher's double test build lays stereo_real out wider. */
#ifndef STEREO_REAL_DOUBLE
SLAM_SHARED_LAYOUT(SHARED_LAYOUT_SIZE, SHARED_LAYOUT_OFFSET)
#endif

#ifdef __cplusplus
}
#endif

#endif
