/* The RC100 firmware's memory map (models/rv32_cpu/README.md):
 *   0x00000000  code/data RAM, 8 KiB (reset at 0x0: _start)
 *   0x02000000  CLINT (machine timer, software interrupt)
 *   0x40000000  correction hardware (sw/include/lensvp_regs.h)
 * One RAM holds code and data: the loader puts every segment in place, so .data needs no
 * copy (its load address is its run address); the stack is the top 2 KiB.
 * Four program headers with their own flags - code R-X, read-only data R--, data and bss
 * RW-, the stack RW- - so the platform's memory protection (models/rv32_cpu/README.md) makes
 * .text and .rodata read-only and nothing but .text executable; the RAM between the end of
 * .bss and the stack's bottom is the stack guard (an overflow faults there, before it
 * reaches .bss). */
OUTPUT_ARCH(riscv)
ENTRY(_start)

MEMORY {
  RAM (rwx) : ORIGIN = 0x00000000, LENGTH = 8K
}

__stack_size = 2K;

PHDRS {
  text PT_LOAD FLAGS(5);    /* R-X */
  rodata PT_LOAD FLAGS(4);  /* R-- */
  data PT_LOAD FLAGS(6);    /* RW- */
  stack PT_LOAD FLAGS(6);   /* RW- */
}

SECTIONS {
  .text : {
    KEEP(*(.text.start))
    *(.text .text.*)
  } > RAM :text
  .rodata : ALIGN(4) {
    *(.rodata .rodata.*)
  } > RAM :rodata
  .data : ALIGN(4) {
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(4);
    __global_pointer$ = . + 0x800;
    *(.srodata .srodata.*)
    *(.sdata .sdata.*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM :data
  __data_load = LOADADDR(.data);
  .bss (NOLOAD) : ALIGN(4) {
    __bss_start = .;
    *(.sbss .sbss.*)
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > RAM :data
  .boot_block (NOLOAD) : ALIGN(4) {
    KEEP(*(.boot_block))
  } > RAM :data
  .stack ORIGIN(RAM) + LENGTH(RAM) - __stack_size (NOLOAD) : {
    __stack_bottom = .;
    . += __stack_size;
    __stack_top = .;
  } > RAM :stack
  /DISCARD/ : { *(.comment) *(.riscv.attributes) *(.note*) }
}
