/* ARM MPS2 AN385 (Cortex-M3) as emulated by QEMU 7.2: the same memory map as AN386. 4 MiB ZBT
   SSRAM1 at 0x00000000 holds code and read-only data (the "flash"), 4 MiB ZBT SSRAM2/3 at
   0x20000000 is the RAM. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
INCLUDE mps2-sections.ld
