// Hostile but realistic input to the safepilco binary: every bad-input class of
// docs/robustness.md with the exit code and the message a user gets. The CTest entry has a
// timeout, so a reader that blocks (a FIFO, a device) fails the test instead of hanging it.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_process.h"

namespace safepilco::cli {
namespace {

namespace fs = std::filesystem;
using testing::CliProcess;
using testing::CliResult;
using testing::contains;
using testing::run_cli;
using testing::slurp;
using testing::write;

const std::string kTinyPendulum = std::string(SAFEPILCO_CLI_TEST_DATA) + "/tiny-pendulum.toml";

// The tests copy the shared run and damage it.
class Robustness : public testing::TrainedRunTest<Robustness> {
 public:
  static constexpr const char* kWorkName = "cli-robustness";
};

// Replaces `file` by a symlink to /dev/zero, a FIFO, or a sparse file one byte above `cap`.
enum class Bad { kDevice, kFifo, kOversized };
void make_bad(const std::string& file, Bad kind, std::uintmax_t cap) {
  fs::remove(file);
  switch (kind) {
    case Bad::kDevice: fs::create_symlink("/dev/zero", file); break;
    case Bad::kFifo: ASSERT_EQ(::mkfifo(file.c_str(), 0644), 0); break;
    case Bad::kOversized:
      write(file, "");
      fs::resize_file(file, cap + 1);
      break;
  }
}

std::string problem(Bad kind, std::uintmax_t cap) {
  switch (kind) {
    case Bad::kDevice: return "is a device, not a regular file";
    case Bad::kFifo: return "is a FIFO, not a regular file";
    case Bad::kOversized: return "larger than " + std::to_string(cap) + " bytes, the most a ";
  }
  return "";
}

constexpr std::uintmax_t kMiB = 1u << 20;

TEST_F(Robustness, EveryInputFileIsARegularFileWithinItsCap) {
  for (const Bad kind : {Bad::kDevice, Bad::kFifo, Bad::kOversized}) {
    SCOPED_TRACE(static_cast<int>(kind));
    make_bad(path("bad.blob"), kind, kMiB);
    EXPECT_FAILS_WITH(cli({"inspect", "bad.blob"}), 3, "bad.blob: cannot read blob: " + problem(kind, kMiB));
    EXPECT_FAILS_WITH(cli({"eval", "bad.blob", "--task", kTinyPendulum}), 3, "bad.blob: cannot read blob");

    make_bad(path("bad.toml"), kind, kMiB);
    EXPECT_FAILS_WITH(cli({"train", "bad.toml", "--out", "never"}), 3,
                      "bad.toml: cannot read task file: " + problem(kind, kMiB));

    make_bad(path("bad.csv"), kind, 256 * kMiB);
    EXPECT_FAILS_WITH(cli({"train", kTinyPendulum, "--from-log", "bad.csv", "--out", "never"}), 3,
                      "bad.csv: cannot read CSV log: " + problem(kind, 256 * kMiB));
    EXPECT_FALSE(fs::exists(path("never")));

    // The run directory's files: export reads task.toml, policy.json and run.json; --resume
    // reads run.json and checkpoint.json.
    for (const auto& [file, cap] : std::vector<std::pair<std::string, std::uintmax_t>>{
             {"task.toml", kMiB}, {"policy.json", 256 * kMiB}, {"run.json", 256 * kMiB}}) {
      const std::string run = copy_of_run("damaged");
      make_bad(path(run + "/" + file), kind, cap);
      EXPECT_FAILS_WITH(cli({"export", run, "-o", "never.blob"}), 3, run + "/" + file + ": cannot read ");
    }
    const std::string run = copy_of_run("damaged");
    nlohmann::json run_json = json_of(run + "/run.json");
    run_json["status"] = "interrupted";
    write(path(run + "/run.json"), run_json.dump());
    make_bad(path(run + "/checkpoint.json"), kind, 256 * kMiB);
    EXPECT_FAILS_WITH(cli({"train", "--resume", "--out", run}), 3,
                      run + "/checkpoint.json: cannot read checkpoint.json: ");
  }
  EXPECT_FALSE(fs::exists(path("never.blob")));
  EXPECT_FAILS_WITH(cli({"inspect", "run"}), 3, "run: cannot read blob: is a directory");
}

// Holds DIR/.lock as a running safepilco would.
class HeldLock {
 public:
  explicit HeldLock(const std::string& directory) {
    fs::create_directories(directory);
    fd_ = ::open((directory + "/.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    EXPECT_EQ(::flock(fd_, LOCK_EX | LOCK_NB), 0);
    const std::string pid = std::to_string(::getpid());
    EXPECT_EQ(::pwrite(fd_, pid.data(), pid.size(), 0), static_cast<ssize_t>(pid.size()));
  }
  HeldLock(const HeldLock&) = delete;
  HeldLock& operator=(const HeldLock&) = delete;
  ~HeldLock() { ::close(fd_); }

 private:
  int fd_ = -1;
};

TEST_F(Robustness, OneWriterPerRunDirectory) {
  const std::string holder = "in use by another safepilco process (PID " + std::to_string(::getpid()) + ",";
  {
    const HeldLock lock(path("locked"));
    EXPECT_FAILS_WITH(cli({"train", kTinyPendulum, "--out", "locked", "--quiet"}), 7, "locked: " + holder);
    EXPECT_FALSE(fs::exists(path("locked/task.toml")));
  }
  const std::string run = copy_of_run("held");
  {
    const HeldLock lock(path(run));
    EXPECT_FAILS_WITH(cli({"export", run, "-o", "held.blob"}), 7, holder);
    EXPECT_FAILS_WITH(cli({"train", "--resume", "--out", run}), 7, holder);
    EXPECT_FALSE(fs::exists(path("held.blob")));
  }
  EXPECT_EXIT_CODE(cli({"export", run, "-o", "held.blob"}), 0);  // released

  // Two trains into one directory at the same instant: exactly one runs.
  CliProcess first({"train", kTinyPendulum, "--seed", "1", "--out", "twin", "--quiet"}, work_.string());
  CliProcess second({"train", kTinyPendulum, "--seed", "2", "--out", "twin", "--quiet"}, work_.string());
  const CliResult a = first.wait(), b = second.wait();
  EXPECT_EQ((a.exit_code == 0) + (b.exit_code == 0), 1) << a.err << "\n---\n" << b.err;
  const CliResult& loser = a.exit_code == 0 ? b : a;
  EXPECT_EXIT_CODE(loser, 7);
  EXPECT_TRUE(contains(loser.err, "in use by another safepilco process (PID ") ||
              contains(loser.err, "already holds a run"))
      << loser.err;
  EXPECT_EQ(json_of("twin/run.json")["seed"], a.exit_code == 0 ? 1 : 2);

  // --out naming a directory of the user's own files.
  fs::create_directories(path("mine"));
  write(path("mine/notes.txt"), "mine");
  EXPECT_FAILS_WITH(cli({"train", kTinyPendulum, "--out", "mine", "--quiet"}), 7,
                    "mine: not empty and not a run directory; choose a new or empty --out");
  EXPECT_EQ(fs::directory_iterator(path("mine"))->path().filename(), "notes.txt");
  EXPECT_EQ(std::distance(fs::directory_iterator(path("mine")), fs::directory_iterator()), 1);
}

TEST_F(Robustness, TaskNamesAreDataNeverPaths) {
  const std::string good = slurp(kTinyPendulum);
  const std::string line = "name = \"tiny-pendulum\"";
  ASSERT_TRUE(contains(good, line));
  struct Name {
    std::string in_toml, shown;
  };
  for (const Name& name : std::vector<Name>{{"../../evil", "../../evil"},
                                            {"a/b", "a/b"},
                                            {".hidden", ".hidden"},
                                            {std::string(32, 'n'), std::string(32, 'n')},
                                            {"bell\\u0007", "bell\\x07"},
                                            {"", ""}}) {
    std::string text = good;
    text.replace(text.find(line), line.size(), "name = \"" + name.in_toml + "\"");
    write(path("named.toml"), text);
    const CliResult result = cli({"train", "named.toml", "--quiet"});
    EXPECT_FAILS_WITH(result, 4,
                      "named.toml:2: name: '" + name.shown +
                          "' is not a task name: 1 to 31 characters from "
                          "A-Z a-z 0-9 . _ -, not starting with '.'");
  }
  EXPECT_FALSE(fs::exists(path("runs")));
  EXPECT_FALSE(fs::exists(work_.parent_path() / "evil-seed0"));
  std::string text = good;
  text.replace(text.find(line), line.size(), "name = \"" + std::string(31, 'n') + "\"");
  write(path("named.toml"), text);  // the longest name the blob holds
  EXPECT_EXIT_CODE(cli({"eval", "run/policy.blob", "--task", "named.toml", "--episodes", "1"}), 0);

  // eval without --task: the blob's task name selects only among the built-in tasks.
  EXPECT_FAILS_WITH(
      cli({"eval", "run/policy.blob"}), 2,
      "run/policy.blob: the blob's task 'tiny-pendulum' is not a built-in task; give its task file with --task");
  EXPECT_FAILS_WITH(
      cli({"pil", "--blob", "run/policy.blob"}), 2,
      "run/policy.blob: the blob's task 'tiny-pendulum' is not a built-in task; give its task file with --task");
  write(path("tiny-pendulum"), good);  // a file of that name is never opened
  EXPECT_EXIT_CODE(cli({"eval", "run/policy.blob"}), 2);
}

TEST_F(Robustness, ExportChecksEveryOutputBeforeWriting) {
  fs::create_directories(path("x"));
  EXPECT_FAILS_WITH(cli({"export", "run", "-o", "x/foo.c", "--c-array"}), 2,
                    "-o x/foo.c: --c-array would write x/foo.c over the blob");
  EXPECT_FAILS_WITH(cli({"export", "run", "-o", "x/foo.h", "--c-array"}), 2,
                    "--c-array would write x/foo.h over the blob");
  EXPECT_FAILS_WITH(cli({"export", "run", "-o", "x/foo.blob", "--c-array", "--symbol", "a[1]; int evil"}), 2,
                    "--symbol 'a[1]; int evil' is not a C identifier");
  for (const char* keyword : {"int", "static", "_Bool", "class", "true"}) {
    EXPECT_FAILS_WITH(cli({"export", "run", "-o", "x/foo.blob", "--c-array", "--symbol", keyword}), 2,
                      std::string("--symbol '") + keyword + "' is a C or C++ keyword");
  }
  fs::create_directories(path("x/foo.c"));  // an output that is a directory
  EXPECT_FAILS_WITH(cli({"export", "run", "-o", "x/foo.blob", "--c-array"}), 7, "x/foo.c: is a directory");
  EXPECT_TRUE(fs::is_empty(path("x/foo.c")));
  fs::remove(path("x/foo.c"));
  EXPECT_FAILS_WITH(cli({"export", "run", "-o", "no-such-dir/foo.blob"}), 7,
                    "no-such-dir/foo.blob: no directory no-such-dir");
  EXPECT_EQ(std::distance(fs::directory_iterator(path("x")), fs::directory_iterator()), 0);  // nothing was written

  const CliResult exported = cli({"export", "run", "-o", "x/foo.blob", "--c-array", "--symbol", "my_policy"});
  EXPECT_EXIT_CODE(exported, 0);
  EXPECT_EQ(slurp(path("x/foo.blob")), slurp(path("run/policy.blob")));
  EXPECT_TRUE(contains(slurp(path("x/foo.c")), "const unsigned char my_policy["));
}

TEST_F(Robustness, RunFilesAreParsedStrictly) {
  struct Case {
    std::string file, key;
    nlohmann::json value;
    std::string message;
  };
  for (const Case& c : std::vector<Case>{
           {"run.json", "seed", -1, "run.json: seed: expected an integer in 0 .. 18446744073709551615, got -1"},
           {"run.json", "seed", 1.5, "run.json: seed: expected an integer in 0 .. 18446744073709551615, got 1.5"},
           {"run.json", "seed", 18446744073709551616.0,
            "run.json: seed: expected an integer in 0 .. 18446744073709551615"},
           {"run.json", "seed", "1", "run.json: seed: expected an integer"},
           {"run.json", "seed", nullptr, "run.json: seed: expected an integer"},
           {"policy.json", "predicted_risk", nullptr, "policy.json: predicted_risk: expected a number, got null"},
           {"policy.json", "predicted_risk", 1.5, "policy.json: predicted_risk: 1.5 outside [0, 1]"},
           {"policy.json", "predicted_risk", -0.1, "policy.json: predicted_risk: -0.1 outside [0, 1]"},
           {"policy.json", "predicted_risk", "low", "policy.json: predicted_risk: expected a number, got string"},
       }) {
    SCOPED_TRACE(c.file + " " + c.key + " = " + c.value.dump());
    const std::string run = copy_of_run("strict");
    nlohmann::json j = json_of(run + "/" + c.file);
    j[c.key] = c.value;
    write(path(run + "/" + c.file), j.dump());
    EXPECT_FAILS_WITH(cli({"export", run, "-o", "strict.blob"}), 3, c.message);
  }
  {
    const std::string run = copy_of_run("strict");
    write(path(run + "/run.json"), "[1, 2]");
    EXPECT_FAILS_WITH(cli({"export", run, "-o", "strict.blob"}), 3, "run.json: expected a JSON object, got array");
  }
  EXPECT_FALSE(fs::exists(path("strict.blob")));

  // --resume reads run.json and checkpoint.json.
  struct ResumeCase {
    std::string file, key;
    nlohmann::json value;
    std::string message;
  };
  for (const ResumeCase& c : std::vector<ResumeCase>{
           {"run.json", "status", 3, "run.json: status: expected a string, got number"},
           {"checkpoint.json", "seed", -1, "checkpoint.json: checkpoint: key 'seed': integer -1 out of range"},
           {"checkpoint.json", "seed", 1.5,
            "checkpoint.json: checkpoint: key 'seed': expected an integer, got a fraction"},
           {"checkpoint.json", "seed", 18446744073709551616.0,
            "checkpoint: key 'seed': expected an integer, got a fraction"},
           {"checkpoint.json", "iterations_done", "4",
            "checkpoint: key 'iterations_done': expected an integer, got string"},
           {"checkpoint.json", "accepted_risk", 2.0, "checkpoint: key 'accepted_risk': risk 2.0 outside [0, 1]"},
           {"checkpoint.json", "log", 7, "checkpoint.json: "},
       }) {
    SCOPED_TRACE(c.file + " " + c.key + " = " + c.value.dump());
    const std::string run = copy_of_run("strict");
    nlohmann::json run_json = json_of(run + "/run.json");
    run_json["status"] = "interrupted";
    write(path(run + "/run.json"), run_json.dump());
    nlohmann::json j = json_of(run + "/" + c.file);
    j[c.key] = c.value;
    write(path(run + "/" + c.file), j.dump());
    EXPECT_FAILS_WITH(cli({"train", "--resume", "--out", run, "--quiet"}), 3, c.message);
  }
}

TEST_F(Robustness, SeedsAndCommandsOnTheCommandLine) {
  for (const char* seed : {"-1", "1.5", "18446744073709551616", "0x10", "seven"}) {
    SCOPED_TRACE(seed);
    EXPECT_FAILS_WITH(cli({"train", kTinyPendulum, "--seed", seed, "--out", "never"}), 2,
                      std::string("--seed: expected an integer in 0 .. 18446744073709551615, got '") + seed + "'");
    EXPECT_EXIT_CODE(cli({"eval", "run/policy.blob", "--task", kTinyPendulum, "--seed", seed}), 2);
  }
  EXPECT_FALSE(fs::exists(path("never")));
  const CliResult largest = cli({"eval", "run/policy.blob", "--task", kTinyPendulum, "--seed", "18446744073709551615",
                                 "--episodes", "1", "--json"});
  EXPECT_EXIT_CODE(largest, 0);
  EXPECT_EQ(nlohmann::json::parse(largest.out)["seed"], 18446744073709551615ull);
  EXPECT_FAILS_WITH(
      cli({"bogus"}), 2,
      "unknown command 'bogus' (train, eval, export, inspect, tasks, pil, upload, sweep, report; see --help)");
}

// Every write failure exits 7 and leaves a run that resumes (or restarts) to the uninterrupted
// result. The failures come from a file-size limit (RLIMIT_FSIZE, inherited by the child; it
// ignores SIGXFSZ, so a write gets EFBIG): it needs no mount privileges, unlike a full tmpfs, and
// write_file_atomically handles EFBIG and ENOSPC on the same path.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    ::getrlimit(RLIMIT_FSIZE, &saved_);
    const rlimit limit{bytes, saved_.rlim_max};
    EXPECT_EQ(::setrlimit(RLIMIT_FSIZE, &limit), 0);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;
  ~FileSizeLimit() { ::setrlimit(RLIMIT_FSIZE, &saved_); }

 private:
  rlimit saved_{};
};

TEST_F(Robustness, StandardOutputFailureExits7) {
  CliResult result;
  {
    const FileSizeLimit full(16);  // stdout is a file in the work directory
    result = cli({"inspect", "run/policy.blob"});
  }
  EXPECT_EXIT_CODE(result, 7);
  EXPECT_EQ(result.err.rfind("safepilco: error", 0), 0u) << result.err;  // the rest is cut at 16 bytes too
}

TEST_F(Robustness, OutputFailuresDuringTrainingExit7AndStayResumable) {
  const std::string reference = slurp(path("run/policy.blob"));
  // Failing at task.toml (the first file), at the first checkpoint (after the random rollouts),
  // and at the checkpoints after iterations 1, 2, 3 and 4 (data.csv and checkpoint.json grow).
  for (const rlim_t limit : {rlim_t{256}, rlim_t{3000}, rlim_t{6000}, rlim_t{12000}, rlim_t{16000}, rlim_t{22000}}) {
    SCOPED_TRACE("file size limit " + std::to_string(limit));
    const std::string run = "full-" + std::to_string(limit);
    CliResult failed;
    {
      const FileSizeLimit full(limit);
      failed = cli({"train", kTinyPendulum, "--seed", "1", "--out", run, "--quiet"});
    }
    EXPECT_FAILS_WITH(failed, 7, "File too large");
    EXPECT_TRUE(contains(failed.err, run + "/")) << failed.err;
    EXPECT_FALSE(fs::exists(path(run + "/policy.blob")));
    for (const auto& entry : fs::directory_iterator(path(run))) {
      EXPECT_FALSE(contains(entry.path().filename().string(), ".tmp.")) << entry.path();
    }
    // A checkpoint resumes; without one (the failure came before the random rollouts were
    // saved) the run starts again in the same directory.
    const bool checkpointed = fs::exists(path(run + "/checkpoint.json"));
    const CliResult again = checkpointed ? cli({"train", "--resume", "--out", run, "--quiet"})
                                         : cli({"train", kTinyPendulum, "--seed", "1", "--out", run, "--quiet"});
    EXPECT_EXIT_CODE(again, 0);
    EXPECT_EQ(slurp(path(run + "/policy.blob")), reference);
  }
}

// A small tmpfs mounted for the life of the object (mount privileges: root with CAP_SYS_ADMIN).
class Tmpfs {
 public:
  Tmpfs(const std::string& directory, const std::string& size) : directory_(directory) {
    fs::create_directories(directory);
    mounted_ = ::mount("tmpfs", directory.c_str(), "tmpfs", 0, ("size=" + size).c_str()) == 0;
    error_ = errno;
  }
  Tmpfs(const Tmpfs&) = delete;
  Tmpfs& operator=(const Tmpfs&) = delete;
  ~Tmpfs() {
    if (mounted_) ::umount(directory_.c_str());
  }
  bool mounted() const { return mounted_; }
  int error() const { return error_; }

