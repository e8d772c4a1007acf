/* Capture DMA driver (models/cam_rx/cam_rx_regs.def): frame buffers in DDR2, enable, status. */
#ifndef RVP_CAM_RX_DRIVER_H
#define RVP_CAM_RX_DRIVER_H

#include <stdbool.h>
#include <stdint.h>

#include "rvp_cam_rx_regs.h"

#define RVP_CAM_RX_MAX_BUFFERS 8u  /* BUF_ADDR0..7 */

/* The ring's length (BUF_COUNT, the scenario's cam_rx_*.buffers key). */
unsigned rvp_cam_rx_ring_size(uintptr_t base);
/* `base` is RVP_CAM_RX_LEFT_BASE or RVP_CAM_RX_RIGHT_BASE. The capture writes frames to the ring's
 * buffers in turn, so every entry needs one: returns 0, or -1 when `count` is not the ring size. */
int rvp_cam_rx_set_buffers(uintptr_t base, const void *const *buffers, unsigned count, uint32_t line_stride);
void rvp_cam_rx_start(uintptr_t base, bool single_frame, bool interrupt);
void rvp_cam_rx_stop(uintptr_t base);
/* Reads STATUS and clears the sticky bits it found (call from the frame-done interrupt). */
uint32_t rvp_cam_rx_take_status(uintptr_t base);
uint32_t rvp_cam_rx_read(uintptr_t base, uint32_t reg);

#endif
