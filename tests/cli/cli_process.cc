#include "cli_process.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

extern char** environ;

namespace safepilco::cli::testing {
namespace {

std::atomic<int> g_counter{0};

}  // namespace

CliProcess::CliProcess(const std::vector<std::string>& args, const std::string& work_dir) {
  const std::string stem = work_dir + "/.cli-" + std::to_string(g_counter++);
  out_path_ = stem + ".out";
  err_path_ = stem + ".err";
  std::vector<std::string> argv_storage = {SAFEPILCO_CLI_BINARY};
  argv_storage.insert(argv_storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_storage) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addchdir_np(&actions, work_dir.c_str());
  const int error = posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) throw std::runtime_error("cannot start " + std::string(SAFEPILCO_CLI_BINARY));
}

CliProcess::~CliProcess() {
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }
}

void CliProcess::signal(int signal_number) const { ::kill(pid_, signal_number); }

CliResult CliProcess::wait() {
  int status = 0;
  ::waitpid(pid_, &status, 0);
  pid_ = -1;
  CliResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = slurp(out_path_);
  result.err = slurp(err_path_);
  return result;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void write(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

bool in_ci() { return std::getenv("CI") != nullptr; }

std::string external_integrator_task(const ExternalIntegratorTask& task) {
  const std::string envs_dir = SAFEPILCO_ENVS_TEST_DIR;
  std::string text = "name = \"" + task.name + "\"\n";
  if (task.safe_pilco) text += "mode = \"safe-pilco\"\n";
  text +=
      "[env]\nid = \"external\"\nstate_dim = 2\naction_dim = 1\n"
      "command = [\"" SAFEPILCO_PYTHON "\", \"-B\", \"" +
      envs_dir + "/fake_env.py\", \"" + envs_dir + "/../../host_tools/envs/python\", \"" + task.mode +
      "\"]\n"
      "timeout_s = " +
      task.timeout_s +
      "\n"
      "[rollouts]\nJ = 1\nN = 2\nhorizon = 10\nlength = 10\n"
      "[controller]\ntype = \"linear\"\nmax_action = [1.0]\n"
      "[initial_state]\ncovariance = 0.1\n"
      "[reward]\nkind = \"exponential\"\ntarget = [0.0, 0.0]\nweights = 1.0\n";
  if (task.safe_pilco) {
    text += "[safety]\nepsilon = 0.2\nxi0 = 1.0\n[[safety.clause]]\nliterals = [{ dim = 0, inside = [-3.0, 3.0] }]\n";
  }
  text +=
      "[model]\nfixed_noise = 0.001\nmaxiter = 20\nrestarts = 0\n"
      "[policy_optimiser]\nmaxiter = 5\n"
      "[evaluation]\nruns = 1\nlength = 10\n";
  return text;
}

CliResult run_cli(const std::vector<std::string>& args, const std::string& work_dir) {
  return CliProcess(args, work_dir).wait();
}

CliResult run_cli_with_memory_limit(const std::vector<std::string>& args, const std::string& work_dir,
                                    std::size_t address_space_bytes) {
  const std::string stem = work_dir + "/.cli-limited-" + std::to_string(g_counter++);
  const std::string out_path = stem + ".out", err_path = stem + ".err";
  std::vector<std::string> argv_storage = {SAFEPILCO_CLI_BINARY};
  argv_storage.insert(argv_storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  const rlimit limit{address_space_bytes, address_space_bytes};

  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {  // the child: async-signal-safe calls only, then exec
    const int in = ::open("/dev/null", O_RDONLY);
    const int out = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || out < 0 || err < 0 || ::dup2(in, STDIN_FILENO) < 0 || ::dup2(out, STDOUT_FILENO) < 0 ||
        ::dup2(err, STDERR_FILENO) < 0 || ::chdir(work_dir.c_str()) != 0 || ::setrlimit(RLIMIT_AS, &limit) != 0) {
      ::_exit(125);
    }
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  CliResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = slurp(out_path);
  result.err = slurp(err_path);
  return result;
}

}  // namespace safepilco::cli::testing
