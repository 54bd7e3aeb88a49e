/* Section placement for the STM32F4 port (as ports/mps2/mps2-sections.ld, plus the boot sector
   and CCM). The vector table and the start-up code sit in flash sector 0 (FLASH_BOOT); the policy
   storage sectors (FLASH_STORE) get nothing from the linker; everything else goes to FLASH.
   .data is copied from its load address in FLASH by Reset_Handler; .bss is zeroed; the newlib
   heap (used only by stdio in test harnesses, never by the runtime) lies between .bss and the
   stack. */
ENTRY(Reset_Handler)

__stack_size__ = DEFINED(__stack_size__) ? __stack_size__ : 16K;

SECTIONS
{
  .boot :
  {
    KEEP(*(.isr_vector))
    *startup.c.obj(.text .text.*)
    . = ALIGN(4);
  } > FLASH_BOOT

  .text :
  {
    *(.text .text.*)
    KEEP(*(.init))
    KEEP(*(.fini))
    . = ALIGN(4);
  } > FLASH

  .rodata :
  {
    *(.rodata .rodata.*)
    . = ALIGN(4);
  } > FLASH

  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx :
  {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > FLASH

  .init_array :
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
    . = ALIGN(4);
  } > FLASH

  .data :
  {
    . = ALIGN(4);
    __data_start__ = .;
    *(.data .data.*)
    . = ALIGN(4);
    __data_end__ = .;
  } > RAM AT > FLASH
  __data_load__ = LOADADDR(.data);

  .bss (NOLOAD) :
  {
    . = ALIGN(4);
    __bss_start__ = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(4);
    __bss_end__ = .;
  } > RAM

  .heap (NOLOAD) :
  {
    . = ALIGN(8);
    end = .;          /* newlib's _sbrk starts here */
    __heap_start__ = .;
    . = ORIGIN(RAM) + LENGTH(RAM) - __stack_size__;
    __heap_end__ = .;
  } > RAM

  .stack (NOLOAD) :
  {
    . = ALIGN(8);
    __stack_limit__ = .;
    . += __stack_size__;
    __stack_top__ = .;
  } > RAM

  .ccm (NOLOAD) :
  {
    *(.ccm .ccm.*)
  } > CCM

  ASSERT(__stack_top__ <= ORIGIN(RAM) + LENGTH(RAM), "stack does not fit in RAM")

  /DISCARD/ : { *(.note.GNU-stack) }
  .ARM.attributes 0 : { *(.ARM.attributes) }
}
