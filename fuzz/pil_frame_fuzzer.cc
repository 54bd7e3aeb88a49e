// libFuzzer target: the PIL link's frame decoder fed the input byte by byte (with a timeout in
// the middle), and every payload decoder on each frame it accepts.
#include <cstddef>
#include <cstdint>

#include "safepilco/pil_protocol.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace safepilco::pil;
  FrameDecoder decoder;
  for (std::size_t i = 0; i < size; ++i) {
    if (i == size / 2 && decoder.mid_frame() && (data[0] & 1) != 0) decoder.timeout();
    if (decoder.push(data[i]) != FrameDecoder::Status::kFrame) continue;
    const Frame& frame = decoder.frame();
    if (frame.length > kMaxPayload) __builtin_trap();
    PlantConfig config;
    StepReply step;
    HelloReply hello;
    CommitReply commit;
    StoreReply store;
    ErrorReply error;
    (void)decode_plant_config(frame.payload, frame.length, config);
    (void)decode_step_reply(frame.payload, frame.length, step);
    (void)decode_hello_reply(frame.payload, frame.length, hello);
    (void)decode_commit_reply(frame.payload, frame.length, commit);
    (void)decode_store_reply(frame.payload, frame.length, store);
    (void)decode_error_reply(frame.payload, frame.length, error);
  }
  return 0;
}
