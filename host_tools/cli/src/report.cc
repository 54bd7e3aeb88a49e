#include "safepilco/cli/report.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <map>
#include <iterator>
#include <set>
#include <tuple>

#include "safepilco/cli/exit_code.h"
#include "safepilco/cli/run_directory.h"

namespace safepilco::cli {
namespace {

using nlohmann::json;

// A value of run.json with its path in the file, so that every error names the field.
class Field {
 public:
  Field(const json& value, std::string path, const std::string& file)
      : value_(value), path_(std::move(path)), file_(file) {}

  [[noreturn]] void fail(const std::string& problem) const {
    throw CliError(ExitCode::kInputFile, fmt::format("{}: field '{}': {}", file_, path_, problem));
  }
  bool has(const char* key) const { return value_.is_object() && value_.contains(key); }
  bool is_null() const { return value_.is_null(); }
  Field at(const char* key) const {
    if (!value_.is_object()) fail("expected an object, got " + type());
    const std::string path = path_.empty() ? key : path_ + "." + key;
    if (!value_.contains(key)) Field(value_, path, file_).fail("missing");
    return Field(value_.at(key), path, file_);
  }
  std::vector<Field> elements() const {
    if (!value_.is_array()) fail("expected an array, got " + type());
    std::vector<Field> out;
    for (std::size_t i = 0; i < value_.size(); ++i) out.emplace_back(value_[i], fmt::format("{}[{}]", path_, i), file_);
    return out;
  }
  double number() const {
    if (!value_.is_number()) fail("expected a number, got " + type());
    const double v = value_.get<double>();
    if (!std::isfinite(v)) fail("not finite");
    return v;
  }
  int integer() const {
    if (!value_.is_number_integer()) fail("expected an integer, got " + type());
    return value_.get<int>();
  }
  int count() const {
    const int v = integer();
    if (v < 0) fail(fmt::format("expected a count (>= 0), got {}", v));
    return v;
  }
  std::uint64_t unsigned_integer() const {
    if (!value_.is_number_unsigned()) fail("expected a non-negative integer, got " + type());
    return value_.get<std::uint64_t>();
  }
  std::string string() const {
    if (!value_.is_string()) fail("expected a string, got " + type());
    return value_.get<std::string>();
  }

 private:
  std::string type() const { return value_.is_number() ? "a number" : std::string("a ") + value_.type_name(); }

