#include "simctl.h"

#include "rvp_address_map.h"
#include "rvp_csr.h"
#include "rvp_mmio.h"
#include "rvp_simctl_regs.h"

static inline uint32_t simctl_read(uint32_t reg) { return rvp_mmio_read32(RVP_SIMCTL_BASE + reg); }
static inline void simctl_write(uint32_t reg, uint32_t value) { rvp_mmio_write32(RVP_SIMCTL_BASE + reg, value); }

void rvp_simctl_exit(int code) {
    simctl_write(SIMCTL_EXIT, (uint32_t)code);
    /* The VP stops at the write; should it not, stay here with interrupts off. */
    rvp_interrupts_disable();
    for (;;) rvp_wait_for_interrupt();
}

void rvp_simctl_putchar(char c) { simctl_write(SIMCTL_PUTCHAR, (uint8_t)c); }

void rvp_simctl_mark(uint32_t phase) { simctl_write(SIMCTL_MARK, phase); }

void rvp_simctl_phase(const char* name) { simctl_write(SIMCTL_PHASE, (uint32_t)(uintptr_t)name); }

uint64_t rvp_simctl_time_ns(void) {
    uint32_t low = simctl_read(SIMCTL_TIME_LO); /* latches the high word */
    uint32_t high = simctl_read(SIMCTL_TIME_HI);
    return ((uint64_t)high << 32) | low;
}
