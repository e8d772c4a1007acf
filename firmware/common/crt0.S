/* Reset entry of every robot-vp program: the CPU starts here in machine mode (ELF entry). */

/* mstatus.FS = Initial (01): the FPU is off (FS = Off) after reset and F instructions trap. */
#define MSTATUS_FS_INITIAL (1 << 13)

    .section .text.rvp_start, "ax", @progbits
    .globl _start
    .type _start, @function
_start:
    /* gp must not be computed relative to itself, so no linker relaxation here; nor for sp and tp:
     * a gp-relative form chosen early can stop fitting when later relaxations shrink the code
     * (binutils then fails with "relocation truncated to fit: R_RISCV_GPREL_I"). */
    .option push
    .option norelax
    la      gp, __global_pointer$
    la      sp, __stack_top
    /* picolibc's errno is __thread (local-exec model): tp is the base of the TLS block */
    la      tp, __tls_base
    .option pop

    /* zero .tbss and .bss (both 8-byte aligned by the linker script) */
    la      t0, __bss_start
    la      t1, __bss_end
    bgeu    t0, t1, 2f
1:  sw      zero, 0(t0)
    sw      zero, 4(t0)
    addi    t0, t0, 8
    bltu    t0, t1, 1b
2:
    li      t0, MSTATUS_FS_INITIAL
    csrs    mstatus, t0
    csrw    fcsr, zero

    call    __libc_init_array       /* constructors (none in C today, but picolibc may add some) */

    li      a0, 0                   /* argc */
    li      a1, 0                   /* argv */
    call    main
    /* exit() runs atexit handlers and flushes stdio, then _exit writes SIMCTL EXIT */
    call    exit
    .size _start, . - _start
