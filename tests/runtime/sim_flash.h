// A simulated NOR flash with the STM32F405's geometry, for the policy store tests: erased bytes
// read 0xFF, programming only clears bits (the new value is old AND data), programs must be
// aligned to and a multiple of the program unit (4 bytes: PSIZE x32 at 2.7-3.6 V), erases take
// a whole sector (sectors 0-3 16 KiB, 4 64 KiB, 5-11 128 KiB from 0x08000000). Only the
// sectors a test asks for are held in memory.
//
// Power cuts: after `steps_left` steps (one erase, or one program unit), the next step is torn
// and every later operation fails (the power is gone until the test "reboots" by clearing the
// cut). A torn erase leaves each byte of the sector somewhere between its old value and 0xFF
// (old | random bits), a torn program unit somewhere between its old value and the new one
// (old & (new | random bits)); the randomness is a fixed xorshift sequence.
#ifndef SAFEPILCO_TESTS_RUNTIME_SIM_FLASH_H_
#define SAFEPILCO_TESTS_RUNTIME_SIM_FLASH_H_

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "safepilco/policy_store.h"

namespace sim {

struct Sector {
  std::uint32_t address;
  std::uint32_t size;
};

// RM0090, table 5 (single bank, 1 MiB).
inline constexpr Sector kStm32f405Sectors[12] = {
    {0x08000000u, 16u << 10},  {0x08004000u, 16u << 10},  {0x08008000u, 16u << 10},  {0x0800C000u, 16u << 10},
    {0x08010000u, 64u << 10},  {0x08020000u, 128u << 10}, {0x08040000u, 128u << 10}, {0x08060000u, 128u << 10},
    {0x08080000u, 128u << 10}, {0x080A0000u, 128u << 10}, {0x080C0000u, 128u << 10}, {0x080E0000u, 128u << 10},
};

// Holds sectors [first, first + count) of the STM32F405 map; kBytes bounds their total size.
template <std::size_t kBytes>
class NorFlash final : public safepilco::FlashDevice {
 public:
  static constexpr std::size_t kUnit = 4;

  NorFlash(int first, int count) : first_(first), count_(count) {
    base_ = kStm32f405Sectors[first].address;
    const Sector& last = kStm32f405Sectors[first + count - 1];
    size_ = last.address + last.size - base_;
    std::memset(bytes_, 0xFF, sizeof bytes_);
  }

  bool erase_sector(std::uint32_t address) override {
    ++erases_;
    for (int i = first_; i < first_ + count_; ++i) {
      const Sector& s = kStm32f405Sectors[i];
      if (s.address != address) continue;
      std::uint8_t* p = bytes_ + (address - base_);
      if (!step()) {
        if (tear_now_) {
          for (std::uint32_t k = 0; k < s.size; ++k) p[k] = static_cast<std::uint8_t>(p[k] | random());
          tear_now_ = false;
        }
        return false;
      }
      std::memset(p, 0xFF, s.size);
      return true;
    }
    return false;  // not a sector start
  }

  bool program(std::uint32_t address, const std::uint8_t* data, std::size_t size) override {
    if (address % kUnit != 0 || size % kUnit != 0 || !inside(address, size)) return false;
    std::uint8_t* p = bytes_ + (address - base_);
    for (std::size_t off = 0; off < size; off += kUnit) {
      ++programs_;
      if (!step()) {
        if (tear_now_) {
          for (std::size_t k = 0; k < kUnit; ++k) {
            p[off + k] = static_cast<std::uint8_t>(p[off + k] & (data[off + k] | random()));
          }
          tear_now_ = false;
        }
        return false;
      }
      for (std::size_t k = 0; k < kUnit; ++k) p[off + k] = static_cast<std::uint8_t>(p[off + k] & data[off + k]);
    }
    return true;
  }

  bool read(std::uint32_t address, std::uint8_t* out, std::size_t size) override {
    if (dead_ || !inside(address, size)) return false;
    std::memcpy(out, bytes_ + (address - base_), size);
    return true;
  }

  std::size_t program_unit() const override { return kUnit; }

  // The next `steps` erase/program steps succeed; the one after is torn and power is lost.
  void cut_after(long steps) { steps_left_ = steps, dead_ = false, tear_now_ = true; }
  // Power restored (a reboot); no cut pending.
  void restore() { steps_left_ = -1, dead_ = false, tear_now_ = false; }
  bool dead() const { return dead_; }
  long steps() const { return erases_ + programs_; }
  long erases() const { return erases_; }
  long programs() const { return programs_; }

  std::uint8_t* raw(std::uint32_t address) { return bytes_ + (address - base_); }
  void copy_from(const NorFlash& other) { std::memcpy(bytes_, other.bytes_, sizeof bytes_); }

 private:
  bool inside(std::uint32_t address, std::size_t size) const {
    return address >= base_ && address - base_ <= size_ && size <= size_ - (address - base_);
  }
  // One step: true if it may complete.
  bool step() {
    if (dead_) return false;
    if (steps_left_ == 0) {
      dead_ = true;
      return false;
    }
    if (steps_left_ > 0) --steps_left_;
    return true;
  }
  std::uint8_t random() {
    state_ ^= state_ << 13;
    state_ ^= state_ >> 17;
    state_ ^= state_ << 5;
    return static_cast<std::uint8_t>(state_ >> 11);
  }

  int first_;
  int count_;
  std::uint32_t base_ = 0;
  std::uint32_t size_ = 0;
  std::uint8_t bytes_[kBytes];
  long steps_left_ = -1;
  bool dead_ = false;
  bool tear_now_ = false;
  long erases_ = 0;
  long programs_ = 0;
  std::uint32_t state_ = 0x9E3779B9u;
};

}  // namespace sim

#endif  // SAFEPILCO_TESTS_RUNTIME_SIM_FLASH_H_
