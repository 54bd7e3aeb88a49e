#include "safepilco/policy_store.h"

#include "byte_io.h"
#include "safepilco/blob_loader.h"
#include "safepilco/crc32.h"

namespace safepilco {
namespace {

using byte_io::load_u32;
using byte_io::store_u32;

StoreSource source_of(int slot) { return slot == 0 ? StoreSource::kSlotA : StoreSource::kSlotB; }

}  // namespace

const char* to_string(StoreSource source) {
  switch (source) {
    case StoreSource::kNone: return "none";
    case StoreSource::kSlotA: return "slot_a";
    case StoreSource::kSlotB: return "slot_b";
    case StoreSource::kBuiltin: return "builtin";
  }
  return "unknown";
}

const char* to_string(StoreError error) {
  switch (error) {
    case StoreError::kOk: return "ok";
    case StoreError::kBlobRefused: return "blob_refused";
    case StoreError::kTooLarge: return "too_large";
    case StoreError::kBadGeometry: return "bad_geometry";
    case StoreError::kEraseFailed: return "erase_failed";
    case StoreError::kProgramFailed: return "program_failed";
    case StoreError::kReadFailed: return "read_failed";
    case StoreError::kVerifyFailed: return "verify_failed";
  }
  return "unknown";
}

const char* to_string(SlotStatus status) {
  switch (status) {
    case SlotStatus::kValid: return "valid";
    case SlotStatus::kEmpty: return "empty";
    case SlotStatus::kBadHeader: return "bad_header";
    case SlotStatus::kNotCommitted: return "not_committed";
    case SlotStatus::kBadLength: return "bad_length";
    case SlotStatus::kBadBlobCrc: return "bad_blob_crc";
    case SlotStatus::kBlobRefused: return "blob_refused";
    case SlotStatus::kReadFailed: return "read_failed";
  }
  return "unknown";
}

PolicyStore::PolicyStore(FlashDevice& flash, const StoreConfig& config, std::uint8_t* scratch, std::size_t scratch_size)
    : flash_(flash), config_(config), scratch_(scratch), scratch_size_(scratch_size) {}

bool PolicyStore::valid_geometry() const {
  const std::size_t unit = flash_.program_unit();
  return scratch_ != nullptr && unit > 0 && unit <= store::kMaxProgramUnit && store::kHeaderSize % unit == 0 &&
         (unit & (unit - 1)) == 0 && config_.slot_size > store::kHeaderSize && scratch_size_ >= config_.slot_size &&
         config_.slot_address[0] % unit == 0 && config_.slot_address[1] % unit == 0 &&
         config_.slot_address[0] != config_.slot_address[1];
}

SlotStatus PolicyStore::check_slot(int slot, std::uint32_t* sequence, std::size_t* size, LoadResult* load) {
  *sequence = 0;
  *size = 0;
  *load = LoadResult{};
  if (!valid_geometry() || slot < 0 || slot > 1) return SlotStatus::kReadFailed;
  const std::uint32_t base = config_.slot_address[slot];
  std::uint8_t* header = scratch_;
  if (!flash_.read(base, header, store::kHeaderSize)) return SlotStatus::kReadFailed;
  if (load_u32(header) != store::kMagic) return SlotStatus::kEmpty;
  if (crc32(header, store::kOffHeaderCrc) != load_u32(header + store::kOffHeaderCrc)) return SlotStatus::kBadHeader;
  if (load_u32(header + store::kOffCommit) != store::kCommitted) return SlotStatus::kNotCommitted;
  const std::uint32_t length = load_u32(header + store::kOffLength);
  const std::uint32_t blob_crc = load_u32(header + store::kOffBlobCrc);
  const std::uint32_t seq = load_u32(header + store::kOffSequence);
  if (length == 0 || length > config_.slot_size - store::kHeaderSize) return SlotStatus::kBadLength;
  if (!flash_.read(base + store::kHeaderSize, scratch_, length)) return SlotStatus::kReadFailed;
  if (crc32(scratch_, length) != blob_crc) return SlotStatus::kBadBlobCrc;
  *load = load_blob(scratch_, length, nullptr);
  if (!load->ok()) return SlotStatus::kBlobRefused;
  *sequence = seq;
  *size = length;
  return SlotStatus::kValid;
}

BootChoice PolicyStore::boot(const std::uint8_t* builtin, std::size_t builtin_size) {
  BootChoice choice;
  std::uint32_t sequence[2] = {0, 0};
  std::size_t size[2] = {0, 0};
  for (int slot = 0; slot < 2; ++slot) {
    choice.slot_status[slot] = check_slot(slot, &sequence[slot], &size[slot], &choice.slot_load[slot]);
  }
  const bool valid[2] = {choice.slot_status[0] == SlotStatus::kValid, choice.slot_status[1] == SlotStatus::kValid};
  int pick = -1;
  if (valid[0] && valid[1]) {
    pick = sequence[1] > sequence[0] ? 1 : 0;
  } else if (valid[0]) {
    pick = 0;
  } else if (valid[1]) {
    pick = 1;
  }
  active_ = pick;
  active_sequence_ = pick >= 0 ? sequence[pick] : 0;
  if (pick >= 0) {
    // The last check_slot left the other slot in scratch: read the chosen one again (validated).
    std::uint32_t seq = 0;
    std::size_t n = 0;
    LoadResult load;
    if (check_slot(pick, &seq, &n, &load) == SlotStatus::kValid) {
      choice.source = source_of(pick);
      choice.sequence = seq;
      choice.data = scratch_;
      choice.size = n;
      return choice;
    }
    active_ = -1;  // it changed under us (read failure): treat as absent
    active_sequence_ = 0;
  }
  if (builtin != nullptr && load_blob(builtin, builtin_size, nullptr).ok()) {
    choice.source = StoreSource::kBuiltin;
    choice.data = builtin;
    choice.size = builtin_size;
  }
  return choice;
}

UpdateResult PolicyStore::update(const std::uint8_t* blob, std::size_t size) {
  UpdateResult result;
  if (!valid_geometry()) {
    result.error = StoreError::kBadGeometry;
    return result;
  }
  result.load = load_blob(blob, size, nullptr);
  if (!result.load.ok()) {
    result.error = StoreError::kBlobRefused;
    return result;
  }
  if (size > config_.slot_size - store::kHeaderSize) {
    result.error = StoreError::kTooLarge;
    return result;
  }
  const int target = active_ == 0 ? 1 : 0;
  const std::uint32_t base = config_.slot_address[target];
  const std::size_t unit = flash_.program_unit();
  const std::uint32_t sequence = active_sequence_ + 1u;
  result.slot = source_of(target);
  result.sequence = sequence;

  if (!flash_.erase_sector(base)) {
    result.error = StoreError::kEraseFailed;
    return result;
  }
  // The blob: whole units, the last one padded with the erased value.
  const std::size_t whole = size - size % unit;
  if (whole > 0 && !flash_.program(base + store::kHeaderSize, blob, whole)) {
    result.error = StoreError::kProgramFailed;
    return result;
  }
  if (whole < size) {
    std::uint8_t tail[store::kMaxProgramUnit];
    for (std::size_t i = 0; i < unit; ++i) tail[i] = whole + i < size ? blob[whole + i] : 0xFFu;
    if (!flash_.program(base + static_cast<std::uint32_t>(store::kHeaderSize + whole), tail, unit)) {
      result.error = StoreError::kProgramFailed;
      return result;
    }
  }
  // The header without the commit marker (bytes 20..31 stay erased).
  std::uint8_t header[store::kHeaderSize];
  for (std::uint8_t& b : header) b = 0xFFu;
  store_u32(header, store::kMagic);
  store_u32(header + store::kOffSequence, sequence);
  store_u32(header + store::kOffLength, static_cast<std::uint32_t>(size));
  store_u32(header + store::kOffBlobCrc, crc32(blob, size));
  store_u32(header + store::kOffHeaderCrc, crc32(header, store::kOffHeaderCrc));
  const std::size_t header_part = (store::kOffHeaderCrc + 4 + unit - 1) / unit * unit;
  if (!flash_.program(base, header, header_part)) {
    result.error = StoreError::kProgramFailed;
    return result;
  }
  // Verify what flash holds: header fields, blob bytes, and the loader on the flash copy.
  std::uint8_t check[store::kHeaderSize];
  if (!flash_.read(base, check, store::kHeaderSize) || !flash_.read(base + store::kHeaderSize, scratch_, size)) {
    result.error = StoreError::kReadFailed;
    return result;
  }
  bool same = true;
  for (std::size_t i = 0; i < store::kHeaderSize; ++i) same = same && check[i] == header[i];
  for (std::size_t i = 0; i < size; ++i) same = same && scratch_[i] == blob[i];
  if (!same || !load_blob(scratch_, size, nullptr).ok()) {
    result.error = StoreError::kVerifyFailed;
    return result;
  }
  // Commit: the one step that makes the new slot the newest.
  std::uint8_t commit[store::kMaxProgramUnit];
  for (std::uint8_t& b : commit) b = 0xFFu;
  const std::size_t commit_at = store::kOffCommit - store::kOffCommit % unit;
  store_u32(commit + (store::kOffCommit - commit_at), store::kCommitted);
  if (!flash_.program(base + static_cast<std::uint32_t>(commit_at), commit, unit)) {
    result.error = StoreError::kProgramFailed;
    return result;
  }
  std::uint32_t seq = 0;
  std::size_t n = 0;
  LoadResult load;
  if (check_slot(target, &seq, &n, &load) != SlotStatus::kValid || seq != sequence) {
    result.error = StoreError::kVerifyFailed;
    return result;
  }
  active_ = target;
  active_sequence_ = sequence;
  return result;
}

}  // namespace safepilco