 private:
  std::string directory_;
  bool mounted_ = false;
  int error_ = 0;
};

// The same with a real ENOSPC, where the test may mount a tmpfs; the run directory is copied off
// the full file system and continued there.
TEST_F(Robustness, FullDiskDuringTrainingExits7AndStaysResumable) {
  const std::string reference = slurp(path("run/policy.blob"));
  for (const std::string size : {"16k", "32k", "48k", "64k"}) {
    SCOPED_TRACE("tmpfs of " + size);
    const std::string disk = "tmpfs-" + size;
    CliResult failed;
    {
      const Tmpfs tmpfs(path(disk), size);
      if (!tmpfs.mounted()) {
        GTEST_SKIP() << "cannot mount a tmpfs (" << std::strerror(tmpfs.error())
                     << "); OutputFailuresDuringTrainingExit7AndStayResumable covers the same path with RLIMIT_FSIZE";
      }
      failed = cli({"train", kTinyPendulum, "--seed", "1", "--out", disk + "/run", "--quiet"});
      fs::copy(path(disk + "/run"), path(disk + "-copy"), fs::copy_options::recursive);
    }
    EXPECT_FAILS_WITH(failed, 7, "No space left on device");
    const std::string run = disk + "-copy";
    for (const auto& entry : fs::directory_iterator(path(run))) {
      EXPECT_FALSE(contains(entry.path().filename().string(), ".tmp.")) << entry.path();
    }
    const CliResult again = fs::exists(path(run + "/checkpoint.json"))
                                ? cli({"train", "--resume", "--out", run, "--quiet"})
                                : cli({"train", kTinyPendulum, "--seed", "1", "--out", run, "--quiet"});
    EXPECT_EXIT_CODE(again, 0);
    EXPECT_EQ(slurp(path(run + "/policy.blob")), reference);
  }
}

// A task on the external-environment bridge (tests/envs/fake_env.py) in one of its fault modes.
std::string external_task(const std::string& mode, const std::string& timeout_s = "2") {
  return testing::external_integrator_task({"external-integrator", mode, timeout_s, false});
}

// OpenMP threads wait passively unless the user chose otherwise (docs/reproduction.md): the
// environment's child reports the OMP_WAIT_POLICY that train ran with.
TEST_F(Robustness, OpenMpThreadsWaitPassivelyUnlessTheUserChose) {
  const auto policy_seen = [&](const std::string& name) {
    const std::string report = path(name + ".policy");
    std::string task = external_task("ok");
    // The child also reports its parent's process name: still "safepilco" after the restart.
    const std::string shell =
        "command = [\"/bin/sh\", \"-c\", \"printf '%s %s' \\\"${OMP_WAIT_POLICY-unset}\\\" "
        "\\\"$(cat /proc/$PPID/comm)\\\" > '" +
        report + "'; exec \\\"$0\\\" \\\"$@\\\"\", ";
    task.replace(task.find("command = ["), std::string("command = [").size(), shell);
    write(path(name + ".toml"), task);
    const CliResult trained = cli({"train", name + ".toml", "--out", name, "--quiet", "--set", "rollouts.N=1"});
    EXPECT_EQ(trained.exit_code, 0) << trained.err;
    return slurp(report);
  };
  const char* before = std::getenv("OMP_WAIT_POLICY");
  const std::string saved = before ? before : "";
  ::unsetenv("OMP_WAIT_POLICY");
  EXPECT_EQ(policy_seen("default"), "PASSIVE safepilco");
  ::setenv("OMP_WAIT_POLICY", "ACTIVE", 1);
  EXPECT_EQ(policy_seen("chosen"), "ACTIVE safepilco");
  if (before) {
    ::setenv("OMP_WAIT_POLICY", saved.c_str(), 1);
  } else {
    ::unsetenv("OMP_WAIT_POLICY");
  }
}

TEST_F(Robustness, ExternalEnvironmentFromATaskFile) {
  write(path("external.toml"), external_task("ok"));
  const CliResult trained = cli({"train", "external.toml", "--out", "external", "--quiet"});
  ASSERT_EQ(trained.exit_code, 0) << trained.err;
  EXPECT_EQ(json_of("external/run.json")["iterations"].size(), 2u);
  EXPECT_EXIT_CODE(cli({"eval", "external/policy.blob", "--task", "external.toml", "--episodes", "1"}), 0);
  EXPECT_EXIT_CODE(cli({"train", "--resume", "--out", "external"}), 0);  // complete; task.toml keeps the command

  // Every failure of the child: exit 12, naming the child and the request, never a hang.
  struct Failure {
    std::string mode, message;
  };
  for (const Failure& f : std::vector<Failure>{
           {"die-on-step", "exited with status 3"},
           {"hang-on-step", "no reply to 'step' within 1 s"},
           {"malformed-on-step", "malformed reply to 'step' (not a JSON object): this is not json"},
           {"wrong-dim", "'observation' has 3 entries, expected 2"},
           {"nan-on-step", "Out of range float values are not JSON compliant"},
           {"error-on-reset", "ValueError: cannot reset from seed"},
           {"crash-on-start", "exited with status 2"},
       }) {
    SCOPED_TRACE(f.mode);
    write(path("failing.toml"), external_task(f.mode, "1"));
    const CliResult failed = cli({"train", "failing.toml", "--out", "failing-" + f.mode, "--quiet"});
    EXPECT_FAILS_WITH(failed, 12, "safepilco: error: environment failed: external env '");
    EXPECT_TRUE(contains(failed.err, "fake_env.py")) << failed.err;
    EXPECT_TRUE(contains(failed.err, f.message)) << failed.err;
  }

  std::string text = external_task("ok");
  text.replace(text.find("command = "), 0, "# ");
  write(path("no-command.toml"), text);
  EXPECT_FAILS_WITH(cli({"train", "no-command.toml", "--out", "never"}), 4,
                    "no-command.toml:2: env.command: missing required key");
  text = external_task("ok");
  text.replace(text.find("\"-B\""), 4, "7");
  write(path("bad-command.toml"), text);
  EXPECT_FAILS_WITH(cli({"train", "bad-command.toml", "--out", "never"}), 4,
                    "env.command: expected an array of strings");
  text = slurp(kTinyPendulum);
  text.replace(text.find("state_dim"), 0, "timeout_s = 5\n");
  write(path("not-external.toml"), text);
  EXPECT_FAILS_WITH(cli({"train", "not-external.toml", "--out", "never"}), 4,
                    "env.timeout_s: only for id = \"external\"");
  EXPECT_FALSE(fs::exists(path("never")));
}

}  // namespace
}  // namespace safepilco::cli