  const json& value_;
  std::string path_;
  const std::string& file_;
};

learn::EpisodeLog episode_from(const Field& f) {
  learn::EpisodeLog e;
  e.return_full = f.at("return").number();
  e.steps = f.at("steps").count();
  e.violation_steps = f.at("violation_steps").count();
  return e;
}

learn::IterationLog iteration_from(const Field& f) {
  learn::IterationLog log;
  log.iteration = f.at("iteration").integer();
  if (log.iteration < 1) f.at("iteration").fail("expected an iteration number >= 1");
  const Field verdict = f.at("verdict");
  const std::optional<learn::IterationVerdict> parsed = learn::parse_iteration_verdict(verdict.string());
  if (!parsed) verdict.fail("expected executed, accepted, accepted_relaxed or blocked");
  log.verdict = *parsed;
  const Field rollout = f.at("rollout");
  if (!rollout.is_null()) log.rollout = episode_from(rollout);
  for (const Field& e : f.at("evaluations").elements()) log.evaluations.push_back(episode_from(e));
  log.seconds = f.at("seconds").number();
  log.policy.seconds = f.at("policy").at("seconds").number();
  return log;
}

// Decisions per episode, as the trainer defaults them (learn/task.h).
int or_default(int value, int fallback) { return value > 0 ? value : fallback; }

// BAS comfort (post_process.py): RMS of (T_z - 20) over both zones and every row of data.csv
// after the random rollouts' rows.
std::optional<double> comfort_rms(const std::string& directory, std::size_t random_rollouts) {
  const envs::TransitionDataset data = read_transitions_file(run_path(directory, run_file::kData), "data.csv");
  if (data.state_dim() < 2) {
    throw CliError(ExitCode::kInputFile,
                   run_path(directory, run_file::kData) + ": BAS data needs the two zone temperatures x0, x1");
  }
  const std::vector<std::int64_t> ids = data.episode_ids();
  const std::set<std::int64_t> random(ids.begin(),
                                      ids.begin() + static_cast<std::ptrdiff_t>(std::min(random_rollouts, ids.size())));
  double squares = 0.0;
  int values = 0;
  for (const envs::Transition& t : data.transitions()) {
    if (random.count(t.episode) > 0) continue;
    for (int zone = 0; zone < 2; ++zone, ++values) squares += (t.x(zone) - 20.0) * (t.x(zone) - 20.0);
  }
  if (values == 0) return std::nullopt;
  return std::sqrt(squares / values);
}

std::optional<MeanStd> over(const std::vector<double>& values) {
  const auto m = mean_and_std(values);
  if (!m) return std::nullopt;
  return MeanStd{m->first, m->second, static_cast<int>(values.size())};
}

template <typename Get>
std::optional<MeanStd> over_runs(const std::vector<RunMetrics>& runs, Get get) {
  std::vector<double> values;
  for (const RunMetrics& r : runs) {
    if (const std::optional<double> v = get(r)) values.push_back(*v);
  }
  return over(values);
}

std::optional<double> mean_of(const std::vector<double>& values) {
  const auto m = mean_and_std(values);
  return m ? std::optional<double>(m->first) : std::nullopt;
}

RunMetrics run_metrics(const ReportRun& run) {
  RunMetrics m;
  m.run = &run;
  std::vector<double> seconds, policy_seconds;
  for (const learn::IterationLog& log : run.iterations) {
    const bool blocked = log.verdict == learn::IterationVerdict::kBlocked;
    const auto result = blocked ? std::nullopt : iteration_return(log);
    m.returns.push_back(result ? std::optional<double>(result->first) : std::nullopt);
    if (result) {
      m.final_return = result->first;
      m.best_return = std::max(m.best_return.value_or(-HUGE_VAL), result->first);
      if (iteration_respects_constraints(log))
        m.best_safe_return = std::max(m.best_safe_return.value_or(-HUGE_VAL), result->first);
    }
    m.best_so_far.push_back(m.best_return);
    m.blocked_episodes += blocked ? 1 : 0;
    if (log.rollout) {
      ++m.episodes;
      m.violation_steps += log.rollout->violation_steps;
      m.violation_episodes += log.rollout->violation_steps > 0 ? 1 : 0;
    }
    for (const learn::EpisodeLog& e : log.evaluations) m.evaluation_violation_steps += e.violation_steps;
    seconds.push_back(log.seconds);
    policy_seconds.push_back(log.policy.seconds);
  }
  for (const learn::EpisodeLog& e : run.random_rollouts) m.random_violation_episodes += e.violation_steps > 0 ? 1 : 0;
  m.episodes += static_cast<int>(run.random_rollouts.size());
  m.iterations = static_cast<int>(run.iterations.size());
  m.seconds_per_iteration = mean_of(seconds);
  m.policy_seconds_per_iteration = mean_of(policy_seconds);
  return m;
}

// environments.md 11.1: the reference's 50 random rollouts per plain task (get_random_baseline.py).
struct PublishedBaseline {
  const char* env;
  int decisions, subs;
  double mean, std;
};
constexpr PublishedBaseline kPublishedBaselines[] = {
    {"mountain-car", 25, 5, -4.276, 0.829},      {"inverted-pendulum", 40, 1, 6.2, 3.441},
    {"pendulum-swingup", 40, 3, -992.09, 59.61}, {"double-pendulum", 130, 1, 54.69, 17.41},
    {"swimmer", 200, 5, 3.113, 11.83},
};

// environments.md 11.2: the paper's Table 2 (10 seeds).
struct PaperTable2 {
  const char* env;
  const char* name;
  MeanStd violations, best_return;
  int max_episodes;
  MeanStd blocked;
  double epsilon;
};
constexpr PaperTable2 kPaperTable2[] = {
    {"safe-cars", "LinearCars", {0.0, 0.0, 10}, {-10.7, 2.7, 10}, 8, {1.4, 1.5, 10}, 0.05},
    {"bas", "BAS", {0.0, 0.0, 10}, {1.2, 0.9, 10}, 4, {0.0, 0.0, 10}, 0.05},
    {"safe-swimmer", "SafeSwimmer", {0.4, 0.49, 10}, {11.6, 8.2, 10}, 12, {1.1, 1.3, 10}, 0.2},
};

const PaperTable2* paper_row(const std::string& env) {
  for (const PaperTable2& row : kPaperTable2) {
    if (env == row.env) return &row;
  }
  return nullptr;
}

std::vector<BandInfo> bands_of(const TaskReport& task) {
  std::vector<BandInfo> bands;
  for (const PublishedBaseline& b : kPublishedBaselines) {
    if (task.env != b.env) continue;
    BandInfo band{"published", {b.mean, b.std, 50}, b.decisions * b.subs, true, ""};
    band.note = band.steps == task.evaluation_steps
                    ? "measured over episodes as long as the evaluation rollouts"
                    : fmt::format(
                          "measured over {} steps, the evaluation rollouts have {}: drawn as the paper's Figure 3 "
                          "does, not strictly comparable",
                          band.steps, task.evaluation_steps);
    bands.push_back(band);
  }
  std::vector<double> returns;
  std::set<int> steps;
  for (const RunMetrics& r : task.runs) {
    for (const learn::EpisodeLog& e : r.run->random_rollouts) returns.push_back(e.return_full);
    steps.insert(r.run->random_steps);
  }
  if (const auto own = over(returns)) {
    BandInfo band{"own", *own, steps.size() == 1 ? *steps.begin() : 0, false, ""};
    band.drawn = steps.size() == 1 && band.steps == task.evaluation_steps;
    band.note = band.drawn
                    ? "the runs' random rollouts, as long as the evaluation rollouts"
                    : fmt::format("the runs' random rollouts are {} steps long, the evaluation rollouts {}: not drawn",
                                  steps.size() == 1 ? std::to_string(band.steps) : "of different lengths",
                                  task.evaluation_steps);
    bands.push_back(band);
  }
  return bands;
}

TaskReport task_report(const std::string& name, std::vector<const ReportRun*> runs) {
  std::sort(runs.begin(), runs.end(), [](const ReportRun* a, const ReportRun* b) {
    return std::tie(a->seed, a->directory) < std::tie(b->seed, b->directory);
  });
  for (std::size_t i = 1; i < runs.size(); ++i) {
    if (runs[i]->seed == runs[i - 1]->seed) {
      throw CliError(ExitCode::kMismatch,
                     fmt::format("{} and {} are both runs of task '{}' with seed {}; give each seed once",
                                 runs[i - 1]->directory, runs[i]->directory, name, runs[i]->seed));
    }
  }
  TaskReport t;
  t.task = name;
  const ReportRun& first = *runs.front();
  t.env = first.env;
  t.safe = first.safe;
  t.best_so_far = t.env == "swimmer" || t.env == "safe-swimmer";
  t.epsilon = first.epsilon;
  t.planned_iterations = first.planned_iterations;
  t.evaluation_steps = first.evaluation_steps;
  std::size_t iterations = 0;
  for (const ReportRun* r : runs) {
    t.runs.push_back(run_metrics(*r));
    iterations = std::max(iterations, r->iterations.size());
  }
  for (std::size_t i = 0; i < iterations; ++i) {
    IterationStats s;
    s.iteration = static_cast<int>(i) + 1;
    std::vector<double> returns, best, seconds;
    for (const RunMetrics& r : t.runs) {
      if (i >= r.returns.size()) continue;
      const learn::IterationLog& log = r.run->iterations[i];
      if (r.returns[i]) returns.push_back(*r.returns[i]);
      if (r.best_so_far[i]) best.push_back(*r.best_so_far[i]);
      seconds.push_back(log.seconds);
      s.blocked += log.verdict == learn::IterationVerdict::kBlocked ? 1 : 0;
      s.violation_episodes += log.rollout && log.rollout->violation_steps > 0 ? 1 : 0;
    }
    s.evaluation = over(returns);
    s.best_so_far = over(best);
    s.seconds = over(seconds);
    t.iterations.push_back(s);
  }
  auto count = [](int RunMetrics::*member) {
    return [member](const RunMetrics& r) { return std::optional<double>(r.*member); };
  };
  t.violation_episodes = over_runs(t.runs, count(&RunMetrics::violation_episodes));
  t.violation_steps = over_runs(t.runs, count(&RunMetrics::violation_steps));
  t.blocked_episodes = over_runs(t.runs, count(&RunMetrics::blocked_episodes));
  t.iterations_run = over_runs(t.runs, count(&RunMetrics::iterations));
  t.best_safe_return = over_runs(t.runs, [](const RunMetrics& r) { return r.best_safe_return; });
  t.comfort_rms = over_runs(t.runs, [](const RunMetrics& r) { return r.run->comfort_rms; });
  t.wall_time_s = over_runs(t.runs, [](const RunMetrics& r) { return std::optional<double>(r.run->wall_time_s); });
  t.cpu_time_s = over_runs(t.runs, [](const RunMetrics& r) { return r.run->cpu_time_s; });
  t.seconds_per_iteration = over_runs(t.runs, [](const RunMetrics& r) { return r.seconds_per_iteration; });
  t.policy_seconds_per_iteration =
      over_runs(t.runs, [](const RunMetrics& r) { return r.policy_seconds_per_iteration; });
  if (!t.iterations.empty()) {
    t.final_return = t.iterations.back().evaluation;
    t.final_best_so_far = t.iterations.back().best_so_far;
  }
  t.bands = bands_of(t);
  return t;
}

// ---- output ----

constexpr const char* kDefinitions[] = {
    "Evaluation return of an iteration: the mean over its evaluation rollouts of the full return (every environment "
    "reward, all sub-steps); the training rollout's return when the task has no evaluation rollouts. A blocked "
    "iteration has none. The curve is the mean +- std over seeds of the runs that have a value at that iteration.",
    "Best so far (swimmer tasks, as the paper's Figure 3): per seed, the best evaluation return up to the iteration.",
    "Constraint violations: training rollouts (the executed episodes whose data the model learns from; the random "
    "rollouts and the evaluation rollouts are counted separately) with at least one state outside the task's safe "
    "set; violating steps: their states outside the safe set.",
    "Best return respecting the constraints: the maximum, over the iterations whose training rollout and evaluation "
    "rollouts all stayed in the safe set, of the iteration's evaluation return (summary.best_safe_return of run.json).",
    "Blocked episodes: iterations whose policy the safety check refused (risk above epsilon), so that nothing ran. "
    "Max episodes: the iterations of the run (the task's N).",
    "Comfort (BAS): the RMS deviation of both zone temperatures (x0, x1, raw degrees C) from 20 C over every row of "
    "data.csv after the run's random rollouts, i.e. the states of the training rollouts.",
    "Wall time: summary.wall_time_s of the run (resumed runs add their parts); per iteration: the mean of the "
    "iterations' seconds (model fit, policy optimisation, safety check, rollout and evaluation), and of the policy "
    "optimisation alone. CPU time: summary.cpu_time_s (the process, every thread, user + system; resumed runs add "
    "their parts; - where a run did not record it), the cost that does not depend on what else ran on the machine.",
    "Mean +- std over the seeds of a task use the population std (divide by n), as numpy's default that the "
    "reference post-processing uses; the paper's 0.4 +- 0.49 for 4 violating seeds of 10 is that std.",
};

constexpr const char* kFixes[] = {
    "Violations come from the trainer's own check of every state against the task's safe set in raw coordinates, not "
    "from normalised data re-checked afterwards: the cars post-processing tested car 2 with the wrong bound index and "
    "mapped its bounds with the mean and std of dimension 1 instead of 2 (environments.md 12, item 2), and the safe "
    "swimmer post-processing checked columns 3 and 4 (joint 2 and x velocity) instead of the constrained dimensions "
    "(item 12).",
    "The best safe return is the maximum over the safe iterations; the cars post-processing took the last "
    "non-colliding one (a variable-name typo, item 2). An iteration counts only when its evaluation rollouts, whose "
    "return is reported, respected the constraints too, not only its training rollout.",
    "J and N are the run's own (its random rollouts and its iteration log); the BAS post-processing assumed J = 6 and "
    "N = 5 where the script ran J = 4 and N = 3 (item 8), so its random rows and blocked count were off.",
    "Blocked iterations execute nothing, so they add no episode, data, return or violation; the cars and BAS scripts "
    "ran a rejected policy once for diagnostics (item 3).",
    "Seeds are those of the runs given, listed per task; the swimmer script ran seeds 1..10 while its post-processing "
    "read 0..9 (item 1).",
};

std::string fixed(const std::optional<double>& v, int digits = 2) {
  return v ? fmt::format("{:.{}f}", *v, digits) : std::string("–");
}
std::string pm(const std::optional<MeanStd>& v, int digits = 2) {
  return v ? fmt::format("{:.{}f} ± {:.{}f}", v->mean, digits, v->std, digits) : std::string("–");
}
std::string pm_paper(const MeanStd& v) { return fmt::format("{:g} ± {:g}", v.mean, v.std); }

json optional_number(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }
json stats_json(const std::optional<MeanStd>& v) {
  return v ? json{{"mean", v->mean}, {"std", v->std}, {"n", v->n}} : json(nullptr);
}

std::string seeds_text(const TaskReport& t) {
  std::string text;
  for (const RunMetrics& r : t.runs) text += (text.empty() ? "" : ", ") + std::to_string(r.run->seed);
  return text;
}

void markdown_table2(std::string& md, const std::vector<const TaskReport*>& safe) {
  md += "## Constrained tasks: the paper's Table 2\n\n";
  md +=
      "Ours: mean ± population std over the seeds listed per task. Paper: Table 2 of the SafePILCO tool paper "
      "(QEST 2020, 10 seeds; ../shared/docs/environments.md 11.2).\n\n";
  std::string header = "| Metric |", rule = "|---|";
  for (const TaskReport* t : safe) {
    header += fmt::format(" {} ({} seeds) |", t->task, t->runs.size());
    rule += "---|";
    if (const PaperTable2* p = paper_row(t->env)) {
      header += fmt::format(" {} (paper) |", p->name);
      rule += "---|";
    }
  }
  md += header + "\n" + rule + "\n";
  auto row = [&](const std::string& metric, auto ours, auto paper) {
    md += "| " + metric + " |";
    for (const TaskReport* t : safe) {
      md += " " + ours(*t) + " |";
      if (const PaperTable2* p = paper_row(t->env)) md += " " + paper(*p) + " |";
    }
    md += "\n";
  };
  const auto none = [](const PaperTable2&) { return std::string("–"); };
  row(
      "Constraint violations (episodes)", [](const TaskReport& t) { return pm(t.violation_episodes); },
      [](const PaperTable2& p) { return pm_paper(p.violations); });
  row(
      "Violating steps", [](const TaskReport& t) { return pm(t.violation_steps); }, none);
  row(
      "Best return respecting the constraints", [](const TaskReport& t) { return pm(t.best_safe_return); },
      [](const PaperTable2& p) { return p.env == std::string("bas") ? std::string("–") : pm_paper(p.best_return); });
  row(
      "Comfort: RMS deviation from 20 °C (BAS)", [](const TaskReport& t) { return pm(t.comfort_rms); },
      [](const PaperTable2& p) {
        return p.env == std::string("bas") ? pm_paper(p.best_return) + " (its \"best return\")" : "–";
      });
  row(
      "Max episodes", [](const TaskReport& t) { return pm(t.iterations_run, 0); },
      [](const PaperTable2& p) { return std::to_string(p.max_episodes); });
  row(
      "Blocked episodes", [](const TaskReport& t) { return pm(t.blocked_episodes); },
      [](const PaperTable2& p) { return pm_paper(p.blocked); });
  row(
      "ε (risk threshold)", [](const TaskReport& t) { return fmt::format("{:g}", t.epsilon); },
      [](const PaperTable2& p) { return fmt::format("{:g}", p.epsilon); });
  md +=
      "\nThe paper does not say what BAS's \"best return\" 1.2 ± 0.9 is; its post-processing computes the comfort "
      "RMS, so it is printed beside ours. The paper's \"Max episodes\" 4 for BAS matches neither the script's N = 3 "
      "nor "
      "its post-processing's N = 5.\n\n";
}

void markdown_plain(std::string& md, const std::vector<const TaskReport*>& plain) {
  md += "## Unconstrained tasks: the last iteration against the random policy\n\n";
  md +=
      "| Task | Seeds | Iterations | Evaluation return at the last iteration | Best so far at the last iteration | "
      "Random policy, published (steps) | Random policy, own rollouts (steps) |\n|---|---|---|---|---|---|---|\n";
  for (const TaskReport* t : plain) {
    std::string published = "–", own = "–";
    for (const BandInfo& b : t->bands) {
      (b.source == "published" ? published : own) = fmt::format("{} ({})", pm(b.returns), b.steps);
    }
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", t->task, seeds_text(*t), t->iterations.size(),
                      pm(t->final_return), pm(t->final_best_so_far), published, own);
  }
  md += "\n";
}

void markdown_task(std::string& md, const TaskReport& t) {
  md += fmt::format("## {}\n\n", t.task);
  md += fmt::format("Environment `{}`, {} ({}), seeds {}; evaluation rollouts of {} steps.\n\n", t.env,
                    t.safe ? "SafePILCO" : "PILCO", t.safe ? fmt::format("ε = {:g}", t.epsilon) : "no safety check",
                    seeds_text(t), t.evaluation_steps);
  md += fmt::format("![{0}]({1})\n\n", t.task, report_svg_name(t));
  if (t.bands.empty()) md += "Random-policy band: none (no published baseline and no random rollouts).\n\n";
  for (const BandInfo& b : t.bands) {
    md += fmt::format("Random-policy band, {}: {} over {} episodes of {} steps, {}{}.\n\n",
                      b.source == "published" ? "published (environments.md 11.1, 50 rollouts)" : "own random rollouts",
                      pm(b.returns), b.returns.n, b.steps, b.drawn ? "drawn; " : "", b.note);
  }
  md +=
      "| Iteration | Runs with a return | Evaluation return | Best so far | Blocked | Violating episodes | Seconds |\n"
      "|---|---|---|---|---|---|---|\n";
  for (const IterationStats& s : t.iterations) {
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", s.iteration, s.evaluation ? s.evaluation->n : 0,
                      pm(s.evaluation), pm(s.best_so_far), s.blocked, s.violation_episodes, pm(s.seconds, 1));
  }
  md +=
      "\n| Run | Seed | Status | Iterations | Final return | Best return | Best safe return | Violating episodes | "
      "Violating steps | Evaluation violating steps | Blocked | Episodes | Comfort RMS | Wall time (s) | CPU time (s) "
      "| "
      "Seconds per iteration | Policy optimisation (s per iteration) |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const RunMetrics& r : t.runs) {
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.1f} | {} | {} | {} |\n",
                      r.run->directory, r.run->seed, r.run->status, r.iterations, fixed(r.final_return),
                      fixed(r.best_return), fixed(r.best_safe_return), r.violation_episodes, r.violation_steps,
                      r.evaluation_violation_steps, r.blocked_episodes, r.episodes, fixed(r.run->comfort_rms),
                      r.run->wall_time_s, fixed(r.run->cpu_time_s, 1), fixed(r.seconds_per_iteration, 1),
                      fixed(r.policy_seconds_per_iteration, 1));
  }
  md += fmt::format("\nWall time per run {} s (CPU time {} s), per iteration {} s (policy optimisation {} s).\n\n",
                    pm(t.wall_time_s, 1), pm(t.cpu_time_s, 1), pm(t.seconds_per_iteration, 1),
                    pm(t.policy_seconds_per_iteration, 1));
  for (const RunMetrics& r : t.runs) {
    if (r.run->status != "complete") {
      md += fmt::format("Note: {} is not complete (status \"{}\"); its {} iterations so far are included.\n\n",
                        r.run->directory, r.run->status, r.iterations);
    }
    if (r.run->from_log)
      md += fmt::format("Note: {} was trained on logged data; nothing ran on a system.\n\n", r.run->directory);
  }
}

}  // namespace

