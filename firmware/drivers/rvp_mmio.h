/* Register access for the drivers. Addresses are always RVP_<DEVICE>_BASE + <DEV>_<REG> from the
 * generated headers (rvp_address_map.h, rvp_<dev>_regs.h), never literals. */
#ifndef RVP_MMIO_H
#define RVP_MMIO_H

#include <stdint.h>

static inline uint32_t rvp_mmio_read32(uintptr_t address) { return *(volatile const uint32_t*)address; }

static inline void rvp_mmio_write32(uintptr_t address, uint32_t value) { *(volatile uint32_t*)address = value; }

/* Places a zero-initialised (uninitialised in C terms) object in DDR2 instead of bram, for
 * buffers bram cannot hold: `static uint8_t frame[640 * 480 * 2] RVP_DDR2;` */
#define RVP_DDR2 __attribute__((section(".bss.rvp.ddr2"), aligned(64)))

#endif
