/* EKF engine driver (models/ekf/ekf_regs.def; the operations are specified in rtl/ekf/README.md):
 * programs one operation's registers, starts it and sleeps in WFI until the engine's interrupt
 * says DONE or ERROR. The state store (mean + packed Sigma) is ordinary memory the CPU reads and
 * writes between operations: EKF_BRAM (RVP_EKF_BRAM_BASE) or a DDR2 array. */
#ifndef RVP_EKF_ENGINE_H
#define RVP_EKF_ENGINE_H

#include <stdbool.h>
#include <stdint.h>

#include "rvp_ekf_regs.h"

/* Operations (register OP). */
#define RVP_EKF_OP_PREDICT 0u
#define RVP_EKF_OP_ADD_LANDMARK 1u
#define RVP_EKF_OP_UPDATE 2u
#define RVP_EKF_OP_ASSOCIATE 3u /* the association unit beside the engine (rtl/ekf/README.md) */

/* One operation's operands, float coefficients as the registers take their bit patterns. */
typedef struct {
    uint32_t op;
    uint32_t size;       /* n = 3 + 3N (ADD_LANDMARK: the size before the new rows) */
    uint32_t slot;       /* UPDATE */
    float m[3][6];       /* G / Jr in columns 0..2, h (UPDATE) */
    float psi_inv[3][3]; /* UPDATE */
    float nu[3];         /* UPDATE */
} rvp_ekf_engine_op;

/* Store address and capacity D = 3 + 3 max_landmarks; attaches the interrupt (PLIC priority
 * `priority`) to the driver's handler. Returns 0, or -1 when the PLIC refused. */
int rvp_ekf_engine_init(uintptr_t store, uint32_t capacity, uint32_t priority);

/* Runs `op` to its end: writes the registers, starts, sleeps in WFI (interrupts enabled while
 * asleep, so other devices' handlers run) until the engine interrupts. Returns 0 on DONE, -1 on
 * ERROR (rvp_ekf_engine_error_addr says where), -2 when the engine was still busy. */
int rvp_ekf_engine_run(const rvp_ekf_engine_op* op);

/* The PLIC handler body: acknowledges DONE / ERROR. */
void rvp_ekf_engine_on_interrupt(void);

/* The association unit (slam.accelerate = association). Row `slot` of its table: the landmark's
 * Jacobian h, innovation nu, skip = degenerate prediction (through M, NU and ASSOC_LOAD). */
void rvp_ekf_assoc_load_row(uint32_t slot, const float h[3][6], const float nu[3], bool skip);

typedef struct {
    int32_t best, second; /* slot, or -1 */
    float best_pi, second_pi;
    float best_psi_inv[3][3];
} rvp_ekf_assoc_result;

/* Runs ASSOCIATE over the landmarks of state size `size` (rows 0 .. (size - 3) / 3 - 1 loaded) with
 * the Q diagonal `q`, sleeping in WFI like rvp_ekf_engine_run; returns 0 with `out` filled, -1 on
 * ERROR, -2 when the engine was busy. Its CYCLES count in rvp_ekf_engine_total_cycles. */
int rvp_ekf_assoc_run(uint32_t size, const float q[3], rvp_ekf_assoc_result* out);

uint32_t rvp_ekf_engine_last_cycles(void);       /* CYCLES of the last operation */
uint32_t rvp_ekf_engine_last_stall_cycles(void); /* STALL_CYCLES of the last operation */
uint32_t rvp_ekf_engine_error_addr(void);        /* ERROR_ADDR */
uint64_t rvp_ekf_engine_total_cycles(void);      /* CYCLES summed over every operation run */
uint64_t rvp_ekf_engine_wfi_ns(void);            /* simulated time spent in WFI waiting for it */

#endif
