// Processor-in-the-loop firmware: serves the PIL link protocol (safepilco/pil_protocol.h, in lib/)
// on the board's serial link. Each kStep frame runs the safety gate and the policy once and
// answers with the action, the gate's verdict and the step's instruction count; kBlobStore is the
// update service behind `safepilco upload` (the policy store in the board's flash).
#include <cstdint>

#include "builtin_blob.h"
#include "pil_server.h"
#include "policy_flash.h"
#include "safepilco/board.h"
#include "safepilco/pil_protocol.h"

namespace {
// A frame whose bytes stop arriving for this long (virtual time under -icount) is dropped with a
// kFrameTimeout reply, so a truncated frame never wedges the link. The host writes a frame at
// once, so its bytes arrive microseconds apart; and under QEMU, polling the UART and SysTick
// (MMIO, which ends every translation block under -icount) runs about 100 times slower than real
// time, so 10 ms of virtual time is roughly 1 s of wall time: enough for QEMU's I/O thread to
// deliver a frame's bytes on a loaded host (1 ms dropped chunk frames there now and then).
constexpr std::uint32_t kInterByteTimeoutUs = 10'000;
// The idle poll; any value works, it only bounds how often the loop re-checks.
constexpr std::uint32_t kIdlePollUs = 100'000;

safepilco::pil::FrameDecoder g_decoder;
std::uint8_t g_reply[safepilco::pil::kMaxFrameSize];
}  // namespace

int main() {
  namespace board = safepilco::board;
  namespace pil = safepilco::pil;
  board::counter_start();
  board::serial_init();
  static pil::PilServer server(board::name(), pil::builtin_blob(), pil::policy_flash(), pil::policy_flash_slots());

  for (;;) {
    const int byte = board::serial_read(g_decoder.mid_frame() ? kInterByteTimeoutUs : kIdlePollUs);
    pil::FrameDecoder::Status status = pil::FrameDecoder::Status::kNeedMore;
    if (byte >= 0) {
      status = g_decoder.push(static_cast<std::uint8_t>(byte));
    } else if (g_decoder.mid_frame()) {
      status = g_decoder.timeout();
    }
    std::size_t size = 0;
    if (status == pil::FrameDecoder::Status::kFrame) {
      size = server.handle(g_decoder.frame(), g_reply);
    } else if (status == pil::FrameDecoder::Status::kError) {
      size = server.refuse(g_decoder.error(), g_decoder.error_type(), g_decoder.error_sequence(), g_reply);
    }
    board::serial_write(g_reply, size);
    if (server.shutdown_requested()) return 0;
  }
}
