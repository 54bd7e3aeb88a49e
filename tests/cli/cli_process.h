// Runs the safepilco binary as a child process for the end-to-end tests: exit code, stdout and
// stderr, or a running child that a test can signal; the task file of the external-environment
// tests; and the fixtures of the suites that share a work directory or one trained run.
#ifndef SAFEPILCO_TESTS_CLI_CLI_PROCESS_H_
#define SAFEPILCO_TESTS_CLI_CLI_PROCESS_H_

#include <gtest/gtest.h>
#include <sys/types.h>
#include <unistd.h>

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

namespace safepilco::cli::testing {

struct CliResult {
  int exit_code = -1;  // -1: killed by a signal
  std::string out;
  std::string err;
};

class CliProcess {
 public:
  // Starts SAFEPILCO_CLI_BINARY with `args` in `work_dir`; output goes to files in work_dir.
  CliProcess(const std::vector<std::string>& args, const std::string& work_dir);
  CliProcess(const CliProcess&) = delete;
  CliProcess& operator=(const CliProcess&) = delete;
  ~CliProcess();

  void signal(int signal_number) const;
  CliResult wait();
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  std::string out_path_, err_path_;
};

// Runs to completion.
CliResult run_cli(const std::vector<std::string>& args, const std::string& work_dir);

// Runs to completion under a hard address-space limit (RLIMIT_AS, set in the child between fork
// and exec, so the test process keeps its own): an allocation beyond it fails as it would on a
// machine out of memory (std::bad_alloc), instead of growing until the OOM killer strikes.
CliResult run_cli_with_memory_limit(const std::vector<std::string>& args, const std::string& work_dir,
                                    std::size_t address_space_bytes);

// A whole file as bytes ("" when it cannot be read); a file with exactly `text`.
std::string slurp(const std::string& path);
void write(const std::string& path, const std::string& text);
inline bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// True when the environment variable CI is set: a test that cannot run is then a failure.
bool in_ci();

// The task file of a task on the external-environment bridge: tests/envs/fake_env.py (a double
// integrator, standard library only) served by the documented adapter, in one of its modes
// (fake_env.py's usage). `name` is line 1 and, for PILCO, [env] line 2. safe_pilco: mode =
// "safe-pilco" (line 2) with the safe set x0 inside [-3, 3].
struct ExternalIntegratorTask {
  std::string name = "external-integrator";
  std::string mode = "ok";
  std::string timeout_s = "2";
  bool safe_pilco = false;
};
std::string external_integrator_task(const ExternalIntegratorTask& task);

}  // namespace safepilco::cli::testing

#define EXPECT_EXIT_CODE(result, code) \
  EXPECT_EQ((result).exit_code, code) << "stdout:\n" << (result).out << "\nstderr:\n" << (result).err

// The exit code and a part of stderr.
#define EXPECT_FAILS_WITH(result, code, message)                                                                \
  do {                                                                                                          \
    const ::safepilco::cli::testing::CliResult r_ = (result);                                                   \
    EXPECT_EXIT_CODE(r_, code);                                                                                 \
    EXPECT_TRUE(::safepilco::cli::testing::contains(r_.err, message)) << "expected '" << (message) << "' in:\n" \
                                                                      << r_.err;                                \
  } while (0)

// GTEST_SKIP() outside CI, a fatal failure inside it (there a skip would hide a broken setup).
#define SKIP_UNLESS_CI()                                                                                         \
  return GTEST_MESSAGE_(::safepilco::cli::testing::in_ci() ? "CI is set, so this test may not skip" : "Skipped", \
                        ::safepilco::cli::testing::in_ci() ? ::testing::TestPartResult::kFatalFailure            \
                                                           : ::testing::TestPartResult::kSkip)

namespace safepilco::cli::testing {

// The fixture of a suite whose tests share one fresh work directory, safepilco-<Suite::kWorkName>-<pid>
// in the temporary directory, made before the suite and removed after it. Suite derives from
// WorkDirectoryTest<Suite> (or TrainedRunTest<Suite>); its SetUpTestSuite calls this one first.
template <class Suite>
class WorkDirectoryTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    work_ = std::filesystem::temp_directory_path() /
            (std::string("safepilco-") + Suite::kWorkName + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(work_);
    std::filesystem::create_directories(work_);
  }
  static void TearDownTestSuite() { std::filesystem::remove_all(work_); }

  static CliResult cli(const std::vector<std::string>& args) { return run_cli(args, work_.string()); }
  static std::string path(const std::string& name) { return (work_ / name).string(); }
  static nlohmann::json json_of(const std::string& name) { return nlohmann::json::parse(slurp(path(name))); }

