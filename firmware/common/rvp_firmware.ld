/* Linker script of the robot-vp firmware.
 * Code, read-only data, data, thread-local data (picolibc's errno), .bss, heap and stack all live
 * in bram; buffers too big for bram go to DDR2 with RVP_DDR2 (drivers/rvp_mmio.h) or
 * __attribute__((section(".bss.rvp.ddr2"))). The MEMORY regions come from vp/address_map.def
 * through the generated rvp_memory.ld, so no address is written here.
 * The ELF loader writes every loadable section where it is linked, so .data needs no copy from a
 * load address; crt0 still zeroes .tbss and .bss so a restart without reload starts clean.
 */
INCLUDE rvp_memory.ld

OUTPUT_ARCH(riscv)
ENTRY(_start)

/* A program may override it with -Wl,--defsym=__stack_size=... */
__stack_size = DEFINED(__stack_size) ? __stack_size : 0x1000;

SECTIONS
{
    .text ORIGIN(bram) : {
        KEEP(*(.text.rvp_start))          /* crt0's _start at the reset address */
        *(.text.unlikely .text.unlikely.*)
        *(.text.startup .text.startup.*)
        *(.text .text.*)
        __text_end = .;
    } > bram

    .rodata : {
        *(.rodata .rodata.*)
        *(.srodata.cst16) *(.srodata.cst8) *(.srodata.cst4) *(.srodata.cst2)
        *(.srodata .srodata.*)
        . = ALIGN(4);
        /* picolibc's __libc_init_array runs these */
        PROVIDE_HIDDEN(__preinit_array_start = .);
        KEEP(*(.preinit_array))
        PROVIDE_HIDDEN(__preinit_array_end = .);
        PROVIDE_HIDDEN(__init_array_start = .);
        KEEP(*(SORT_BY_INIT_PRIORITY(.init_array.*)))
        KEEP(*(.init_array))
        PROVIDE_HIDDEN(__init_array_end = .);
        PROVIDE_HIDDEN(__fini_array_start = .);
        KEEP(*(SORT_BY_INIT_PRIORITY(.fini_array.*)))
        KEEP(*(.fini_array))
        PROVIDE_HIDDEN(__fini_array_end = .);
    } > bram

    .data : ALIGN(8) {
        __data_start = .;
        *(.data .data.*)
        . = ALIGN(8);
        /* gp reaches +-2 KiB around it: small data and small bss follow */
        __global_pointer$ = . + 0x800;
        *(.sdata .sdata.* .sdata2 .sdata2.*)
        __data_end = .;
    } > bram

    /* The only thread's TLS block is the linked .tdata/.tbss itself: crt0 points tp at
     * __tls_base and zeroes .tbss with .bss. */
    .tdata : ALIGN(8) {
        __tls_base = .;
        *(.tdata .tdata.* .gnu.linkonce.td.*)
    } > bram
    .tbss : ALIGN(8) {
        *(.tbss .tbss.* .gnu.linkonce.tb.*)
        *(.tcommon)
    } > bram
    __tls_end = ADDR(.tbss) + SIZEOF(.tbss);

    /* Before .bss so these input sections match here first. Not zeroed by crt0 (it would cost a
     * store per word of DDR2); the ELF loader zero-fills it, firmware must not rely on that. */
    .ddr2 (NOLOAD) : ALIGN(64) {
        __ddr2_start = .;
        *(.bss.rvp.ddr2 .bss.rvp.ddr2.*)
        __ddr2_end = .;
    } > ddr2

    /* ld does not advance the location counter over .tbss: start .bss explicitly behind it. */
    .bss ALIGN(ADDR(.tbss) + SIZEOF(.tbss), 8) (NOLOAD) : {
        *(.sbss .sbss.* .gnu.linkonce.sb.*)
        *(.scommon)
        *(.bss .bss.* .gnu.linkonce.b.*)
        *(COMMON)
        . = ALIGN(8);
    } > bram
    __bss_start = ADDR(.tbss);            /* crt0 zeroes .tbss and .bss in one loop */
    __bss_end = ADDR(.bss) + SIZEOF(.bss);

    /* The stack ends at the top of bram; ld reports an overlap if .bss grows into it. */
    __stack_top = ORIGIN(bram) + LENGTH(bram);
    .stack (__stack_top - __stack_size) (NOLOAD) : {
        __stack_bottom = .;
        . += __stack_size;
    } > bram

    /* picolibc's sbrk hands out what lies between .bss and the stack */
    __heap_start = __bss_end;
    __heap_end = __stack_bottom;

    /DISCARD/ : {
        *(.note .note.*)
        *(.eh_frame .eh_frame.*)
        *(.comment)
    }
}
