// The exit codes that need a particular situation to be reached, through the real binary: 1 (an
// unexpected failure: memory exhausted), 9 (processor-in-the-loop failed), 10 (device and host
// disagree, also in the gate's interventions), 11 (training failed), 6 for `--resume` into a run
// of another task or seed, 130 for SIGTERM, `pil --board mps2-an385`, and every bad input file
// under a hard memory limit (a clean exit 3, never std::bad_alloc). docs/robustness.md lists them.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "cli_process.h"

#if defined(__SANITIZE_ADDRESS__)
#define SAFEPILCO_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SAFEPILCO_TEST_ASAN 1
#endif
#endif

namespace safepilco::cli {
namespace {

namespace fs = std::filesystem;
using testing::CliProcess;
using testing::CliResult;
using testing::contains;
using testing::run_cli;
using testing::run_cli_with_memory_limit;
using testing::slurp;
using testing::write;

const std::string kTinyPendulum = std::string(SAFEPILCO_CLI_TEST_DATA) + "/tiny-pendulum.toml";
const std::string kFirmwareM4f = SAFEPILCO_CLI_PIL_FIRMWARE;
const std::string kFirmwareM3 = SAFEPILCO_CLI_PIL_FIRMWARE_M3;

// The non-negative integer right after the first `prefix` in `text` (at or after `from`), or -1.
// (No std::regex: GCC 12 warns inside <regex> under the sanitizers, and warnings are errors.)
long number_after(const std::string& text, const std::string& prefix, std::size_t from = 0) {
  const std::size_t at = text.find(prefix, from);
  if (at == std::string::npos) return -1;
  std::size_t end = at + prefix.size();
  long value = -1;
  while (end < text.size() && text[end] >= '0' && text[end] <= '9')
    value = std::max(0L, value) * 10 + (text[end++] - '0');
  return value;
}

// The safe-pilco task on tests/envs/fake_env.py (a double integrator behind the external-env
// bridge) in one of its modes; the safe set is x0 inside [-3, 3].
std::string safe_integrator_task(const std::string& mode) {
  return testing::external_integrator_task({"safe-integrator", mode, "10", true});
}

// The tests copy, damage or run the shared run on the boards.
class ExitCodes : public testing::TrainedRunTest<ExitCodes> {
 public:
  static constexpr const char* kWorkName = "cli-exit-codes";
};

// ---------------------------------------------------------------------------------------------
// Exit 1 is reserved for bugs and unexpected failures; no bad input reaches it (every input
// class has its own code, docs/robustness.md). The failure a user can cause on purpose is memory
// running out in a command that really needs it: `eval` keeps every step's trace, and 10^5
// episodes of 10^7 steps do not fit in 32 MiB of address space.
constexpr std::size_t kMiB = std::size_t{1} << 20;

TEST_F(ExitCodes, MemoryExhaustedIsAnInternalErrorExit1) {
#ifdef SAFEPILCO_TEST_ASAN
  GTEST_SKIP() << "ASan reserves terabytes of address space: no RLIMIT_AS can hold it";
#else
  // The limit leaves room for the command itself: one short evaluation runs under it.
  EXPECT_EXIT_CODE(run_cli_with_memory_limit({"eval", "run/policy.blob", "--task", kTinyPendulum, "--episodes", "1"},
                                             work_.string(), 32 * kMiB),
                   0);
  const CliResult result = run_cli_with_memory_limit(
      {"eval", "run/policy.blob", "--task", kTinyPendulum, "--episodes", "100000", "--steps", "10000000"},
      work_.string(), 32 * kMiB);
  EXPECT_FAILS_WITH(result, 1, "safepilco: internal error: std::bad_alloc");
#endif
}

// Every bad input file under a hard 64 MiB address-space limit: refused by type or size before
// any allocation, so the exit is a clean 3 naming the file, not std::bad_alloc (exit 1). An
// unbounded reader would need the whole 8 GiB of the sparse files, or never stop on /dev/zero.
TEST_F(ExitCodes, BadInputFilesUnderAMemoryLimitExit3) {
#ifdef SAFEPILCO_TEST_ASAN
  GTEST_SKIP() << "ASan reserves terabytes of address space: no RLIMIT_AS can hold it";
#else
  const auto limited = [&](const std::vector<std::string>& args) {
    return run_cli_with_memory_limit(args, work_.string(), 64 * kMiB);
  };
  const auto huge = [&](const std::string& name) {
    write(path(name), "");
    fs::resize_file(path(name), std::uintmax_t{8} << 30);  // sparse: 8 GiB
  };
  fs::create_symlink("/dev/zero", path("zero.blob"));
  fs::create_symlink("/dev/zero", path("zero.toml"));
  fs::create_symlink("/dev/zero", path("zero.csv"));
  ASSERT_EQ(::mkfifo(path("fifo.toml").c_str(), 0644), 0);
  huge("huge.blob");
  huge("huge.toml");
  huge("huge.csv");
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  for (const Case& c : std::vector<Case>{
           {{"inspect", "zero.blob"}, "zero.blob: cannot read blob: is a device, not a regular file"},
           {{"inspect", "huge.blob"},
            "huge.blob: cannot read blob: larger than 1048576 bytes, the most a blob may hold"},
           {{"eval", "zero.blob", "--task", kTinyPendulum}, "zero.blob: cannot read blob: is a device"},
           {{"pil", "--blob", "huge.blob", "--task", kTinyPendulum},
            "huge.blob: cannot read blob: larger than 1048576 bytes"},
           {{"train", "zero.toml", "--out", "never"},
            "zero.toml: cannot read task file: is a device, not a regular file"},
           {{"train", "fifo.toml", "--out", "never"},
            "fifo.toml: cannot read task file: is a FIFO, not a regular file"},
           {{"train", "huge.toml", "--out", "never"}, "huge.toml: cannot read task file: larger than 1048576 bytes"},
           {{"eval", "run/policy.blob", "--task", "zero.toml"}, "zero.toml: cannot read task file: is a device"},
           {{"train", kTinyPendulum, "--from-log", "zero.csv", "--out", "never"},
            "zero.csv: cannot read CSV log: is a device"},
           {{"train", kTinyPendulum, "--from-log", "huge.csv", "--out", "never"},
            "huge.csv: cannot read CSV log: larger than 268435456 bytes, the most a CSV log may hold"},
       }) {
    SCOPED_TRACE(c.args[0] + " " + c.args[1]);
    const CliResult result = limited(c.args);
    EXPECT_FAILS_WITH(result, 3, c.message);
    EXPECT_FALSE(contains(result.err, "bad_alloc")) << result.err;
  }
  // A run directory whose files are devices or huge.
  for (const std::string file : {"run.json", "policy.json", "task.toml"}) {
    const std::string run = copy_of_run("limited");
    fs::remove(path(run + "/" + file));
    huge(run + "/" + file);
    EXPECT_FAILS_WITH(limited({"export", run, "-o", "never.blob"}), 3, run + "/" + file + ": cannot read ");
    fs::remove(path(run + "/" + file));
    fs::create_symlink("/dev/zero", path(run + "/" + file));
    EXPECT_FAILS_WITH(limited({"export", run, "-o", "never.blob"}), 3, run + "/" + file + ": cannot read ");
  }
  EXPECT_FALSE(fs::exists(path("never")));
  EXPECT_FALSE(fs::exists(path("never.blob")));
#endif
}

// ---------------------------------------------------------------------------------------------
// Exit 11: the learning loop fails. Finite but enormous logged values (1e300) overflow the GP's
// objective at every start point.
TEST_F(ExitCodes, TrainingFailureIsExit11) {
  std::string csv = "episode,x0,x1,x2,x3,u0,xn0,xn1,xn2,xn3\n";
  for (int row = 0; row < 20; ++row) {
    csv += std::to_string(row / 10);
    for (int column = 0; column < 9; ++column) csv += (row * 9 + column) % 2 ? ",-1e300" : ",1e300";
    csv += "\n";
  }
  write(path("overflowing.csv"), csv);
  const CliResult result =
      cli({"train", kTinyPendulum, "--from-log", "overflowing.csv", "--out", "overflowing", "--quiet"});
  EXPECT_FAILS_WITH(result, 11, "safepilco: error: training failed: ");
  EXPECT_TRUE(contains(result.err, "could not be evaluated")) << result.err;
  EXPECT_FALSE(fs::exists(path("overflowing/policy.blob")));
}

// ---------------------------------------------------------------------------------------------
// --resume continues the directory's own run: another task or seed is refused with exit 6 naming
// both, before anything is written; a complete run too.
TEST_F(ExitCodes, ResumeRefusesAnotherTaskOrSeed) {
  const std::string before = slurp(path("run/run.json"));
  EXPECT_FAILS_WITH(cli({"train", "--resume", "--out", "run", "--seed", "5"}), 6, "run was started with seed 1, not 5");
  EXPECT_FAILS_WITH(cli({"train", "bas", "--resume", "--out", "run"}), 6,
                    "run holds a run of task 'tiny-pendulum', not 'bas'");
  EXPECT_EQ(slurp(path("run/run.json")), before);
  EXPECT_EXIT_CODE(cli({"train", kTinyPendulum, "--resume", "--out", "run", "--seed", "1"}),
                   0);  // the same run: complete

  // An interrupted run.
  const std::string run = copy_of_run("resumable");
  nlohmann::json run_json = json_of(run + "/run.json");
  run_json["status"] = "interrupted";
  write(path(run + "/run.json"), run_json.dump());
  EXPECT_FAILS_WITH(cli({"train", "--resume", "--out", run, "--seed", "2", "--quiet"}), 6,
                    "resumable was started with seed 1, not 2");
  std::string other = slurp(kTinyPendulum);
  const std::string name_line = "name = \"tiny-pendulum\"";
  ASSERT_NE(other.find(name_line), std::string::npos);
  other.replace(other.find(name_line), name_line.size(), "name = \"other-pendulum\"");
  write(path("other.toml"), other);
  EXPECT_FAILS_WITH(cli({"train", "other.toml", "--resume", "--out", run, "--quiet"}), 6,
                    "resumable holds a run of task 'tiny-pendulum', not 'other-pendulum' (other.toml)");
  // task.toml replaced after the checkpoint was written.
  fs::copy_file(path("other.toml"), path(run + "/task.toml"), fs::copy_options::overwrite_existing);
  EXPECT_FAILS_WITH(cli({"train", "--resume", "--out", run, "--quiet"}), 6,
                    "resumable/checkpoint.json: the checkpoint is of task 'tiny-pendulum', but resumable/task.toml is "
                    "task 'other-pendulum'");
  EXPECT_EQ(json_of(run + "/run.json")["status"], "interrupted");
  EXPECT_FALSE(contains(slurp(path(run + "/train.log")), "resuming"));
}

// ---------------------------------------------------------------------------------------------
// SIGTERM (a batch scheduler's stop, `kill`) stops training like Ctrl-C: exit 130, no blob, a
// run directory that resumes to the uninterrupted result.
TEST_F(ExitCodes, SigtermStopsTrainingResumably) {
  if (!stop_and_resume("terminated", SIGTERM, "interrupted; the run directory is resumable with --resume"))
    SKIP_UNLESS_CI() << "the run finished before the signal arrived";
}

// ---------------------------------------------------------------------------------------------
// Processor-in-the-loop. A missing firmware image needs no QEMU; the rest needs the firmware that
// the cortex-m4f and cortex-m3 presets build (skipped without it, failed in CI).
TEST_F(ExitCodes, PilFailureIsExit9) {
  EXPECT_FAILS_WITH(cli({"pil", "--task", kTinyPendulum, "--blob", "run/policy.blob", "--firmware", "no-such.elf"}), 9,
                    "processor-in-the-loop failed: pil: firmware image not found: no-such.elf");
  if (!fs::exists(kFirmwareM4f)) SKIP_UNLESS_CI() << "no PIL firmware at " << kFirmwareM4f;
  write(path("not-firmware.elf"), "not an ELF image\n");
  const CliResult garbage =
      cli({"pil", "--task", kTinyPendulum, "--blob", "run/policy.blob", "--firmware", "not-firmware.elf"});
  EXPECT_FAILS_WITH(garbage, 9, "processor-in-the-loop failed: pil: ");
  EXPECT_TRUE(contains(garbage.err, "QEMU output")) << garbage.err;
  // The Cortex-M4F image on the Cortex-M3 board: its first floating-point instruction faults.
  const CliResult wrong_board = cli({"pil", "--task", kTinyPendulum, "--blob", "run/policy.blob", "--board",
                                     "mps2-an385", "--firmware", kFirmwareM4f});
  EXPECT_FAILS_WITH(wrong_board, 9, "processor-in-the-loop failed: pil: ");
  EXPECT_TRUE(contains(wrong_board.err, "HardFault")) << wrong_board.err;
}

TEST_F(ExitCodes, PilOnTheCortexM3Board) {
  if (!fs::exists(kFirmwareM3))
    SKIP_UNLESS_CI() << "no Cortex-M3 PIL firmware at " << kFirmwareM3 << " (preset cortex-m3)";
  const CliResult result = cli({"pil", "--task", kTinyPendulum, "--blob", "run/policy.blob", "--board", "mps2-an385"});
  EXPECT_EXIT_CODE(result, 0);
  EXPECT_TRUE(contains(result.out, "on mps2-an385 (Arm MPS2 AN385, Cortex-M3), firmware " + kFirmwareM3)) << result.out;
  EXPECT_TRUE(contains(result.out, "device and host agree within the float32 tolerance")) << result.out;
  EXPECT_TRUE(contains(result.out, "instructions per control step")) << result.out;
}

// Exit 10: the same blob, but the device's plant drifts (fake_env.py drift-after-first: the host
// evaluation starts the first instance, the device run the second). The device's gate intervenes
// once x leaves [-3, 3], the host's never does; the message names the step where that began.
// With both plants drifting, they agree, interventions included.
TEST_F(ExitCodes, PilDisagreementIsExit10AndNamesTheFirstDifferingStep) {
  if (!fs::exists(kFirmwareM4f)) SKIP_UNLESS_CI() << "no PIL firmware at " << kFirmwareM4f;
  write(path("safe-integrator.toml"), safe_integrator_task("ok"));
  const CliResult trained = cli({"train", "safe-integrator.toml", "--out", "safe-integrator", "--quiet"});
  ASSERT_EQ(trained.exit_code, 0) << trained.err;
  ASSERT_TRUE(fs::exists(path("safe-integrator/policy.blob"))) << "the policy was not certified";
  write(path("drifting.toml"), safe_integrator_task("drift-after-first"));

  fs::remove(path("fake_env.instances"));
  const CliResult differ = cli({"pil", "--task", "drifting.toml", "--blob", "safe-integrator/policy.blob"});
  EXPECT_EXIT_CODE(differ, 10);
  EXPECT_EQ(slurp(path("fake_env.instances")), "2");
  const std::string start =
      "safepilco: error: device and host disagree: episode 0: gate interventions differ (host 0, device ";
  ASSERT_TRUE(contains(differ.err, start)) << differ.err;
  EXPECT_GT(number_after(differ.err, start), 0) << differ.err;
  const long first_intervention = number_after(differ.err, "), first at step ");
  EXPECT_GT(first_intervention, 0) << differ.err;  // x starts inside [-3, 3] and drifts out
  EXPECT_TRUE(contains(differ.err, "first at step " + std::to_string(first_intervention) +
                                       ", where the device's gate intervened and the host's did not; "))
      << differ.err;
  const long first_difference = number_after(differ.err, "; first differing step ");
  EXPECT_GE(first_difference, 0) << differ.err;
  EXPECT_LE(first_difference, first_intervention);
  EXPECT_TRUE(contains(differ.out, "gate interventions differ first at step " + std::to_string(first_intervention) +
                                       ": the device's gate intervened, the host's did not"))
      << differ.out;

  write(path("fake_env.instances"), "1");  // both instances drift
  const CliResult same = cli({"pil", "--task", "drifting.toml", "--blob", "safe-integrator/policy.blob"});
  EXPECT_EXIT_CODE(same, 0);
  const long host_interventions = number_after(same.out, "gate interventions: host ");
  EXPECT_GT(host_interventions, 0) << same.out;
  EXPECT_TRUE(contains(same.out, "gate interventions: host " + std::to_string(host_interventions) + ", device " +
                                     std::to_string(host_interventions) + "\n"))
      << same.out;
  EXPECT_TRUE(contains(same.out, "with the same gate interventions at the same steps")) << same.out;
}

}  // namespace
}  // namespace safepilco::cli