  static inline std::filesystem::path work_;
};

// The fixture of a suite whose tests share one trained run (tests/cli/data/tiny-pendulum.toml,
// seed 1, in run/), trained once in the suite's work directory; the tests read the run or copy it
// to damage. Every target that includes this header defines SAFEPILCO_CLI_TEST_DATA
// (tests/cli/CMakeLists.txt).
template <class Suite>
class TrainedRunTest : public WorkDirectoryTest<Suite> {
  using Base = WorkDirectoryTest<Suite>;

 protected:
  static void SetUpTestSuite() {
    Base::SetUpTestSuite();
    const std::string task = std::string(SAFEPILCO_CLI_TEST_DATA) + "/tiny-pendulum.toml";
    const CliResult trained = Base::cli({"train", task, "--seed", "1", "--out", "run", "--quiet"});
    ASSERT_EQ(trained.exit_code, 0) << trained.out << trained.err;
  }
  // A copy of the trained run, to damage.
  static std::string copy_of_run(const std::string& name) {
    std::filesystem::remove_all(Base::path(name));
    std::filesystem::copy(Base::path("run"), Base::path(name), std::filesystem::copy_options::recursive);
    return name;
  }

  // Trains the run's task and seed into `dir`, sends `signal_number` once the first iteration is
  // done and checks that training stopped resumably: exit 130, the message, no blob, no temporary
  // file, run.json status "interrupted"; then resumes it and checks that the result is the
  // uninterrupted run's blob. False (checking nothing) when the run finished before the signal
  // arrived: the caller skips (SKIP_UNLESS_CI).
  static bool stop_and_resume(const std::string& dir, int signal_number, const std::string& message) {
    namespace fs = std::filesystem;
    const std::string task = std::string(SAFEPILCO_CLI_TEST_DATA) + "/tiny-pendulum.toml";
    CliProcess training({"train", task, "--seed", "1", "--out", dir}, Base::work_.string());
    const std::string log = Base::path(dir + "/train.log");
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (!contains(slurp(log), "iteration 1/4") && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    EXPECT_TRUE(contains(slurp(log), "iteration 1/4")) << "training never completed an iteration";
    training.signal(signal_number);
    const CliResult stopped = training.wait();
    if (contains(slurp(log), "done:")) return false;
    EXPECT_EXIT_CODE(stopped, 130);
    EXPECT_TRUE(contains(stopped.err, message)) << stopped.err;
    EXPECT_FALSE(fs::exists(Base::path(dir + "/policy.blob")));
    for (const auto& entry : fs::directory_iterator(Base::path(dir))) {
      EXPECT_FALSE(contains(entry.path().filename().string(), ".tmp.")) << entry.path();
    }
    EXPECT_EQ(Base::json_of(dir + "/run.json")["status"], "interrupted");

    // A copy whose run.json predates cpu_time_s: resuming it leaves the CPU time unknown (null),
    // never a part passed off as the whole.
    const std::string legacy = dir + "-legacy";
    fs::copy(Base::path(dir), Base::path(legacy));
    nlohmann::json old_run = Base::json_of(legacy + "/run.json");
    old_run["summary"].erase("cpu_time_s");
    write(Base::path(legacy + "/run.json"), old_run.dump(2));
    const double cpu_before = Base::json_of(dir + "/run.json")["summary"]["cpu_time_s"].template get<double>();

    const CliResult resumed = Base::cli({"train", "--resume", "--out", dir, "--quiet"});
    EXPECT_EXIT_CODE(resumed, 0);
    // The resumed session adds its CPU time to the stopped one's.
    EXPECT_GT(Base::json_of(dir + "/run.json")["summary"]["cpu_time_s"].template get<double>(), cpu_before);
    EXPECT_EXIT_CODE(Base::cli({"train", "--resume", "--out", legacy, "--quiet"}), 0);
    EXPECT_TRUE(Base::json_of(legacy + "/run.json")["summary"]["cpu_time_s"].is_null());
    EXPECT_TRUE(contains(slurp(Base::path(legacy + "/train.log")), "(CPU unknown;"))
        << slurp(Base::path(legacy + "/train.log"));
    EXPECT_EQ(Base::json_of(dir + "/run.json")["iterations"].size(), 4u);
    // The trainer derives every random draw from (seed, stream, counter): resuming reproduces the
    // uninterrupted run exactly.
    EXPECT_EQ(slurp(Base::path(dir + "/policy.blob")), slurp(Base::path("run/policy.blob")));
    return true;
  }
};

}  // namespace safepilco::cli::testing

#endif  // SAFEPILCO_TESTS_CLI_CLI_PROCESS_H_
