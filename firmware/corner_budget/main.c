/* corner_budget: the corner-detection path of the robot, timed end to end. Both OV7720 cameras
 * stream RGB555 VGA at 30 fps into rings of DDR2 frame buffers; for each of FRAMES stereo frames
 * the firmware runs the Harris core on the left image, then on the right, each started from the
 * frame-done interrupt path and finished by the core's interrupt (WFI in between). The results are
 * kept in memory during the timed part and printed at the end (the UART would otherwise delay the
 * next start). Exits 0 when every frame was captured and processed; the VP's latency report
 * breaks each frame's time into its stages. */
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "cam_rx.h"
#include "harris.h"
#include "ov7720.h"
#include "plic.h"
#include "rvp_address_map.h"
#include "rvp_csr.h"
#include "rvp_mmio.h"
#include "sccb.h"
#include "trap.h"

#define FRAMES 3u
#define WIDTH 640u
#define HEIGHT 480u
#define FPS 30u
#define XCLK_HZ 24000000u /* the scenario's cam_left.xclk / cam_right.xclk */
#define CORNER_CAPACITY 2048u

static uint16_t frames[2][RVP_CAM_RX_MAX_BUFFERS][WIDTH * HEIGHT] RVP_DDR2;
static uint8_t store[WIDTH * HEIGHT * 6u] RVP_DDR2;
static int32_t maps[2][WIDTH * HEIGHT] RVP_DDR2;
static rvp_harris_corner corners[2][CORNER_CAPACITY] RVP_DDR2;

static rvp_cam_rx_channel cameras[2] = RVP_CAM_RX_CHANNELS;

struct result {
    uint32_t capture, corners, cycles, stall_cycles;
};
static struct result results[FRAMES][2];

static void on_frame(uint32_t source) { rvp_cam_rx_count_status(source == cameras[0].irq ? &cameras[0] : &cameras[1]); }

static void on_harris(uint32_t source) {
    (void)source;
    rvp_harris_on_interrupt();
}

/* Sleeps until `ready()` holds; interrupts are off while it is checked so a wake-up cannot be lost. */
static void wait_until(bool (*ready)(void)) {
    for (;;) {
        rvp_interrupts_disable();
        if (ready()) break;
        rvp_wait_for_interrupt();
        rvp_interrupts_enable();
    }
    rvp_interrupts_enable();
}

static uint32_t frames_wanted;
/* True once both cameras have delivered `frames_wanted` frames, or one reports an error (which
 * main then prints). */
static bool both_cameras_have_a_new_frame(void) {
    for (unsigned i = 0; i < 2; ++i)
        if (cameras[i].errors) return true;
    for (unsigned i = 0; i < 2; ++i)
        if (cameras[i].frames_done < frames_wanted) return false;
    return true;
}

int main(void) {
    rvp_trap_install(RVP_MTVEC_VECTORED);
    rvp_plic_set_threshold(0);
    rvp_trap_set_interrupt_handler(RVP_IRQ_MACHINE_EXTERNAL, rvp_plic_dispatch);
    if (rvp_sccb_use_interrupt(1) != 0 || rvp_plic_attach(RVP_HARRIS_IRQ, 3, on_harris) != 0) {
        printf("corner_budget: cannot attach interrupts\n");
        return 1;
    }
    rvp_interrupts_enable();

    /* Probe and reset both, then configure both: the cameras free-run from their configuration, so
     * doing the two back to back keeps their frames close in time (a stereo pair). */
    uint8_t pid[2] = {0, 0}, ver[2] = {0, 0};
    uint32_t pclk[2] = {0, 0};
    for (unsigned bus = 0; bus < 2; ++bus) {
        if (rvp_ov7720_probe(bus, &pid[bus], &ver[bus]) != 0) return 2;
        if (rvp_ov7720_reset(bus) != 0) return 3;
    }
    for (unsigned bus = 0; bus < 2; ++bus) /* camera byte order (high byte first): the Harris core reads it */
        if (rvp_ov7720_configure_rgb555_vga(bus, XCLK_HZ, FPS, false, &pclk[bus]) != 0) return 3;
    for (unsigned bus = 0; bus < 2; ++bus)
        printf("%s: OV7720 PID 0x%02x VER 0x%02x, RGB555 VGA, PCLK %lu Hz\n", cameras[bus].name, pid[bus], ver[bus],
               (unsigned long)pclk[bus]);

    rvp_harris_buffers buffers[2];
    for (unsigned i = 0; i < 2; ++i) {
        rvp_cam_rx_channel* c = &cameras[i];
        /* While the core reads one buffer the camera fills the next: the ring (cam_rx_*.buffers)
         * needs at least 2. */
        const unsigned ring_size = rvp_cam_rx_ring_size(c->base);
        const void* ring[RVP_CAM_RX_MAX_BUFFERS];
        for (unsigned b = 0; b < ring_size && b < RVP_CAM_RX_MAX_BUFFERS; ++b) ring[b] = frames[i][b];
        if (ring_size < 2 || rvp_cam_rx_set_buffers(c->base, ring, ring_size, WIDTH * 2u) != 0 ||
            rvp_plic_attach(c->irq, 2, on_frame) != 0) {
            printf("corner_budget: cannot set up %s capture\n", c->name);
            return 4;
        }
        buffers[i] = (rvp_harris_buffers){(uintptr_t)store, (uintptr_t)maps[i], corners[i], CORNER_CAPACITY};
    }
    for (unsigned i = 0; i < 2; ++i) rvp_cam_rx_start(cameras[i].base, false, true);

    for (unsigned f = 0; f < FRAMES; ++f) {
        frames_wanted = f + 1;
        wait_until(both_cameras_have_a_new_frame);
        for (unsigned i = 0; i < 2; ++i) {
            rvp_cam_rx_channel* c = &cameras[i];
            if (c->errors) {
                printf("corner_budget: %s capture error\n", c->name);
                return 5;
            }
            rvp_harris_init(&buffers[i], WIDTH, HEIGHT);
            results[f][i].capture = c->frames_done - 1;
            if (rvp_harris_start((uintptr_t)frames[i][c->last_buffer]) != 0) {
                printf("corner_budget: Harris core busy\n");
                return 6;
            }
            wait_until(rvp_harris_done);
            if (rvp_harris_failed()) {
                printf("corner_budget: Harris core refused the run\n");
                return 7;
            }
            results[f][i].corners = rvp_harris_corner_count();
            results[f][i].cycles = rvp_harris_cycles();
            results[f][i].stall_cycles = rvp_harris_stall_cycles();
        }
    }
    for (unsigned i = 0; i < 2; ++i) rvp_cam_rx_stop(cameras[i].base);

    int failures = 0;
    for (unsigned f = 0; f < FRAMES; ++f)
        for (unsigned i = 0; i < 2; ++i) {
            const struct result* r = &results[f][i];
            printf("%s capture %lu (pair %u): %lu corners, %lu cycles, %lu stalled\n", cameras[i].name,
                   (unsigned long)r->capture, f, (unsigned long)r->corners, (unsigned long)r->cycles,
                   (unsigned long)r->stall_cycles);
            if (r->corners == 0) failures++;
        }
    for (unsigned i = 0; i < 2; ++i) {
        printf("%s: %lu frames captured, %lu dropped\n", cameras[i].name, (unsigned long)cameras[i].frames_done,
               (unsigned long)cameras[i].dropped);
        if (cameras[i].dropped) failures++;
    }
    printf(failures ? "corner_budget FAILED\n" : "corner_budget done\n");
    return failures ? 8 : 0;
}
