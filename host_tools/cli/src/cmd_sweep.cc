// safepilco sweep TASK... --seeds LIST: one `safepilco train` per (task, seed) cell, each into its
// own run directory ROOT/<task>-seed<S>, run by an existing engine: GNU parallel on this machine,
// or a Slurm job array (the script and the command list are written, the user submits them).
// Cells whose run.json says "complete" are left out, interrupted ones continue with --resume, and
// every command holds a lock on its cell (flock), so no cell ever runs twice at once, even when
// two sweeps or a sweep and an array job overlap.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fmt/format.h>
#include <map>
#include <sstream>
#include <thread>

#include "commands.h"
#include "safepilco/cli/atomic_file.h"
#include "safepilco/cli/exit_code.h"
#include "safepilco/cli/run_directory.h"
#include "safepilco/cli/task_file.h"
#include "safepilco/cli/task_overrides.h"

extern char** environ;

namespace safepilco::cli {
namespace {

namespace fs = std::filesystem;

// flock's exit code when another process holds the cell's lock.
constexpr int kLockedExitCode = 75;
constexpr const char* kCommandsFile = "commands.txt";
constexpr const char* kJoblogFile = "parallel.joblog";
constexpr const char* kSlurmScript = "sweep.sbatch";
constexpr const char* kLockDirectory = ".locks";
constexpr const char* kRecordDirectory = "sweeps";

struct SweepArgs {
  std::vector<std::string> tasks;
  std::string seeds;
  std::string root = "runs/sweep";
  std::vector<std::string> sets;
  int jobs = 1;
  bool slurm = false;
  bool dry_run = false;
  std::string partition;
  std::string time;
  int cpus = 0;
};

enum class CellState { kNew, kInterrupted, kComplete };

struct Cell {
  std::string task_name;
  std::string task_argument;  // what `train` gets: a built-in name or an absolute path
  std::uint64_t seed = 0;
  fs::path directory;
  CellState state = CellState::kNew;
  std::string command;  // one shell command line
};

// "0-9", "0,1,2" or "0-4,7": sorted, without repeats.
std::vector<std::uint64_t> parse_seeds(const std::string& text) {
  auto number = [&](std::string_view part) {
    std::uint64_t value = 0;
    const auto [end, error] = std::from_chars(part.data(), part.data() + part.size(), value);
    if (part.empty() || error != std::errc() || end != part.data() + part.size()) {
      throw CliError(ExitCode::kUsage,
                     fmt::format("--seeds '{}': '{}' is not a seed (a non-negative integer)", text, part));
    }
    return value;
  };
  std::vector<std::uint64_t> seeds;
  std::string_view rest = text;
  while (true) {
    const std::size_t comma = rest.find(',');
    const std::string_view part = rest.substr(0, comma);
    const std::size_t dash = part.find('-');
    if (dash == std::string_view::npos) {
      seeds.push_back(number(part));
    } else {
      const std::uint64_t first = number(part.substr(0, dash)), last = number(part.substr(dash + 1));
      if (first > last)
        throw CliError(ExitCode::kUsage, fmt::format("--seeds '{}': the range '{}' is empty", text, part));
      if (last - first >= 100000)
        throw CliError(ExitCode::kUsage, fmt::format("--seeds '{}': the range '{}' is too long", text, part));
      for (std::uint64_t s = first; s <= last; ++s) seeds.push_back(s);
    }
    if (comma == std::string_view::npos) break;
    rest = rest.substr(comma + 1);
  }
  std::sort(seeds.begin(), seeds.end());
  seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());
  return seeds;
}

// One word for sh: unchanged when it holds only safe characters, else in single quotes.
std::string shell_word(const std::string& word) {
  const bool plain = !word.empty() && std::all_of(word.begin(), word.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || std::strchr("_-./=:,+@%", c) != nullptr;
  });
  if (plain) return word;
  std::string quoted = "'";
  for (const char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

std::string shell_line(const std::vector<std::string>& words) {
  std::string line;
  for (const std::string& w : words) line += (line.empty() ? "" : " ") + shell_word(w);
  return line;
}

// The state of a cell's run directory; a run of another task or seed there is a mismatch.
CellState cell_state(const Cell& cell) {
  if (!fs::exists(cell.directory / run_file::kRun)) return CellState::kNew;
  const nlohmann::json run = load_run_json(cell.directory.string(), run_file::kRun);
  const std::string path = run_path(cell.directory.string(), run_file::kRun);
  const std::string task = run.value("task", "");
  const bool seed_matches =
      run.contains("seed") && run["seed"].is_number_unsigned() && run["seed"].get<std::uint64_t>() == cell.seed;
  if (task != cell.task_name || !seed_matches) {
    throw CliError(ExitCode::kMismatch,
                   fmt::format("{} holds a run of task '{}' with seed {}, not '{}' with seed {}", path, task,
                               run.contains("seed") ? run["seed"].dump() : "?", cell.task_name, cell.seed));
  }
  return run.value("status", "") == "complete" ? CellState::kComplete : CellState::kInterrupted;
}

std::vector<Cell> make_cells(const SweepArgs& args, const fs::path& root, const std::string& binary) {
  const std::vector<std::uint64_t> seeds = parse_seeds(args.seeds);
  // Every task is loaded with the overrides first, so that a typo fails before anything runs.
  std::map<std::string, std::string> tasks;  // name -> train argument, sorted by name
  for (const std::string& name_or_path : args.tasks) {
    const TaskFile task = override_task(load_task(name_or_path), args.sets);
    const bool builtin = task.source.rfind("built-in:", 0) == 0;
    const std::string argument = builtin ? name_or_path : fs::absolute(name_or_path).lexically_normal().string();
    const auto [it, inserted] = tasks.emplace(task.config.name, argument);
    if (!inserted && it->second != argument) {
      throw CliError(ExitCode::kUsage,
                     fmt::format("two tasks are named '{}' ({} and {}); their run directories would collide",
                                 task.config.name, it->second, argument));
    }
  }
  std::vector<Cell> cells;
  for (const auto& [name, argument] : tasks) {
    for (const std::uint64_t seed : seeds) {
      Cell cell;
      cell.task_name = name;
      cell.task_argument = argument;
      cell.seed = seed;
      const std::string cell_name = fmt::format("{}-seed{}", name, seed);
      cell.directory = root / cell_name;
      cell.state = cell_state(cell);
      std::vector<std::string> words = {"flock",
                                        "--nonblock",
                                        "--conflict-exit-code",
                                        std::to_string(kLockedExitCode),
                                        (root / kLockDirectory / (cell_name + ".lock")).string(),
                                        binary,
                                        "train",
                                        argument,
                                        "--seed",
                                        std::to_string(seed),
                                        "--out",
                                        cell.directory.string(),
                                        "--quiet"};
      // A resumed run continues the task its task.toml holds, overrides included.
      if (cell.state == CellState::kInterrupted) words.push_back("--resume");
      for (const std::string& set : cell.state == CellState::kInterrupted ? std::vector<std::string>{} : args.sets) {
        words.push_back("--set");
        words.push_back(set);
      }
      cell.command = shell_line(words);
      cells.push_back(std::move(cell));
    }
  }
  return cells;
}

// The absolute path of a program on PATH; empty when there is none.
std::string find_program(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / name;
    if (::access(candidate.c_str(), X_OK) == 0 && fs::is_regular_file(candidate)) return candidate.string();
  }
  return "";
}

std::string commands_text(const std::vector<const Cell*>& cells) {
  std::string text;
  for (const Cell* c : cells) text += c->command + "\n";
  return text;
}

// ROOT/sweeps/<UTC time>-<pid>/: this invocation's command list and joblog (or Slurm script), apart
// from every other sweep's, so that two sweeps on one root (on different cells; the cell locks
// keep them off the same ones) never read or overwrite each other's files. A pending Slurm array
// reads its list when each task starts, so a later sweep must not replace it either.
fs::path make_record_directory(const fs::path& root) {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", &utc);
  const fs::path directory = root / kRecordDirectory / fmt::format("{}-{}", stamp, ::getpid());
  ensure_writable_directory(directory.string());
  return directory;
}

void write_slurm(const SweepArgs& args, const fs::path& root, const std::vector<const Cell*>& cells) {
  const fs::path record = make_record_directory(root);
  const fs::path commands = record / kCommandsFile, script_path = record / kSlurmScript;
  std::string script = fmt::format(
      "#!/bin/bash\n"
      "# Written by `safepilco sweep --slurm`: array task i runs line i+1 of {0}\n"
      "#SBATCH --job-name=safepilco-sweep\n"
      "#SBATCH --array=0-{1}\n"
      "#SBATCH --output={2}/slurm-%A_%a.out\n",
      shell_word(commands.string()), cells.size() - 1, record.string());
  if (!args.partition.empty()) script += "#SBATCH --partition=" + args.partition + "\n";
  if (!args.time.empty()) script += "#SBATCH --time=" + args.time + "\n";
  if (args.cpus > 0) script += fmt::format("#SBATCH --cpus-per-task={}\n", args.cpus);
  script += fmt::format(
      "set -euo pipefail\n"
      "export OMP_NUM_THREADS=${{OMP_NUM_THREADS:-${{SLURM_CPUS_PER_TASK:-1}}}}  # the CPUs Slurm gave this task\n"
      "line=$((SLURM_ARRAY_TASK_ID + 1))\n"
      "command=$(sed -n \"${{line}}p\" {0})\n"
      "if [ -z \"$command\" ]; then echo \"sweep.sbatch: {0} has no line $line\" >&2; exit 2; fi\n"
      "echo \"$command\"\n"
      "exec bash -c \"$command\"\n",
      shell_word(commands.string()));
  write_file_atomically(commands.string(), commands_text(cells));
  write_file_atomically(script_path.string(), script);
  fs::permissions(script_path, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                  fs::perm_options::add);
  std::printf("%s\n", shell_line({"sbatch", script_path.string()}).c_str());
}

volatile std::sig_atomic_t g_child = 0;
volatile std::sig_atomic_t g_signal = 0;

extern "C" void forward_signal(int signal_number) {
  g_signal = signal_number;
  if (g_child > 0) ::kill(static_cast<pid_t>(g_child), signal_number);
}

// Runs the program (signals sent to the sweep go on to it); its wait status.
int run_forwarding_signals(const std::vector<std::string>& argv_words) {
  std::vector<std::string> storage = argv_words;
  std::vector<char*> argv;
  for (std::string& w : storage) argv.push_back(w.data());
  argv.push_back(nullptr);
  struct sigaction action {
  }, previous_int{}, previous_term{};
  action.sa_handler = forward_signal;
  sigemptyset(&action.sa_mask);
  g_signal = 0;
  sigaction(SIGINT, &action, &previous_int);
  sigaction(SIGTERM, &action, &previous_term);
  pid_t pid = -1;
  const int error = posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ);
  int status = 0;
  if (error == 0) {
    g_child = pid;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    g_child = 0;
  }
  sigaction(SIGINT, &previous_int, nullptr);
  sigaction(SIGTERM, &previous_term, nullptr);
  if (error != 0)
    throw CliError(ExitCode::kToolMissing, fmt::format("cannot start {}: {}", argv_words[0], std::strerror(error)));
  return status;
}

