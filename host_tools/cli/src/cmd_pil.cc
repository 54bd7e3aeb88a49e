// safepilco pil --task T --blob B: the firmware on the emulated board controls the simulated
// plant; the result is compared with the host evaluation of the same blob, episode by episode and
// step by step (returns, lengths and gate interventions: pil_comparison.h).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>

#include "commands.h"
#include "eval_output.h"
#include "safepilco/cli/blob_file.h"
#include "safepilco/cli/evaluation.h"
#include "safepilco/cli/exit_code.h"
#include "safepilco/cli/pil_comparison.h"
#include "safepilco/cli/task_file.h"
#include "safepilco/pil/pil.h"

namespace safepilco::cli {
namespace {

// The device run as an EvalReport, step by step as the host evaluation records it.
EvalReport as_eval_report(const pil::PilReport& device) {
  EvalReport report;
  report.mean_return = device.mean_return;
  report.violations = device.violations;
  report.interventions = device.interventions;
  for (const pil::EpisodeReport& e : device.episodes) {
    EvalEpisode episode;
    episode.episode_return = e.episode_return;
    episode.steps = e.steps;
    episode.violations = e.violations;
    episode.interventions = e.interventions;  // the firmware's own count
    episode.terminated = e.terminated;
    for (const pil::StepRecord& r : e.trace) {
      EvalStep step;
      step.state = r.state;
      step.action = r.action;
      step.intervened = r.fallback_reason != 0 || r.adjustments != 0;
      step.predicted_risk = r.predicted_risk;
      episode.trace.push_back(std::move(step));
      // As the controller's counters: the fallbacks and the shrunk actions of the predictive gate.
      report.shrunk += (r.adjustments & kAdjustShrunk) != 0 ? 1 : 0;
      report.predicted_unsafe += r.fallback_reason == static_cast<std::uint8_t>(FallbackReason::kPredictedUnsafe);
    }
    report.steps += episode.steps;
    report.violating_episodes += episode.violations > 0 ? 1 : 0;
    report.episodes.push_back(std::move(episode));
  }
  return report;
}

// Prints the comparison, episode by episode.
void print_comparison(const EvalReport& host, const EvalReport& device, const PilComparison& comparison) {
  std::printf("%s\n", fmt::format("{:>8} {:>13} {:>13} {:>10} {:>12} {:>14} {:>7}", "episode", "host return",
                                  "device return", "|diff|", "violations", "interventions", "agree")
                          .c_str());
  for (std::size_t e = 0; e < comparison.episodes.size(); ++e) {
    const EvalEpisode& h = host.episodes[e];
    const EvalEpisode& d = device.episodes[e];
    const PilEpisodeComparison& c = comparison.episodes[e];
    std::printf("%s\n",
                fmt::format("{:>8} {:>13.5f} {:>13.5f} {:>10.2e} {:>5}/{:<6} {:>6}/{:<7} {:>7}", e, h.episode_return,
                            d.episode_return, std::fabs(h.episode_return - d.episode_return), h.violations,
                            d.violations, h.interventions, d.interventions, c.agree() ? "yes" : "NO")
                    .c_str());
    if (c.first_action_difference >= 0) {
      std::printf("         first action difference above %.0e at step %d (%.3e); %s\n", kPilActionTolerance,
                  c.first_action_difference, c.action_difference,
                  c.returns_agree ? "the plant damped it" : "the closed loop amplified it from there");
    }
    if (c.first_intervention_difference >= 0) {
      std::printf("         gate interventions differ first at step %d: the %s's gate intervened, the %s's did not\n",
                  c.first_intervention_difference, c.device_intervened_there ? "device" : "host",
                  c.device_intervened_there ? "host" : "device");
    }
    if (!c.lengths_agree) std::printf("         episode lengths differ: host %d, device %d steps\n", h.steps, d.steps);
    if (c.tipped_step >= 0) {
      std::printf(
          "         the predictive gate's verdict at the threshold went differently at step %d (risk: host "
          "%.7g, device %.7g): the closed loops diverge from there, compared up to it\n",
          c.tipped_step, static_cast<double>(c.host_risk), static_cast<double>(c.device_risk));
    }
  }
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
  std::string boards;
  for (const std::string& name : pil::supported_boards())
    boards += (boards.empty() ? "" : ", ") + name + " (" + pil::board_description(name) + ")";
  cmd->add_option("--board", args->board, "Emulated board: " + boards)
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
    // As the host evaluation: forced exports run too (`inspect` shows the override), with the
    // same gate and fallback.
    pil_options.accept_forced_export = true;
    pil_options.predictive = predictive_mode(options.gate);
    for (const double a : options.fallback_action) pil_options.fallback_offset.push_back(static_cast<float>(a));
    const auto device_plant = make_plant(task);
    pil::PilReport device;
    try {
      device = pil::run_pil(*device_plant, blob.bytes, pil_options);
    } catch (const pil::PilError& error) {
      throw CliError(ExitCode::kPilFailure, std::string("processor-in-the-loop failed: ") + error.what());
    }
    std::printf("%s: %d episodes x %d steps on %s (%s), firmware %s\n", task.config.name.c_str(), options.episodes,
                options.steps, device.board.c_str(), pil::board_description(device.board).c_str(),
                device.firmware.string().c_str());
    const EvalReport device_report = as_eval_report(device);
    const PilComparison comparison =
        compare_device_with_host(host, device_report, static_cast<double>(blob.blob->metadata.risk_threshold));
    print_comparison(host, device_report, comparison);
    std::printf("%s\n", fmt::format("mean return: host {:.5f}, device {:.5f}; gate interventions: host {}, device {}",
                                    host.mean_return, device.mean_return, host.interventions, device.interventions)
                            .c_str());
    if (options.gate != EvalGate::kPlain) {
      std::printf("%s\n",
                  fmt::format("predictive gate: host {} fallbacks and {} shrunk actions, device {} and {}",
                              host.predicted_unsafe, host.shrunk, device_report.predicted_unsafe, device_report.shrunk)
                      .c_str());
    }
    std::printf("instructions per control step (gate + policy, -icount): min %u, median %u, max %u\n",
                device.instructions.min, device.instructions.median, device.instructions.max);
    if (!comparison.agree()) {
      throw CliError(ExitCode::kPilDisagrees,
                     "device and host disagree: " + comparison.disagreement(host, device_report));
    }
    const auto tipped = std::count_if(comparison.episodes.begin(), comparison.episodes.end(),
                                      [](const PilEpisodeComparison& c) { return c.tipped_step >= 0; });
    std::printf(
        "device and host agree within the float32 tolerance (%.0e relative), with the same gate interventions "
        "at the same steps%s\n",
        kPilReturnTolerance,
        tipped == 0 ? ""
                    : fmt::format(" ({} episodes up to a predictive-gate verdict at the threshold, within {:.0e} of "
                                  "epsilon, that float32 rounding tipped differently)",
                                  tipped, kPilRiskTolerance)
                          .c_str());
  });
}

}  // namespace safepilco::cli
