/* ARM MPS2 AN386 (Cortex-M4F) as emulated by QEMU 7.2: 4 MiB ZBT SSRAM1 at 0x00000000 holds
   code and read-only data (the "flash": QEMU loads the ELF there), 4 MiB ZBT SSRAM2/3 at
   0x20000000 is the RAM. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
INCLUDE mps2-sections.ld