// The joblog's exit value per job (1-based sequence number, in commands.txt order); a job killed
// by a signal counts as 128 + signal.
std::map<int, int> joblog_results(const fs::path& joblog) {
  std::map<int, int> results;
  std::istringstream lines(read_file_bytes(joblog.string(), "GNU parallel joblog", input_limit::kRunFile));
  std::string line;
  std::getline(lines, line);  // header: Seq Host Starttime JobRuntime Send Receive Exitval Signal Command
  while (std::getline(lines, line)) {
    std::vector<std::string> fields;
    std::istringstream columns(line);
    for (std::string f; fields.size() < 8 && std::getline(columns, f, '\t');) fields.push_back(f);
    if (fields.size() < 8) continue;
    const int seq = std::stoi(fields[0]), exit_value = std::stoi(fields[6]), signal_number = std::stoi(fields[7]);
    results[seq] = signal_number != 0 ? 128 + signal_number : exit_value;
  }
  return results;
}

std::string failure_reason(int code) {
  if (code == kLockedExitCode) return "another process is running this cell (its lock is held)";
  if (code > 128) return fmt::format("killed by signal {}", code - 128);
  return fmt::format("exit code {}", code);
}

void run_local(const SweepArgs& args, const fs::path& root, const std::vector<const Cell*>& cells) {
  const std::string parallel = find_program("parallel");
  if (parallel.empty()) {
    throw CliError(ExitCode::kToolMissing,
                   "GNU parallel is not installed (no `parallel` on PATH); install the Debian package `parallel`, or "
                   "write a Slurm array with --slurm");
  }
  if (find_program("flock").empty()) {
    throw CliError(ExitCode::kToolMissing,
                   "flock (util-linux) is not on PATH; it keeps two sweeps from running one cell at once");
  }
  const fs::path record = make_record_directory(root);
  const fs::path commands = record / kCommandsFile, joblog = record / kJoblogFile;
  write_file_atomically(commands.string(), commands_text(cells));
  // Each train uses OpenMP; unless told otherwise, the cells running at once share the cores.
  if (std::getenv("OMP_NUM_THREADS") == nullptr) {
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    ::setenv("OMP_NUM_THREADS", std::to_string(std::max(1u, cores / static_cast<unsigned>(args.jobs))).c_str(), 1);
  }
  std::fprintf(stderr, "sweep: running %zu cells with GNU parallel, %d at a time, OMP_NUM_THREADS=%s (joblog %s)\n",
               cells.size(), args.jobs, std::getenv("OMP_NUM_THREADS"), joblog.c_str());
  std::fflush(stderr);
  const int status = run_forwarding_signals({parallel, "--jobs", std::to_string(args.jobs), "--joblog", joblog.string(),
                                             "--halt", "never", "::::", commands.string()});
  const bool interrupted = g_signal != 0;
  const std::map<int, int> results = fs::exists(joblog) ? joblog_results(joblog) : std::map<int, int>{};
  std::vector<std::string> failed;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const auto result = results.find(static_cast<int>(i) + 1);
    if (result != results.end() && result->second == 0) continue;
    const std::string reason = result == results.end() ? "not run" : failure_reason(result->second);
    failed.push_back(fmt::format("{} ({}; see {})", cells[i]->directory.string(), reason,
                                 run_path(cells[i]->directory.string(), run_file::kLog)));
  }
  if (interrupted) {
    throw CliError(ExitCode::kInterrupted,
                   fmt::format("interrupted; {} of {} cells did not finish; run the same sweep again to resume them",
                               failed.size(), cells.size()));
  }
  if (!failed.empty()) {
    std::string list;
    for (const std::string& f : failed) list += "\n  " + f;
    throw CliError(ExitCode::kTrainingFailed, fmt::format("{} of {} cells failed (joblog {}):{}", failed.size(),
                                                          cells.size(), joblog.string(), list));
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw CliError(ExitCode::kInternal,
                   fmt::format("GNU parallel failed (wait status {}) although every job succeeded", status));
  }
  std::fprintf(stderr, "sweep: all %zu cells complete\n", cells.size());
}

