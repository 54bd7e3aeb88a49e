// Processor-in-the-loop: the real firmware binary runs on an emulated Cortex-M board
// (qemu-system-arm) and controls a plant simulated on the host, one UART frame exchange per
// control step. Link `safepilco::pil`. docs/pil.md describes the set-up and the protocol.
//
//   safepilco::pil::PilOptions options;
//   options.board = "mps2-an386";
//   options.episodes = 5;
//   options.steps_per_episode = 100;
//   options.constraints = task.constraints;
//   auto env = safepilco::envs::make_env(task.env);
//   safepilco::pil::PilReport report = safepilco::pil::run_pil(*env, blob_bytes, options);
//
// Errors (QEMU missing or dead, a stalled link, a blob the firmware refuses, a firmware that is
// not there) are thrown as safepilco::pil::PilError with a message naming the problem; QEMU is
// always stopped and reaped before run_pil returns or throws.
#ifndef SAFEPILCO_PIL_PIL_H_
#define SAFEPILCO_PIL_PIL_H_

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "safepilco/controller.h"
#include "safepilco/envs/env.h"
#include "safepilco/safe_set.h"

namespace safepilco::pil {

class PilError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Boards the PIL firmware is built for.
const std::vector<std::string>& supported_boards();
// What a board is, e.g. "STM32F405, Cortex-M4F" (empty for an unknown board).
std::string board_description(const std::string& board);
// The firmware image the build configured for a board (SAFEPILCO_PIL_FIRMWARE_DIR, see
// docs/pil.md); throws PilError for an unknown board.
std::filesystem::path default_firmware(const std::string& board);

struct PilOptions {
  std::string board = "mps2-an386";  // mps2-an386 (Cortex-M4F) or mps2-an385 (Cortex-M3)
  std::filesystem::path firmware;    // empty: default_firmware(board)
  std::string qemu = "qemu-system-arm";
  int episodes = 1;
  int steps_per_episode = 100;      // control decisions per episode
  int subs = 1;                     // env steps per decision (the task's SUBS; the plant has no action repeat)
  std::uint64_t seed = 0;           // episode e resets the plant with seed + e
  bool stop_on_termination = true;  // end an episode when the plant reports terminated
  SafeSet constraints;              // safe set for counting violations (raw state); empty: none
  std::chrono::milliseconds boot_timeout{10000};  // QEMU start until the firmware answers
  std::chrono::milliseconds reply_timeout{5000};  // one request until its reply
  // Fallback the firmware runs when the gate intervenes: u = offset (+ gain (x - setpoint)).
  // Empty offset: 0 if it lies inside the plant's action space, else the middle of it.
  std::vector<float> fallback_offset;
  std::vector<float> fallback_gain;      // U x D row-major; empty: zero
  std::vector<float> fallback_setpoint;  // D; empty: zero
  bool accept_forced_export = false;     // install blobs exported with risk above threshold
  // The predictive gate on the blob's dynamics model (docs/runtime.md); the MPS2 images have it,
  // the netduinoplus2 image refuses it (no room for the models).
  PredictiveGate predictive = PredictiveGate::kOff;
};

// Min / median / max of the per-step instruction counts (counter units: instructions under
// -icount shift=0, in steps of the board's counter resolution, 40).
struct InstructionStats {
  std::uint32_t min = 0;
  std::uint32_t median = 0;
  std::uint32_t max = 0;
};

struct StepRecord {
  std::vector<float> state;   // what the firmware received
  std::vector<float> action;  // what it answered
  double reward = 0.0;
  std::uint8_t fallback_reason = 0;  // safepilco::FallbackReason (safety_gate.h); 0: the policy ran
  std::uint8_t adjustments = 0;      // safepilco::Adjustment bits: clamped, slew-limited
  float predicted_risk = 0.0f;       // the predictive gate's risk of the policy's action; NaN: not judged
  std::uint32_t instructions = 0;    // gate + policy on the device
  bool violation = false;            // this decision's state outside options.constraints
};

struct EpisodeReport {
  double episode_return = 0.0;
  int steps = 0;
  int violations = 0;     // observed states outside the constraints (the reset's, every env step's)
  int interventions = 0;  // steps where the gate replaced or adjusted the policy's action
  bool terminated = false;
  std::vector<StepRecord> trace;
};

struct PilReport {
  std::string board;
  std::filesystem::path firmware;
  std::uint64_t content_id = 0;  // of the blob the firmware ran
  std::vector<EpisodeReport> episodes;
  double mean_return = 0.0;
  int violations = 0;
  int interventions = 0;
  InstructionStats instructions;
};

// Starts QEMU with the firmware, uploads `blob` over the link (validated by the firmware's loader
// and swapped in), runs the episodes and stops QEMU.
PilReport run_pil(envs::Env& plant, const std::vector<std::uint8_t>& blob, const PilOptions& options);

// Reads a blob file like every input file (envs/input_file.h): a regular file of at most the blob
// format's 1 MiB, never blocking on a FIFO or a device; throws PilError naming the file and the
// problem ("pil: <path>: cannot read blob: is a FIFO, not a regular file") or that it is empty.
std::vector<std::uint8_t> read_blob_file(const std::filesystem::path& path);

}  // namespace safepilco::pil

#endif  // SAFEPILCO_PIL_PIL_H_
