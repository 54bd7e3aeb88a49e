// safepilco pil --task T --blob B: the firmware on the emulated board controls the simulated
// plant; the result is compared with the host evaluation of the same blob, episode by episode.
#include <cmath>
#include <cstdio>
#include <fmt/format.h>

#include "commands.h"
#include "eval_output.h"
#include "safepilco/cli/blob_file.h"
#include "safepilco/cli/evaluation.h"
#include "safepilco/cli/exit_code.h"
#include "safepilco/cli/task_file.h"
#include "safepilco/pil/pil.h"

namespace safepilco::cli {
namespace {

// Host and device both run the policy and gate in float32, but with different libm (sin, exp)
// and FMA contraction, so actions differ by a few ulp; the plant integrates those differences.
constexpr double kReturnTolerance = 1e-3;  // relative to max(1, |host return|)
constexpr double kActionTolerance = 1e-4;  // relative to max(1, |host action|)

struct Divergence {
  int step = -1;
  double action_difference = 0.0;
};

// The first step whose device action differs from the host's beyond the float32 tolerance.
Divergence first_divergence(const EvalEpisode& host, const pil::EpisodeReport& device) {
  const std::size_t steps = std::min(host.trace.size(), device.trace.size());
  for (std::size_t t = 0; t < steps; ++t) {
    const std::vector<float>& h = host.trace[t].action;
    const std::vector<float>& d = device.trace[t].action;
    for (std::size_t a = 0; a < std::min(h.size(), d.size()); ++a) {
      const double difference = std::fabs(static_cast<double>(h[a]) - static_cast<double>(d[a]));
      if (difference > kActionTolerance * std::max(1.0, std::fabs(static_cast<double>(h[a])))) {
        return {static_cast<int>(t), difference};
      }
    }
  }
  return {};
}

bool returns_agree(double host, double device) {
  return std::fabs(host - device) <= kReturnTolerance * std::max(1.0, std::fabs(host));
}

// Prints the comparison; returns whether every episode agrees.
bool print_comparison(const EvalReport& host, const pil::PilReport& device) {
  std::printf("%s\n", fmt::format("{:>8} {:>13} {:>13} {:>10} {:>12} {:>14} {:>7}", "episode", "host return",
                                  "device return", "|diff|", "violations", "interventions", "agree")
                          .c_str());
  bool all_agree = device.episodes.size() == host.episodes.size();
  for (std::size_t e = 0; e < std::min(host.episodes.size(), device.episodes.size()); ++e) {
    const EvalEpisode& h = host.episodes[e];
    const pil::EpisodeReport& d = device.episodes[e];
    const bool agree = returns_agree(h.episode_return, d.episode_return) && h.steps == d.steps;
    all_agree = all_agree && agree;
    std::printf("%s\n", fmt::format("{:>8} {:>13.5f} {:>13.5f} {:>10.2e} {:>5}/{:<6} {:>6}/{:<7} {:>7}", e,
                                    h.episode_return, d.episode_return, std::fabs(h.episode_return - d.episode_return),
                                    h.violations, d.violations, h.interventions, d.interventions, agree ? "yes" : "NO")
                            .c_str());
    const Divergence divergence = first_divergence(h, d);
    if (divergence.step >= 0) {
      std::printf("         first action difference above %.0e at step %d (%.3e); %s\n", kActionTolerance,
                  divergence.step, divergence.action_difference,
                  agree ? "the plant damped it" : "the closed loop amplified it from there");
    }
    if (h.steps != d.steps) std::printf("         episode lengths differ: host %d, device %d steps\n", h.steps, d.steps);
  }
  return all_agree;
}

}  // namespace

void add_pil_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "pil", "Processor-in-the-loop: the firmware on an emulated Cortex-M board controls the simulated plant");
  struct Args {
    std::string task, blob, board = "mps2-an386", firmware;
    EvalOverrides overrides;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--task", args->task, "Task file or built-in name (default: the built-in task named in the blob)");
  cmd->add_option("--blob", args->blob, "The blob file")->required();
  cmd->add_option("--board", args->board, "mps2-an386 (Cortex-M4F) or mps2-an385 (Cortex-M3)")
      ->check(CLI::IsMember(pil::supported_boards()))
      ->capture_default_str();
  cmd->add_option("--firmware", args->firmware, "Firmware image (default: the one this build made for the board)");
  add_eval_overrides(*cmd, args->overrides);
  cmd->callback([args] {
    const BlobFile blob = read_blob_file(args->blob);
    const TaskFile task = load_task_for_blob(blob, args->task);
    const EvalOptions options = apply_overrides(default_eval_options(task), args->overrides);
    const auto host_plant = make_plant(task);
    const EvalReport host = evaluate_blob(blob, task, *host_plant, options);

    pil::PilOptions pil_options;
    pil_options.board = args->board;
    pil_options.firmware = args->firmware;
    pil_options.episodes = options.episodes;
    pil_options.steps_per_episode = options.steps;
    pil_options.subs = task.config.subs;
    pil_options.seed = options.seed;
    pil_options.constraints = task.config.constraints;
    const auto device_plant = make_plant(task);
    pil::PilReport device;
    try {
      device = pil::run_pil(*device_plant, blob.bytes, pil_options);
    } catch (const pil::PilError& error) {
      throw CliError(ExitCode::kPilFailure, std::string("processor-in-the-loop failed: ") + error.what());
    }
    std::printf("%s: %d episodes x %d steps on %s (%s), firmware %s\n", task.config.name.c_str(), options.episodes,
                options.steps, device.board.c_str(), device.board == "mps2-an385" ? "Cortex-M3" : "Cortex-M4F",
                device.firmware.string().c_str());
    const bool agree = print_comparison(host, device);
    std::printf("%s\n", fmt::format("mean return: host {:.5f}, device {:.5f}; gate interventions: host {}, device {}",
                                    host.mean_return, device.mean_return, host.interventions, device.interventions)
                            .c_str());
    std::printf("instructions per control step (gate + policy, -icount): min %u, median %u, max %u\n",
                device.instructions.min, device.instructions.median, device.instructions.max);
    if (!agree) {
      throw CliError(ExitCode::kPilDisagrees, fmt::format("device and host returns differ beyond the float32 tolerance "
                                                          "({:.0e} relative)", kReturnTolerance));
    }
    std::printf("device and host agree within the float32 tolerance (%.0e relative)\n", kReturnTolerance);
  });
}

}  // namespace safepilco::cli