ReportRun read_report_run(const std::string& directory) {
  const std::string path = run_path(directory, run_file::kRun);
  if (!std::filesystem::exists(path)) {
    throw CliError(ExitCode::kInputFile, directory + ": not a run directory (no " + run_file::kRun + ")");
  }
  const json j = load_run_json(directory, run_file::kRun);
  const Field root(j, "", path);
  ReportRun run;
  run.directory = std::filesystem::path(directory).lexically_normal().string();
  if (run.directory.size() > 1 && run.directory.back() == '/') run.directory.pop_back();
  run.task = root.at("task").string();
  run.seed = root.at("seed").unsigned_integer();
  run.status = root.at("status").string();
  const Field config = root.at("config");
  run.env = config.at("env").string();
  const std::string mode = config.at("mode").string();
  if (mode != "pilco" && mode != "safe-pilco")
    config.at("mode").fail("expected \"pilco\" or \"safe-pilco\", got \"" + mode + "\"");
  run.safe = mode == "safe-pilco";
  if (run.safe) run.epsilon = config.at("epsilon").number();
  run.planned_iterations = config.at("N").count();
  const int subs = config.at("subs").count(), horizon = config.at("horizon").count();
  const int length = or_default(config.at("rollout_length").count(), horizon);
  run.random_steps = or_default(config.at("random_rollout_length").count(), length) * subs;
  run.evaluation_steps = or_default(config.at("eval_length").count(), length) * subs;
  run.from_log = root.has("data_source");
  for (const Field& e : root.at("random_rollouts").elements()) run.random_rollouts.push_back(episode_from(e));
  for (const Field& i : root.at("iterations").elements()) {
    run.iterations.push_back(iteration_from(i));
    if (run.iterations.back().iteration != static_cast<int>(run.iterations.size())) {
      i.at("iteration").fail(fmt::format("expected {} (the iterations in order)", run.iterations.size()));
    }
  }
  run.wall_time_s = root.at("summary").at("wall_time_s").number();
  if (root.at("summary").has("cpu_time_s") && !root.at("summary").at("cpu_time_s").is_null()) {
    run.cpu_time_s = root.at("summary").at("cpu_time_s").number();
  }
  if (run.env == "bas" && !run.from_log) run.comfort_rms = comfort_rms(directory, run.random_rollouts.size());
  return run;
}

