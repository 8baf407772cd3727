/* MPS2 (AN386 Cortex-M4, AN500 Cortex-M7) as QEMU models them: 4 MB of code SRAM at 0,
   4 MB of data SRAM at 0x20000000. Everything is loaded where it runs: QEMU loads the ELF. */
MEMORY {
  CODE (rx) : ORIGIN = 0x00000000, LENGTH = 4M
  DATA (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
ENTRY(resetHandler)
SECTIONS {
  .text : { KEEP(*(.vectors)) *(.text*) *(.rodata*) . = ALIGN(4); } > CODE
  .ARM.exidx : { *(.ARM.exidx*) } > CODE
  .data : { *(.data*) . = ALIGN(4); } > DATA
  .bss (NOLOAD) : { __bss_start__ = .; *(.bss*) *(COMMON) . = ALIGN(4); __bss_end__ = .; } > DATA
  __stack_top__ = ORIGIN(DATA) + LENGTH(DATA);
  end = __bss_end__;
}
