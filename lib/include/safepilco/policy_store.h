// Power-loss-safe policy storage in flash: two slots, each in its own erase sector, each with a
// small header; an update writes the inactive slot, verifies it and commits it with one program
// step written last, so that a power cut at any step leaves the device booting the old policy
// or the new one, never a torn one and never none (docs/flashing.md, "Policy storage").
//
// Slot layout (all little-endian u32, offsets from the sector start):
//   0  magic 'SPS1'            4  sequence number (a newer blob has a larger one)
//   8  blob length            12  CRC-32 of the blob (crc32.h)
//  16  CRC-32 of bytes 0..15  20  reserved, left erased
//  24  reserved, left erased  28  commit marker: kCommitted, programmed last
//  32  the blob, then erased padding to the program unit
//
// An update: (1) validate the new blob with load_blob (a blob the loader refuses never touches
// flash); (2) erase the inactive slot's sector; (3) program the blob; (4) program the header
// (bytes 0..19); (5) read the slot back and check length, CRC and load_blob on what flash now
// holds; (6) program the commit marker. At boot, a slot counts only with magic, header CRC, the
// exact commit value, a length that fits, the blob CRC and load_blob all good; the valid slot
// with the larger sequence number wins, else the other valid one, else the caller's compiled-in
// blob, else none (the Controller's fallback runs). Until step 6 completes the old slot is newest;
// a torn commit word is not the exact commit value. The old slot is never written by an update.
//
// Freestanding like the rest of lib/: no heap, no exceptions; the flash goes through FlashDevice,
// implemented by the board (ports/stm32f4/flash_stm32f4.cc) or by a simulation in the tests.
#ifndef SAFEPILCO_POLICY_STORE_H_
#define SAFEPILCO_POLICY_STORE_H_

#include <cstddef>
#include <cstdint>

#include "safepilco/blob_error.h"

namespace safepilco {

// Byte-addressed NOR flash. Erased bytes read 0xFF; program only clears bits. Addresses are the
// device's (e.g. 0x08004000 on an STM32F4).
class FlashDevice {
 public:
  // Erases the sector that starts at `address`. false: the operation failed (or power is gone).
  virtual bool erase_sector(std::uint32_t address) = 0;
  // Programs `size` bytes at `address`; both multiples of program_unit(). false on failure.
  virtual bool program(std::uint32_t address, const std::uint8_t* data, std::size_t size) = 0;
  virtual bool read(std::uint32_t address, std::uint8_t* out, std::size_t size) = 0;
  // The program granularity in bytes (4 on an STM32F4 at 2.7-3.6 V, PSIZE x32).
  virtual std::size_t program_unit() const = 0;

 protected:
  ~FlashDevice() = default;  // not virtual: never deleted through this interface (no heap)
};

namespace store {
inline constexpr std::uint32_t kMagic = 0x31535053u;      // "SPS1"
inline constexpr std::uint32_t kCommitted = 0x434F4D54u;  // "TMOC": neither erased nor zero
inline constexpr std::size_t kHeaderSize = 32;
inline constexpr std::size_t kOffSequence = 4;
inline constexpr std::size_t kOffLength = 8;
inline constexpr std::size_t kOffBlobCrc = 12;
inline constexpr std::size_t kOffHeaderCrc = 16;
inline constexpr std::size_t kOffCommit = 28;
inline constexpr std::size_t kMaxProgramUnit = 16;
}  // namespace store

enum class StoreSource : std::uint8_t { kNone = 0, kSlotA = 1, kSlotB = 2, kBuiltin = 3 };
const char* to_string(StoreSource source);

enum class StoreError : std::uint8_t {
  kOk = 0,
  kBlobRefused,  // load_blob refused the new blob (see load); flash untouched
  kTooLarge,     // the blob does not fit a slot
  kBadGeometry,  // slot size, program unit or scratch buffer unusable
  kEraseFailed,
  kProgramFailed,
  kReadFailed,
  kVerifyFailed,  // what flash holds after programming is not the blob (nothing committed)
};
const char* to_string(StoreError error);

// What boot() found in a slot.
enum class SlotStatus : std::uint8_t {
  kValid = 0,
  kEmpty,         // no magic (erased, or never written)
  kBadHeader,     // header CRC mismatch (torn header)
  kNotCommitted,  // commit marker not the exact commit value (interrupted update)
  kBadLength,     // length 0 or beyond the slot
  kBadBlobCrc,    // the blob bytes do not match the header's CRC (torn blob)
  kBlobRefused,   // load_blob refused the blob (e.g. a firmware of smaller capacity)
  kReadFailed,
};
const char* to_string(SlotStatus status);

struct StoreConfig {
  std::uint32_t slot_address[2] = {0, 0};  // start of each slot's erase sector
  std::uint32_t slot_size = 0;             // bytes usable per slot (at most the sector size)
};

// The blob the device should run, as chosen at boot (or after an update).
struct BootChoice {
  StoreSource source = StoreSource::kNone;
  std::uint32_t sequence = 0;          // of the chosen slot (0 for built-in / none)
  const std::uint8_t* data = nullptr;  // the caller's scratch buffer, or the built-in blob
  std::size_t size = 0;
  SlotStatus slot_status[2] = {SlotStatus::kEmpty, SlotStatus::kEmpty};
  LoadResult slot_load[2];  // the loader's verdict where a slot got that far
};

struct UpdateResult {
  StoreError error = StoreError::kOk;
  LoadResult load;                        // the loader's verdict on the new blob (kBlobRefused)
  StoreSource slot = StoreSource::kNone;  // the slot written
  std::uint32_t sequence = 0;
  bool ok() const { return error == StoreError::kOk; }
};

class PolicyStore {
 public:
  // scratch: RAM of at least slot_size bytes, where boot() reads a slot (and update() verifies).
  PolicyStore(FlashDevice& flash, const StoreConfig& config, std::uint8_t* scratch, std::size_t scratch_size);

  // Picks the blob to run (see the top of this file). builtin may be null.
  BootChoice boot(const std::uint8_t* builtin, std::size_t builtin_size);

  // Writes blob to the slot that boot() did not choose, verifies and commits it. On success the
  // new blob is the newest (the caller installs it, e.g. Controller::load). On failure the
  // previously chosen slot is untouched and stays the boot choice.
  UpdateResult update(const std::uint8_t* blob, std::size_t size);

  // Checks one slot (0 or 1) as boot() does, reading it into scratch.
  SlotStatus check_slot(int slot, std::uint32_t* sequence, std::size_t* size, LoadResult* load);

 private:
  bool valid_geometry() const;

  FlashDevice& flash_;
  StoreConfig config_;
  std::uint8_t* scratch_;
  std::size_t scratch_size_;
  int active_ = -1;  // the slot boot() chose (-1: none)
  std::uint32_t active_sequence_ = 0;
};

}  // namespace safepilco

#endif  // SAFEPILCO_POLICY_STORE_H_