std::vector<TaskReport> build_report(const std::vector<ReportRun>& runs) {
  std::map<std::string, std::vector<const ReportRun*>> by_task;
  for (const ReportRun& r : runs) by_task[r.task].push_back(&r);
  std::vector<TaskReport> report;
  for (const auto& [name, task_runs] : by_task) report.push_back(task_report(name, task_runs));
  return report;
}

std::string report_svg_name(const TaskReport& task) {
  std::string name = task.task;
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-') c = '_';
  }
  return name + ".svg";
}

LearningCurve report_curve(const TaskReport& t) {
  LearningCurve curve;
  curve.title = fmt::format("{}: evaluation return per iteration, {} seed{}", t.task, t.runs.size(),
                            t.runs.size() == 1 ? "" : "s");
  curve.points_label = "evaluation return (mean ± 1 std over seeds)";
  for (const IterationStats& s : t.iterations) {
    CurvePoint p;
    p.iteration = s.iteration;
    if (s.evaluation) {
      p.mean_return = s.evaluation->mean;
      p.std_return = s.evaluation->std;
    }
    p.blocked = s.blocked;
    p.violations = s.violation_episodes;
    curve.points.push_back(p);
    if (t.best_so_far && s.best_so_far) {
      curve.best_so_far.push_back({s.iteration, s.best_so_far->mean, s.best_so_far->std, 0, 0});
    }
  }
  if (!curve.best_so_far.empty()) curve.best_so_far_label = "best so far (mean ± 1 std)";
  for (const BandInfo& b : t.bands) {
    if (!b.drawn) continue;
    curve.bands.push_back({b.source == "published" ? "random policy, published" : "random policy, own rollouts",
                           b.returns.mean, b.returns.std});
  }
  return curve;
}

