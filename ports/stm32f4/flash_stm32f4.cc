#include "flash_stm32f4.h"

#include <cstring>

namespace safepilco::stm32f4 {
namespace {

struct FlashRegisters {
  volatile std::uint32_t acr;
  volatile std::uint32_t keyr;
  volatile std::uint32_t optkeyr;
  volatile std::uint32_t sr;
  volatile std::uint32_t cr;
  volatile std::uint32_t optcr;
};
FlashRegisters& regs() { return *reinterpret_cast<FlashRegisters*>(0x40023C00u); }

constexpr std::uint32_t kKey1 = 0x45670123u;
constexpr std::uint32_t kKey2 = 0xCDEF89ABu;
constexpr std::uint32_t kSrEop = 1u << 0;
constexpr std::uint32_t kSrOperr = 1u << 1;
constexpr std::uint32_t kSrWrperr = 1u << 4;
constexpr std::uint32_t kSrPgaerr = 1u << 5;
constexpr std::uint32_t kSrPgperr = 1u << 6;
constexpr std::uint32_t kSrPgserr = 1u << 7;
constexpr std::uint32_t kSrBsy = 1u << 16;
constexpr std::uint32_t kSrErrors = kSrOperr | kSrWrperr | kSrPgaerr | kSrPgperr | kSrPgserr;
constexpr std::uint32_t kCrPg = 1u << 0;
constexpr std::uint32_t kCrSer = 1u << 1;
constexpr std::uint32_t kCrSnbShift = 3;
constexpr std::uint32_t kCrPsizeX32 = 2u << 8;
constexpr std::uint32_t kCrStrt = 1u << 16;
constexpr std::uint32_t kCrLock = 1u << 31;
constexpr std::uint32_t kAcrDcen = 1u << 10;
constexpr std::uint32_t kAcrDcrst = 1u << 12;
// A 128 KiB sector erase takes up to 2 s (datasheet: 1-2 s at x32); a busy loop iteration is a
// few cycles at 168 MHz, so this bounds every wait at well over that.
constexpr std::uint32_t kBusyLoops = 400'000'000u;

constexpr std::uint32_t kBase = 0x08000000u;
constexpr std::uint32_t kSectorStart[13] = {0x08000000u, 0x08004000u, 0x08008000u, 0x0800C000u, 0x08010000u,
                                            0x08020000u, 0x08040000u, 0x08060000u, 0x08080000u, 0x080A0000u,
                                            0x080C0000u, 0x080E0000u, 0x08100000u};

bool unlock() {
  FlashRegisters& f = regs();
  if ((f.cr & kCrLock) != 0) {
    f.keyr = kKey1;
    f.keyr = kKey2;
  }
  return (f.cr & kCrLock) == 0;
}

void lock() { regs().cr = regs().cr | kCrLock; }

// Waits for BSY to clear; returns FLASH_SR's error bits (kSrBsy if it never cleared).
std::uint32_t wait_idle() {
  FlashRegisters& f = regs();
  for (std::uint32_t i = 0; i < kBusyLoops; ++i) {
    const std::uint32_t sr = f.sr;
    if ((sr & kSrBsy) == 0) return sr & kSrErrors;
  }
  return kSrBsy;
}

// After an erase the data cache may hold the old contents (RM0090 3.5.2): reset it.
void flush_data_cache() {
  FlashRegisters& f = regs();
  const std::uint32_t acr = f.acr;
  if ((acr & kAcrDcen) == 0) return;
  f.acr = acr & ~kAcrDcen;
  f.acr = (acr & ~kAcrDcen) | kAcrDcrst;
  f.acr = acr & ~kAcrDcen;
  f.acr = acr;
}

bool in_flash(std::uint32_t address, std::size_t size) {
  return address >= kBase && address <= kSectorStart[12] && size <= kSectorStart[12] - address;
}

}  // namespace

int sector_at(std::uint32_t address) {
  for (int i = 0; i < 12; ++i) {
    if (kSectorStart[i] == address) return i;
  }
  return -1;
}

bool Stm32f4Flash::erase_sector(std::uint32_t address) {
  const int sector = sector_at(address);
  if (sector <= 0) return false;  // never sector 0: it holds the vector table
  last_status_ = 0;
  if (!unlock()) return false;
  FlashRegisters& f = regs();
  std::uint32_t status = wait_idle();
  f.sr = kSrErrors | kSrEop;  // clear flags of earlier operations (write 1 to clear)
  if (status == 0) {
    f.cr = kCrSer | (static_cast<std::uint32_t>(sector) << kCrSnbShift) | kCrPsizeX32;
    f.cr = f.cr | kCrStrt;
    status = wait_idle();
    f.cr = 0;
  }
  lock();
  flush_data_cache();
  if (status != 0) {
    last_status_ = status;
    return false;
  }
  // Blank check: every word of the sector reads erased.
  const std::uint32_t end = kSectorStart[sector + 1];
  for (std::uint32_t a = address; a < end; a += 4) {
    if (*reinterpret_cast<const volatile std::uint32_t*>(a) != 0xFFFFFFFFu) return false;
  }
  return true;
}

bool Stm32f4Flash::program(std::uint32_t address, const std::uint8_t* data, std::size_t size) {
  if (address % 4 != 0 || size % 4 != 0 || !in_flash(address, size) || address < kSectorStart[1]) return false;
  last_status_ = 0;
  if (!unlock()) return false;
  FlashRegisters& f = regs();
  std::uint32_t status = wait_idle();
  f.sr = kSrErrors | kSrEop;
  for (std::size_t off = 0; status == 0 && off < size; off += 4) {
    std::uint32_t word = 0;
    std::memcpy(&word, data + off, 4);  // little-endian, any alignment of data
    f.cr = kCrPg | kCrPsizeX32;
    *reinterpret_cast<volatile std::uint32_t*>(address + off) = word;
    status = wait_idle();
    f.cr = 0;
  }
  lock();
  if (status != 0) {
    last_status_ = status;
    return false;
  }
  for (std::size_t off = 0; off < size; off += 4) {
    std::uint32_t word = 0;
    std::memcpy(&word, data + off, 4);
    if (*reinterpret_cast<const volatile std::uint32_t*>(address + off) != word) return false;
  }
  return true;
}

bool Stm32f4Flash::read(std::uint32_t address, std::uint8_t* out, std::size_t size) {
  if (!in_flash(address, size)) return false;
  std::memcpy(out, reinterpret_cast<const void*>(address), size);
  return true;
}

StoreConfig policy_store_config() {
  StoreConfig c;
  c.slot_address[0] = kSectorStart[1];
  c.slot_address[1] = kSectorStart[2];
  c.slot_size = kSectorStart[2] - kSectorStart[1];
  return c;
}

}  // namespace safepilco::stm32f4
