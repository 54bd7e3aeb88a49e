// The power-loss-safe policy store (safepilco/policy_store.h) on a simulated NOR flash with the
// STM32F405's sectors 1 and 2 as slots (sim_flash.h): updates, boot choice, refusals, and power
// cut at every erase and program step of a first update, of an update over a committed policy,
// and of a second update after each interrupted first one; the device must always boot a blob
// the loader accepts that is byte for byte the old or the new one. A deliberately unsafe writer
// (in place, over the active slot) shows that the same check catches torn policies.
#include <cstdint>
#include <cstring>

#include "harness.h"
#include "safepilco/blob_loader.h"
#include "safepilco/crc32.h"
#include "safepilco/policy_store.h"
#include "sim_flash.h"
#include "spec.h"
#include "independent_writer.h"

namespace {

using safepilco::BootChoice;
using safepilco::PolicyStore;
using safepilco::SlotStatus;
using safepilco::StoreConfig;
using safepilco::StoreError;
using safepilco::StoreSource;

using Flash = sim::NorFlash<32u << 10>;  // sectors 1 and 2
constexpr std::uint32_t kSlotA = 0x08004000u;
constexpr std::uint32_t kSlotB = 0x08008000u;
constexpr std::uint32_t kSlotSize = 16u << 10;

StoreConfig config() {
  StoreConfig c;
  c.slot_address[0] = kSlotA;
  c.slot_address[1] = kSlotB;
  c.slot_size = kSlotSize;
  return c;
}

std::uint8_t g_scratch[kSlotSize];

struct Blob {
  std::uint8_t bytes[2048];
  std::size_t size = 0;
};

// Linear policies of different sizes and weights, so that every blob differs from the others.
void make_blob(Blob* blob, std::size_t D, float weight, const char* task) {
  Spec s;
  s.D = D, s.U = 1;
  for (std::size_t d = 0; d < D; ++d) s.input_scale[d] = 1.0f, s.weights[d] = weight * static_cast<float>(d + 1);
  s.amplitude[0] = 2.0f;
  std::strcpy(s.task, task);
  blob->size = independent_writer::write(s, blob->bytes, sizeof blob->bytes);
}

Blob g_v1, g_v2, g_v3, g_builtin;

// A committed slot header for `blob` written by hand (store layout of policy_store.h), as
// update() would write it: what the tests plant in flash behind the store's back.
void write_committed_header(std::uint8_t* header, std::uint32_t sequence, const Blob& blob) {
  namespace store = safepilco::store;
  independent_writer::put_u32(header, store::kMagic);
  independent_writer::put_u32(header + store::kOffSequence, sequence);
  independent_writer::put_u32(header + store::kOffLength, static_cast<std::uint32_t>(blob.size));
  independent_writer::put_u32(header + store::kOffBlobCrc, safepilco::crc32(blob.bytes, blob.size));
  independent_writer::put_u32(header + store::kOffHeaderCrc, safepilco::crc32(header, store::kOffHeaderCrc));
  independent_writer::put_u32(header + store::kOffCommit, store::kCommitted);
}

bool same(const BootChoice& c, const Blob& b) {
  return c.data != nullptr && c.size == b.size && std::memcmp(c.data, b.bytes, b.size) == 0;
}

// Boots a fresh store (power restored) and says which of the candidates it chose: the index in
// `allowed`, or -1 when the choice is none of them (or not a blob the loader accepts).
int boot_which(Flash& flash, const Blob* const* allowed, int count, BootChoice* out = nullptr) {
  flash.restore();
  PolicyStore store(flash, config(), g_scratch, sizeof g_scratch);
  const BootChoice c = store.boot(g_builtin.bytes, g_builtin.size);
  if (out) *out = c;
  if (c.data == nullptr || !safepilco::load_blob(c.data, c.size, nullptr).ok()) return -1;
  for (int i = 0; i < count; ++i) {
    if (same(c, *allowed[i])) return i;
  }
  return -1;
}

// Steps (erases + program units) of one uninterrupted update of `blob` over `start`.
long update_steps(const Flash& start, const Blob& blob) {
  static Flash flash(1, 2);
  flash.copy_from(start);
  flash.restore();
  PolicyStore store(flash, config(), g_scratch, sizeof g_scratch);
  store.boot(g_builtin.bytes, g_builtin.size);
  const long before = flash.steps();
  const bool ok = store.update(blob.bytes, blob.size).ok();
  return ok ? flash.steps() - before : -1;
}

// Runs an update of `blob` over `flash` (booted first), cut after `cut` steps (-1: no cut).
bool update_with_cut(Flash& flash, const Blob& blob, long cut) {
  flash.restore();
  PolicyStore store(flash, config(), g_scratch, sizeof g_scratch);
  store.boot(g_builtin.bytes, g_builtin.size);
  if (cut >= 0) flash.cut_after(cut);
  const bool ok = store.update(blob.bytes, blob.size).ok();
  flash.restore();
  return ok;
}

Flash g_empty(1, 2), g_with_v1(1, 2), g_work(1, 2), g_after_first(1, 2);

void test_updates_and_boot() {
  Flash& flash = g_work;
  flash.copy_from(g_empty);
  BootChoice c;
  const Blob* all[] = {&g_builtin, &g_v1, &g_v2, &g_v3};
  harness::check(boot_which(flash, all, 4, &c) == 0 && c.source == StoreSource::kBuiltin &&
                     c.slot_status[0] == SlotStatus::kEmpty && c.slot_status[1] == SlotStatus::kEmpty,
                 "erased flash boots the compiled-in blob (source %s)", to_string(c.source));
  {
    flash.restore();
    PolicyStore store(flash, config(), g_scratch, sizeof g_scratch);
    c = store.boot(nullptr, 0);
    harness::check(c.source == StoreSource::kNone && c.data == nullptr,
                   "erased flash, no compiled-in blob: none (the fallback controller runs)");
  }
  StoreSource expect[] = {StoreSource::kSlotA, StoreSource::kSlotB, StoreSource::kSlotA};
  const Blob* blobs[] = {&g_v1, &g_v2, &g_v3};
  for (int i = 0; i < 3; ++i) {
    flash.restore();
    PolicyStore store(flash, config(), g_scratch, sizeof g_scratch);
    store.boot(g_builtin.bytes, g_builtin.size);
    const safepilco::UpdateResult r = store.update(blobs[i]->bytes, blobs[i]->size);
    const int which = boot_which(flash, all, 4, &c);
    harness::check(r.ok() && r.slot == expect[i] && r.sequence == static_cast<std::uint32_t>(i + 1) && which == i + 1 &&
                       c.source == expect[i] && c.sequence == r.sequence,
                   "update %d: written to %s with sequence %u, boots it (%s, %s)", i + 1, to_string(r.slot),
                   static_cast<unsigned>(r.sequence), to_string(r.error), to_string(c.source));
  }
  // A blob the loader refuses never touches flash.
  Blob bad = g_v2;
  bad.bytes[bad.size / 2] ^= 0x40;
  flash.restore();
  PolicyStore store(flash, config(), g_scratch, sizeof g_scratch);
  store.boot(g_builtin.bytes, g_builtin.size);
  const long before = flash.steps();
  const safepilco::UpdateResult r = store.update(bad.bytes, bad.size);
  harness::check(r.error == StoreError::kBlobRefused && r.load.error == safepilco::BlobError::kCrcMismatch &&
                     flash.steps() == before && boot_which(flash, all, 4) == 3,
                 "refused blob (%s): no erase or program, v3 still boots", to_string(r.load.error));
  // Too large for a slot.
  StoreConfig small = config();
  small.slot_size = static_cast<std::uint32_t>(safepilco::store::kHeaderSize + g_v1.size - 1);
  PolicyStore tiny(flash, small, g_scratch, sizeof g_scratch);
  harness::check(tiny.update(g_v1.bytes, g_v1.size).error == StoreError::kTooLarge, "blob larger than a slot refused");
}

void test_other_slot_when_newest_is_refused() {
  // Slot B committed with a larger sequence, store CRC right, but a blob the loader refuses
  // (e.g. written by a firmware of larger capacity): boot takes slot A.
  Flash& flash = g_work;
  flash.copy_from(g_with_v1);
  Blob bad = g_v2;
  bad.bytes[bad.size / 2] ^= 0x40;  // the blob's own CRC now fails
  std::uint8_t* slot = flash.raw(kSlotB);
  std::memset(slot, 0xFF, kSlotSize);
  std::memcpy(slot + safepilco::store::kHeaderSize, bad.bytes, bad.size);
  write_committed_header(slot, 99, bad);
  BootChoice c;
  const Blob* allowed[] = {&g_v1};
  harness::check(boot_which(flash, allowed, 1, &c) == 0 && c.source == StoreSource::kSlotA &&
                     c.slot_status[1] == SlotStatus::kBlobRefused &&
                     c.slot_load[1].error == safepilco::BlobError::kCrcMismatch,
                 "newest slot refused by the loader (%s, %s): the other slot boots", to_string(c.slot_status[1]),
                 to_string(c.slot_load[1].error));
  // And the next update goes to the slot not booted (B), with a sequence above A's.
  harness::check(update_with_cut(flash, g_v3, -1), "update after that succeeds");
  const Blob* now[] = {&g_v3};
  harness::check(boot_which(flash, now, 1, &c) == 0 && c.source == StoreSource::kSlotB && c.sequence == 2,
                 "it replaced the refused slot B (sequence %u)", static_cast<unsigned>(c.sequence));
}

// Cuts power after each step of `blob`'s update over `start`; every reboot must give one of
// `allowed` (index 0: the one before, index 1: the new one), the new one once the update is
// complete. Returns the number of violations (printed).
int cut_every_step(const Flash& start, const Blob& blob, const Blob* const* allowed, long* steps_out, int* old_count,
                   int* new_count) {
  const long steps = update_steps(start, blob);
  *steps_out = steps;
  int violations = 0;
  *old_count = *new_count = 0;
  for (long cut = 0; cut <= steps; ++cut) {
    g_work.copy_from(start);
    const bool ok = update_with_cut(g_work, blob, cut == steps ? -1 : cut);
    BootChoice c;
    const int which = boot_which(g_work, allowed, 2, &c);
    const bool good = which >= 0 && (cut < steps || (ok && which == 1));
    if (which == 0) ++*old_count;
    if (which == 1) ++*new_count;
    if (!good) {
      if (violations < 3) {
        harness::note("cut after step %ld of %ld: booted %s (%u bytes), slots %s / %s", cut, steps, to_string(c.source),
                      static_cast<unsigned>(c.size), to_string(c.slot_status[0]), to_string(c.slot_status[1]));
      }
      ++violations;
    }
  }
  return violations;
}

void test_power_cuts() {
  long steps = 0;
  int old_count = 0, new_count = 0;
  {
    const Blob* allowed[] = {&g_builtin, &g_v1};
    const int v = cut_every_step(g_empty, g_v1, allowed, &steps, &old_count, &new_count);
    harness::check(v == 0 && steps > 2,
                   "first update, power cut at each of its %ld steps: always the compiled-in "
                   "blob or v1 (%d / %d times), %d violations",
                   steps, old_count, new_count, v);
  }
  {
    const Blob* allowed[] = {&g_v1, &g_v2};
    const int v = cut_every_step(g_with_v1, g_v2, allowed, &steps, &old_count, &new_count);
    harness::check(v == 0 && old_count >= steps - 1,
                   "update over v1, power cut at each of its %ld steps: v1 until "
                   "the commit (%d), then v2 (%d), %d violations",
                   steps, old_count, new_count, v);
  }
  // A second update after each interrupted first one, itself cut at every step.
  const long first_steps = update_steps(g_with_v1, g_v2);
  long pairs = 0;
  int violations = 0;
  for (long cut1 = 0; cut1 < first_steps; ++cut1) {
    g_after_first.copy_from(g_with_v1);
    update_with_cut(g_after_first, g_v2, cut1);
    const Blob* first[] = {&g_v1, &g_v2};
    const int which = boot_which(g_after_first, first, 2);
    if (which < 0) {
      ++violations;
      continue;
    }
    const Blob* allowed[] = {first[which], &g_v3};
    long second_steps = 0;
    int o = 0, n = 0;
    violations += cut_every_step(g_after_first, g_v3, allowed, &second_steps, &o, &n);
    pairs += second_steps + 1;
  }
  harness::check(violations == 0 && pairs > first_steps,
                 "second update after a first cut at each of its %ld steps, itself cut at every step (%ld "
                 "reboots): always the surviving blob or v3, %d violations",
                 first_steps, pairs, violations);
  // After an interrupted update, a retry completes.
  g_work.copy_from(g_with_v1);
  update_with_cut(g_work, g_v2, first_steps / 2);
  const bool ok = update_with_cut(g_work, g_v2, -1);
  const Blob* now[] = {&g_v2};
  harness::check(ok && boot_which(g_work, now, 1) == 0, "retry after an interrupted update completes and boots v2");
}

// The same cut-every-step check on a writer that erases and rewrites the active slot in place
// must find torn boots: the check has teeth.
void test_unsafe_writer_is_caught() {
  int torn = 0;
  const long steps = update_steps(g_with_v1, g_v2);
  for (long cut = 0; cut < steps; ++cut) {
    g_work.copy_from(g_with_v1);
    g_work.cut_after(cut);
    // In place: slot A holds v1; erase it and write v2 with a header and commit, like update().
    std::uint8_t header[safepilco::store::kHeaderSize];
    std::memset(header, 0xFF, sizeof header);
    write_committed_header(header, 2, g_v2);
    std::uint8_t padded[2048 + 4];
    std::memset(padded, 0xFF, sizeof padded);
    std::memcpy(padded, g_v2.bytes, g_v2.size);
    const std::size_t n = (g_v2.size + 3) / 4 * 4;
    (void)(g_work.erase_sector(kSlotA) && g_work.program(kSlotA + safepilco::store::kHeaderSize, padded, n) &&
           g_work.program(kSlotA, header, sizeof header));
    const Blob* allowed[] = {&g_v1, &g_v2};
    if (boot_which(g_work, allowed, 2) < 0) ++torn;
  }
  harness::check(torn > 0,
                 "an in-place writer cut at each of %ld steps boots neither v1 nor v2 %d times "
                 "(the check detects it)",
                 steps, torn);
}

}  // namespace

int main() {
  make_blob(&g_v1, 2, 0.5f, "store-v1");
  make_blob(&g_v2, 3, -0.25f, "store-v2");
  make_blob(&g_v3, 4, 0.125f, "store-v3");
  make_blob(&g_builtin, 2, 1.0f, "store-builtin");
  harness::check(g_v1.size > 0 && g_v2.size > 0 && g_v3.size > 0 && g_builtin.size > 0,
                 "test blobs written (%u, %u, %u bytes)", static_cast<unsigned>(g_v1.size),
                 static_cast<unsigned>(g_v2.size), static_cast<unsigned>(g_v3.size));
  harness::check(update_with_cut(g_with_v1, g_v1, -1), "v1 committed into the base image");
  test_updates_and_boot();
  test_other_slot_when_newest_is_refused();
  test_power_cuts();
  test_unsafe_writer_is_caught();
  return harness::finish();
}
