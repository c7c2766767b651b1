/*
 * mps2_an386.ld - link a Cortex-M4F image for QEMU's mps2-an386 board
 * (ARM MPS2 with the AN386 FPGA image).
 *
 * The board's first memory, 4 MiB of SSRAM at address 0, holds everything:
 * the vector table (at 0, where the core reads it on reset), code,
 * read-only data, data, .bss, then the heap growing up from the end of
 * .bss and the stack growing down from the top. QEMU loads the ELF's
 * sections where they are linked, so .data needs no copy from flash. On a
 * board with flash, give .data an AT> load address and copy it at reset.
 */
ENTRY(Reset_Handler)

MEMORY
{
    RAM (rwx) : ORIGIN = 0x00000000, LENGTH = 4M
}

SECTIONS
{
    .text :
    {
        KEEP(*(.isr_vector))
        *(.text .text.*)
        KEEP(*(.init))
        KEEP(*(.fini))
        *(.rodata .rodata.*)
        . = ALIGN(4);
    } > RAM

    .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > RAM
    .ARM.exidx :
    {
        __exidx_start = .;
        *(.ARM.exidx* .gnu.linkonce.armexidx.*)
        __exidx_end = .;
    } > RAM

    /* what newlib's __libc_init_array and __libc_fini_array walk */
    .init_arrays :
    {
        . = ALIGN(4);
        PROVIDE_HIDDEN(__preinit_array_start = .);
        KEEP(*(.preinit_array))
        PROVIDE_HIDDEN(__preinit_array_end = .);
        PROVIDE_HIDDEN(__init_array_start = .);
        KEEP(*(SORT(.init_array.*)))
        KEEP(*(.init_array))
        PROVIDE_HIDDEN(__init_array_end = .);
        PROVIDE_HIDDEN(__fini_array_start = .);
        KEEP(*(SORT(.fini_array.*)))
        KEEP(*(.fini_array))
        PROVIDE_HIDDEN(__fini_array_end = .);
    } > RAM

    .data :
    {
        . = ALIGN(4);
        *(.data .data.*)
        . = ALIGN(4);
    } > RAM

    .bss (NOLOAD) :
    {
        . = ALIGN(4);
        __bss_start__ = .;
        *(.bss .bss.*)
        *(COMMON)
        . = ALIGN(8);
        __bss_end__ = .;
    } > RAM

    /* the heap starts here (newlib's sbrk) */
    end = .;
    __end__ = .;

    __stack_top = ORIGIN(RAM) + LENGTH(RAM);
    /* crt0 keeps the stack semihosting reports, else this one */
    __stack = __stack_top;
}
