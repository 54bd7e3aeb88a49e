/* STM32F405 (QEMU netduinoplus2; also the STM32F405/F407 of Nucleo-less Discovery and Netduino
   boards). Flash: 1 MiB at 0x08000000 in twelve erase sectors:
     sector 0      0x08000000  16 KiB   vector table and start-up code
     sectors 1, 2  0x08004000  16 KiB each: policy storage slots A and B (policy_store.h),
                   0x08008000  never written by the linker
     sector 3      0x0800C000  16 KiB  \
     sector 4      0x08010000  64 KiB   } code, read-only data, .data load image
     sectors 5-11  0x08020000  128 KiB each /
   SRAM: SRAM1 112 KiB + SRAM2 16 KiB contiguous at 0x20000000 (128 KiB), and 64 KiB CCM data RAM
   at 0x10000000 (no DMA, no execution). QEMU 7.2's model differs: it maps 192 KiB of SRAM at
   0x20000000 and nothing at 0x10000000, so this script uses only the 128 KiB the real chip has at
   0x20000000 and places nothing in CCM by default (section .ccm, NOLOAD, for code that opts in
   with __attribute__((section(".ccm"))) and runs on real hardware only). */
/* The RAM at 0x20000000 is 128 KiB. Test images whose harness needs more (the runtime tests keep
   several Controllers statically) link with --defsym=__ram_size__=192K: QEMU maps 192 KiB there,
   a real chip does not, so such an image runs under QEMU only. */
__ram_size__ = DEFINED(__ram_size__) ? __ram_size__ : 128K;

MEMORY
{
  FLASH_BOOT  (rx)  : ORIGIN = 0x08000000, LENGTH = 16K
  FLASH_STORE (r)   : ORIGIN = 0x08004000, LENGTH = 32K
  FLASH       (rx)  : ORIGIN = 0x0800C000, LENGTH = 1024K - 48K
  RAM         (rwx) : ORIGIN = 0x20000000, LENGTH = __ram_size__
  CCM         (rw)  : ORIGIN = 0x10000000, LENGTH = 64K
}

__policy_store_start__ = ORIGIN(FLASH_STORE);
__policy_store_end__ = ORIGIN(FLASH_STORE) + LENGTH(FLASH_STORE);

INCLUDE stm32f4-sections.ld
