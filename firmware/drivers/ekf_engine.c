#include "ekf_engine.h"

#include <string.h>

#include "plic.h"
#include "rvp_address_map.h"
#include "rvp_csr.h"
#include "rvp_mmio.h"
#include "simctl.h"

static inline uint32_t ekf_read(uint32_t reg) { return rvp_mmio_read32(RVP_EKF_BASE + reg); }
static inline void ekf_write(uint32_t reg, uint32_t value) { rvp_mmio_write32(RVP_EKF_BASE + reg, value); }

static uint32_t float_bits(float value) {
    uint32_t bits;
    memcpy(&bits, &value, sizeof bits);
    return bits;
}

static volatile bool op_ended = true;
static volatile bool op_failed;
static uint32_t last_cycles, last_stall_cycles;
static uint64_t total_cycles, wfi_ns;

static void on_engine(uint32_t source) {
    (void)source;
    rvp_ekf_engine_on_interrupt();
}

int rvp_ekf_engine_init(uintptr_t store, uint32_t capacity, uint32_t priority) {
    ekf_write(EKF_CTRL, 0);
    ekf_write(EKF_STATUS, EKF_STATUS_DONE_MASK | EKF_STATUS_ERROR_MASK);
    ekf_write(EKF_STATE_ADDR, (uint32_t)store);
    ekf_write(EKF_CAPACITY, capacity);
    op_ended = true;
    op_failed = false;
    return rvp_plic_attach(RVP_EKF_IRQ, priority, on_engine);
}

void rvp_ekf_engine_on_interrupt(void) {
    const uint32_t status = ekf_read(EKF_STATUS);
    if (!(status & (EKF_STATUS_DONE_MASK | EKF_STATUS_ERROR_MASK))) return;
    op_failed = (status & EKF_STATUS_ERROR_MASK) != 0;
    ekf_write(EKF_STATUS, status & (EKF_STATUS_DONE_MASK | EKF_STATUS_ERROR_MASK));
    op_ended = true;
}

/* Starts the operation whose registers are written and sleeps until its interrupt; 0 when it ended
 * well, -1 on a bus error. Interrupts are off while the flag is tested, so the wake-up cannot slip
 * in between. */
static int start_and_wait(void) {
    op_ended = false;
    op_failed = false;
    ekf_write(EKF_CTRL, EKF_CTRL_IRQ_ENABLE_MASK | EKF_CTRL_START_MASK);
    for (;;) {
        rvp_interrupts_disable();
        if (op_ended) break;
        const uint64_t asleep = rvp_simctl_time_ns();
        rvp_wait_for_interrupt();
        wfi_ns += rvp_simctl_time_ns() - asleep;
        rvp_interrupts_enable();
    }
    rvp_interrupts_enable();
    last_cycles = ekf_read(EKF_CYCLES);
    last_stall_cycles = ekf_read(EKF_STALL_CYCLES);
    total_cycles += last_cycles;
    return op_failed ? -1 : 0;
}

int rvp_ekf_engine_run(const rvp_ekf_engine_op* op) {
    if (ekf_read(EKF_STATUS) & EKF_STATUS_BUSY_MASK) return -2;
    ekf_write(EKF_OP, op->op);
    ekf_write(EKF_SIZE, op->size);
    ekf_write(EKF_SLOT, op->slot);
    /* M, PSI_INV and NU are contiguous rows of words (ekf_regs.def). */
    const uint32_t m_cols = (EKF_M10 - EKF_M00) / 4u;
    for (uint32_t r = 0; r < 3u; ++r)
        for (uint32_t c = 0; c < m_cols; ++c) ekf_write(EKF_M00 + 4u * (r * m_cols + c), float_bits(op->m[r][c]));
    if (op->op == RVP_EKF_OP_UPDATE) {
        for (uint32_t r = 0; r < 3u; ++r)
            for (uint32_t c = 0; c < 3u; ++c)
                ekf_write(EKF_PSI_INV00 + 4u * (r * 3u + c), float_bits(op->psi_inv[r][c]));
        for (uint32_t i = 0; i < 3u; ++i) ekf_write(EKF_NU0 + 4u * i, float_bits(op->nu[i]));
    }
    return start_and_wait();
}

uint32_t rvp_ekf_engine_last_cycles(void) { return last_cycles; }
uint32_t rvp_ekf_engine_last_stall_cycles(void) { return last_stall_cycles; }
uint32_t rvp_ekf_engine_error_addr(void) { return ekf_read(EKF_ERROR_ADDR); }
uint64_t rvp_ekf_engine_total_cycles(void) { return total_cycles; }
uint64_t rvp_ekf_engine_wfi_ns(void) { return wfi_ns; }

/* The association unit (OP 3 ASSOCIATE, slam.accelerate = association). */
void rvp_ekf_assoc_load_row(uint32_t slot, const float h[3][6], const float nu[3], bool skip) {
    const uint32_t m_cols = (EKF_M10 - EKF_M00) / 4u;
    for (uint32_t r = 0; r < 3u; ++r)
        for (uint32_t c = 0; c < m_cols; ++c) ekf_write(EKF_M00 + 4u * (r * m_cols + c), float_bits(h[r][c]));
    for (uint32_t i = 0; i < 3u; ++i) ekf_write(EKF_NU0 + 4u * i, float_bits(nu[i]));
    ekf_write(EKF_ASSOC_LOAD, slot | (skip ? EKF_ASSOC_LOAD_SKIP_MASK : 0u));
}

static float bits_float(uint32_t bits) {
    float value;
    memcpy(&value, &bits, sizeof value);
    return value;
}

int rvp_ekf_assoc_run(uint32_t size, const float q[3], rvp_ekf_assoc_result* out) {
    if (ekf_read(EKF_STATUS) & EKF_STATUS_BUSY_MASK) return -2;
    ekf_write(EKF_OP, RVP_EKF_OP_ASSOCIATE);
    ekf_write(EKF_SIZE, size);
    for (uint32_t i = 0; i < 3u; ++i) ekf_write(EKF_ASSOC_Q0 + 4u * i, float_bits(q[i]));
    if (start_and_wait() != 0) return -1;
    out->best = (int32_t)ekf_read(EKF_ASSOC_BEST);
    out->second = (int32_t)ekf_read(EKF_ASSOC_SECOND);
    out->best_pi = bits_float(ekf_read(EKF_ASSOC_BEST_PI));
    out->second_pi = bits_float(ekf_read(EKF_ASSOC_SECOND_PI));
    for (uint32_t k = 0; k < 9u; ++k)
        out->best_psi_inv[k / 3u][k % 3u] = bits_float(ekf_read(EKF_ASSOC_PSI_INV00 + 4u * k));
    return 0;
}