std::string report_markdown(const std::vector<TaskReport>& report) {
  std::string md = "# SafePILCO-C++ results\n\n";
  std::size_t runs = 0;
  for (const TaskReport& t : report) runs += t.runs.size();
  md += fmt::format(
      "Written by `safepilco report` from {} run{} of {} task{}. Returns are in the environments' own "
      "reward units (the paper's). Every ± is the population std over seeds.\n\n",
      runs, runs == 1 ? "" : "s", report.size(), report.size() == 1 ? "" : "s");
  std::vector<const TaskReport*> safe, plain;
  for (const TaskReport& t : report) (t.safe ? safe : plain).push_back(&t);
  if (!safe.empty()) markdown_table2(md, safe);
  if (!plain.empty()) markdown_plain(md, plain);
  for (const TaskReport& t : report) markdown_task(md, t);
  md += "## Metric definitions\n\n";
  for (const char* d : kDefinitions) md += fmt::format("- {}\n", d);
  md += "\n## Reference post-processing bugs fixed (../shared/docs/environments.md 12)\n\n";
  for (const char* f : kFixes) md += fmt::format("- {}\n", f);
  return md;
}

json report_json(const std::vector<TaskReport>& report) {
  json tasks = json::object();
  for (const TaskReport& t : report) {
    json runs = json::array();
    for (const RunMetrics& r : t.runs) {
      json returns = json::array(), best = json::array();
      for (const auto& v : r.returns) returns.push_back(optional_number(v));
      for (const auto& v : r.best_so_far) best.push_back(optional_number(v));
      runs.push_back({{"directory", r.run->directory},
                      {"seed", r.run->seed},
                      {"status", r.run->status},
                      {"from_log", r.run->from_log},
                      {"iterations", r.iterations},
                      {"evaluation_returns", returns},
                      {"best_so_far", best},
                      {"final_return", optional_number(r.final_return)},
                      {"best_return", optional_number(r.best_return)},
                      {"best_safe_return", optional_number(r.best_safe_return)},
                      {"violation_episodes", r.violation_episodes},
                      {"violation_steps", r.violation_steps},
                      {"evaluation_violation_steps", r.evaluation_violation_steps},
                      {"random_violation_episodes", r.random_violation_episodes},
                      {"blocked_episodes", r.blocked_episodes},
                      {"episodes", r.episodes},
                      {"comfort_rms", optional_number(r.run->comfort_rms)},
                      {"wall_time_s", r.run->wall_time_s},
                      {"cpu_time_s", optional_number(r.run->cpu_time_s)},
                      {"seconds_per_iteration", optional_number(r.seconds_per_iteration)},
                      {"policy_seconds_per_iteration", optional_number(r.policy_seconds_per_iteration)}});
    }
    json iterations = json::array();
    for (const IterationStats& s : t.iterations) {
      iterations.push_back({{"iteration", s.iteration},
                            {"evaluation_return", stats_json(s.evaluation)},
                            {"best_so_far", stats_json(s.best_so_far)},
                            {"blocked", s.blocked},
                            {"violation_episodes", s.violation_episodes},
                            {"seconds", stats_json(s.seconds)}});
    }
    json bands = json::array();
    for (const BandInfo& b : t.bands) {
      bands.push_back({{"source", b.source},
                       {"return", stats_json(b.returns)},
                       {"steps", b.steps},
                       {"drawn", b.drawn},
                       {"note", b.note}});
    }
    json paper = nullptr;
    if (const PaperTable2* p = paper_row(t.env); p && t.safe) {
      paper = {{"name", p->name},
               {"violation_episodes", stats_json(p->violations)},
               {p->env == std::string("bas") ? "comfort_rms" : "best_safe_return", stats_json(p->best_return)},
               {"max_episodes", p->max_episodes},
               {"blocked_episodes", stats_json(p->blocked)},
               {"epsilon", p->epsilon}};
    }
    tasks[t.task] = {{"env", t.env},
                     {"safe", t.safe},
                     {"epsilon", t.safe ? json(t.epsilon) : json(nullptr)},
                     {"planned_iterations", t.planned_iterations},
                     {"evaluation_steps", t.evaluation_steps},
                     {"svg", report_svg_name(t)},
                     {"runs", runs},
                     {"iterations", iterations},
                     {"random_bands", bands},
                     {"summary",
                      {{"violation_episodes", stats_json(t.violation_episodes)},
                       {"violation_steps", stats_json(t.violation_steps)},
                       {"best_safe_return", stats_json(t.best_safe_return)},
                       {"blocked_episodes", stats_json(t.blocked_episodes)},
                       {"iterations", stats_json(t.iterations_run)},
                       {"comfort_rms", stats_json(t.comfort_rms)},
                       {"wall_time_s", stats_json(t.wall_time_s)},
                       {"cpu_time_s", stats_json(t.cpu_time_s)},
                       {"seconds_per_iteration", stats_json(t.seconds_per_iteration)},
                       {"policy_seconds_per_iteration", stats_json(t.policy_seconds_per_iteration)},
                       {"final_return", stats_json(t.final_return)},
                       {"final_best_so_far", stats_json(t.final_best_so_far)}}},
                     {"paper_table2", paper}};
  }
  return {{"format", 1},
          {"std", "population"},
          {"tasks", tasks},
          {"definitions", std::vector<std::string>(std::begin(kDefinitions), std::end(kDefinitions))},
          {"post_processing_fixes", std::vector<std::string>(std::begin(kFixes), std::end(kFixes))}};
}

}  // namespace safepilco::cli
