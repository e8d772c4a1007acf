/* Trap entry: the vector table for vectored mtvec and the common entry that saves all integer
 * and floating-point registers into a struct rvp_trap_frame (trap.h) on the current stack, calls
 * rvp_trap_dispatch(frame), restores everything and returns with mret. */

/* struct rvp_trap_frame offsets (trap.h) */
#define FRAME_X(n)   ((n) * 4)
#define FRAME_MEPC    128
#define FRAME_MCAUSE  132
#define FRAME_MTVAL   136
#define FRAME_MSTATUS 140
#define FRAME_FCSR    144
#define FRAME_F(n)   (148 + (n) * 4)
#define FRAME_SIZE    288     /* 276 bytes rounded up: sp stays 16-byte aligned (psABI) */

    .section .text.rvp_trap, "ax", @progbits

/* Vectored mode: exceptions enter at BASE, interrupt code c at BASE + 4*c. Every slot is one
 * 4-byte jump (no compressed forms), so each lands where the CPU expects it. */
    .balign 64
    .globl rvp_trap_vector_table
    .type rvp_trap_vector_table, @function
rvp_trap_vector_table:
    .option push
    .option norvc
    .rept 16
    j       rvp_trap_entry
    .endr
    .option pop
    .size rvp_trap_vector_table, . - rvp_trap_vector_table

    .balign 4
    .globl rvp_trap_entry
    .type rvp_trap_entry, @function
rvp_trap_entry:
    addi    sp, sp, -FRAME_SIZE
    sw      x1, FRAME_X(1)(sp)
    .irp n, 3,4,5,6,7,8,9,10,11,12,13,14,15,16,17,18,19,20,21,22,23,24,25,26,27,28,29,30,31
    sw      x\n, FRAME_X(\n)(sp)
    .endr
    addi    t0, sp, FRAME_SIZE          /* the interrupted code's sp */
    sw      t0, FRAME_X(2)(sp)
    sw      zero, FRAME_X(0)(sp)
    csrr    t0, mepc
    sw      t0, FRAME_MEPC(sp)
    csrr    t0, mcause
    sw      t0, FRAME_MCAUSE(sp)
    csrr    t0, mtval
    sw      t0, FRAME_MTVAL(sp)
    csrr    t0, mstatus
    sw      t0, FRAME_MSTATUS(sp)
    frcsr   t0
    sw      t0, FRAME_FCSR(sp)
    .irp n, 0,1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16,17,18,19,20,21,22,23,24,25,26,27,28,29,30,31
    fsw     f\n, FRAME_F(\n)(sp)
    .endr

    mv      a0, sp
    call    rvp_trap_dispatch

    lw      t0, FRAME_MEPC(sp)
    csrw    mepc, t0
    lw      t0, FRAME_FCSR(sp)
    fscsr   t0
    .irp n, 0,1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16,17,18,19,20,21,22,23,24,25,26,27,28,29,30,31
    flw     f\n, FRAME_F(\n)(sp)
    .endr
    lw      x1, FRAME_X(1)(sp)
    .irp n, 3,4,5,6,7,8,9,10,11,12,13,14,15,16,17,18,19,20,21,22,23,24,25,26,27,28,29,30,31
    lw      x\n, FRAME_X(\n)(sp)
    .endr
    addi    sp, sp, FRAME_SIZE
    mret
    .size rvp_trap_entry, . - rvp_trap_entry
