/*
 * cortexm.ld - linker script of the bare-metal footprint image (examples/baremetal_isr.c).
 *
 * Memory map of the ARM MPS2 FPGA images AN386 (Cortex-M4) / AN385, which is what
 * `qemu-system-arm -M mps2-an386` models: 4 MiB ZBT SSRAM1 at 0x00000000 used as the code
 * ("flash") region, 4 MiB ZBT SSRAM2/3 at 0x20000000 as RAM. On another board change the
 * two MEMORY lines only. The vector table comes first (VTOR = 0 after reset); .data is
 * loaded in FLASH and copied to RAM by Reset_Handler, .bss is zeroed there.
 */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

ENTRY(Reset_Handler)

/* main stack (MSP) at the top of RAM; the ISR runs on it as well. _stack_reserve: the RAM
 * kept free for it below _estack, above .bss. firmware/size_report.py fails the build when
 * the image's worst main stack (set-up through ph15_reset, or main's frames plus the
 * SysTick ISR, as the report prints it) exceeds it.
 * The ASSERT at the end makes a RAM too small for .data + .bss + the reserve a link
 * error instead of a stack silently growing into .bss. */
_estack = ORIGIN(RAM) + LENGTH(RAM);
_stack_reserve = 0x800;

SECTIONS
{
  .isr_vector : ALIGN(4)
  {
    KEEP(*(.isr_vector))
  } > FLASH

  .text : ALIGN(4)
  {
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
  } > FLASH

  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

  _sidata = LOADADDR(.data);
  .data : ALIGN(4)
  {
    _sdata = .;
    *(.data .data.*)
    . = ALIGN(4);
    _edata = .;
  } > RAM AT > FLASH

  .bss (NOLOAD) : ALIGN(4)
  {
    _sbss = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(4);
    _ebss = .;
  } > RAM

  /DISCARD/ : { *(.note.GNU-stack) *(.gnu_debuglink) }
}

ASSERT(_ebss + _stack_reserve <= _estack,
       "cortexm.ld: RAM too small for .data + .bss + the 2 KiB stack reserve")