void run(const SweepArgs& args) {
  const fs::path root = fs::absolute(args.root).lexically_normal();
  const std::string binary = fs::read_symlink("/proc/self/exe").string();
  const std::vector<Cell> cells = make_cells(args, root, binary);
  std::vector<const Cell*> pending;
  int complete = 0, interrupted = 0;
  for (const Cell& c : cells) {
    if (c.state == CellState::kComplete) {
      ++complete;
    } else {
      interrupted += c.state == CellState::kInterrupted;
      pending.push_back(&c);
    }
  }
  std::fprintf(stderr, "sweep: %zu cells in %s: %d complete (skipped), %d to resume, %zu new\n", cells.size(),
               root.c_str(), complete, interrupted, pending.size() - static_cast<std::size_t>(interrupted));
  std::fflush(stderr);
  if (args.dry_run) {
    std::fputs(commands_text(pending).c_str(), stdout);
    return;
  }
  if (pending.empty()) return;
  ensure_writable_directory(root.string());
  ensure_writable_directory((root / kLockDirectory).string());
  if (args.slurm) return write_slurm(args, root, pending);
  run_local(args, root, pending);
}

}  // namespace

void add_sweep_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "sweep", "Train every task x seed cell into ROOT/<task>-seed<S> with GNU parallel, or write a Slurm job array");
  auto args = std::make_shared<SweepArgs>();
  cmd->add_option("TASK", args->tasks, "Task files (.toml) or built-in task names")->required();
  cmd->add_option("--seeds", args->seeds, "Seeds: a list and/or ranges, e.g. 0-9 or 0,1,2 or 0-4,7")->required();
  cmd->add_option("--root", args->root, "Directory of the run directories (default runs/sweep)");
  cmd->add_option("--set", args->sets, "KEY=VALUE override passed to every `safepilco train` (repeatable)");
  CLI::Option* jobs = cmd->add_option("-j,--jobs", args->jobs, "Cells run at once by GNU parallel (default 1)")
                          ->check(CLI::PositiveNumber);
  CLI::Option* slurm = cmd->add_flag("--slurm", args->slurm,
                                     "Write ROOT/sweeps/<time>-<pid>/commands.txt and sweep.sbatch (a Slurm job "
                                     "array) and print the sbatch command instead of running");
  slurm->excludes(jobs);
  cmd->add_option("--partition", args->partition, "Slurm partition (#SBATCH --partition)")->needs(slurm);
  cmd->add_option("--time", args->time, "Slurm time limit per cell, e.g. 4:00:00 (#SBATCH --time)")->needs(slurm);
  cmd->add_option("--cpus", args->cpus, "Slurm CPUs per cell (#SBATCH --cpus-per-task)")
      ->needs(slurm)
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--dry-run", args->dry_run, "Print the command of every cell still to run; run and write nothing");
  cmd->callback([args] { run(*args); });
}

}  // namespace safepilco::cli
