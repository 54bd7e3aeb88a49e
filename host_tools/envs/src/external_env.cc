#include "safepilco/envs/external_env.h"

#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <thread>

extern char** environ;

namespace safepilco::envs {
namespace {

using Json = nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr std::size_t kMaxLineBytes = 64u << 20;
constexpr int kProtocolVersion = 1;

std::string joined(const std::vector<std::string>& command) {
  std::string out;
  for (const std::string& arg : command) out += (out.empty() ? "" : " ") + arg;
  return out;
}

std::string excerpt(const std::string& line) {
  constexpr std::size_t kMax = 120;
  return line.size() <= kMax ? line : line.substr(0, kMax) + "...";
}

std::string describe_exit(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "was killed by signal " + std::to_string(WTERMSIG(status));
  return "stopped";
}

// Waits up to `timeout` for the child to exit; returns its status or nullopt if still running.
std::optional<int> wait_for_exit(pid_t pid, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (true) {
    int status = 0;
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) return status;
    if (r < 0 && errno != EINTR) return 0;  // already reaped elsewhere: nothing left to wait for
    if (Clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

Eigen::VectorXd numbers(const Json& value, const std::string& field, Eigen::Index expected_size, bool null_is_infinite,
                        double infinity_sign) {
  if (!value.is_array()) throw std::runtime_error("'" + field + "' is not an array");
  if (expected_size >= 0 && static_cast<Eigen::Index>(value.size()) != expected_size) {
    throw std::runtime_error("'" + field + "' has " + std::to_string(value.size()) + " entries, expected " +
                             std::to_string(expected_size));
  }
  Eigen::VectorXd out(static_cast<Eigen::Index>(value.size()));
  for (std::size_t i = 0; i < value.size(); ++i) {
    const Json& entry = value[i];
    if (null_is_infinite && entry.is_null()) {
      out[static_cast<Eigen::Index>(i)] = infinity_sign * std::numeric_limits<double>::infinity();
    } else if (entry.is_number() && (null_is_infinite || std::isfinite(entry.get<double>()))) {
      out[static_cast<Eigen::Index>(i)] = entry.get<double>();
    } else if (entry.is_number()) {
      throw std::runtime_error("'" + field + "' entry " + std::to_string(i) + " is not finite");
    } else {
      throw std::runtime_error("'" + field + "' entry " + std::to_string(i) + " is not a number");
    }
  }
  return out;
}

const Json& member(const Json& object, const std::string& key) {
  const auto it = object.find(key);
  if (it == object.end()) throw std::runtime_error("missing field '" + key + "'");
  return *it;
}

Box parse_box(const Json& object, const std::string& key) {
  const Json& box = member(object, key);
  if (!box.is_object()) throw std::runtime_error("'" + key + "' is not an object");
  Box out{numbers(member(box, "low"), key + ".low", -1, true, -1.0),
          numbers(member(box, "high"), key + ".high", -1, true, 1.0)};
  if (out.low.size() != out.high.size() || out.low.size() == 0) {
    throw std::runtime_error("'" + key + "' low and high must have the same, non-zero size");
  }
  if ((out.low.array() > out.high.array()).any()) {
    throw std::runtime_error("'" + key + "' has low > high");
  }
  return out;
}

bool boolean(const Json& object, const std::string& key) {
  const Json& value = member(object, key);
  if (!value.is_boolean()) throw std::runtime_error("'" + key + "' is not true or false");
  return value.get<bool>();
}

}  // namespace

namespace external_protocol {

Json parse_line(const std::string& line, const std::string& what) {
  std::string reply = line;
  if (!reply.empty() && reply.back() == '\r') reply.pop_back();
  const Json parsed = Json::parse(reply, nullptr, false);
  if (parsed.is_discarded() || !parsed.is_object()) {
    throw std::runtime_error("malformed reply to '" + what + "' (not a JSON object): " + excerpt(reply));
  }
  const auto error = parsed.find("error");
  if (error != parsed.end()) {
    throw std::runtime_error("the child reported an error for '" + what +
                             "': " + (error->is_string() ? error->get<std::string>() : error->dump()));
  }
  return parsed;
}

Spec parse_spec(const Json& reply) {
  const Json& version = member(reply, "protocol");
  if (!version.is_number_integer() || version.get<std::int64_t>() != kProtocolVersion) {
    throw std::runtime_error("protocol version " + version.dump() + " is not " + std::to_string(kProtocolVersion));
  }
  Spec spec;
  const auto name = reply.find("name");
  if (name != reply.end() && name->is_string()) spec.name = name->get<std::string>();
  spec.observation_space = parse_box(reply, "observation_space");
  spec.action_space = parse_box(reply, "action_space");
  return spec;
}

Eigen::VectorXd parse_reset(const Json& reply, Eigen::Index state_dim) {
  return numbers(member(reply, "observation"), "observation", state_dim, false, 0.0);
}

StepResult parse_step(const Json& reply, Eigen::Index state_dim) {
  StepResult result;
  result.observation = numbers(member(reply, "observation"), "observation", state_dim, false, 0.0);
  const Json& reward = member(reply, "reward");
  if (!reward.is_number() || !std::isfinite(reward.get<double>()))
    throw std::runtime_error("'reward' is not a finite number");
  result.reward = reward.get<double>();
  result.terminated = boolean(reply, "terminated");
  result.truncated = boolean(reply, "truncated");
  return result;
}

}  // namespace external_protocol

ExternalEnv::ExternalEnv(ExternalEnvConfig config) : config_(std::move(config)) {
  if (config_.command.empty()) throw ExternalEnvError("external env: empty command");
  if (!(config_.timeout_s > 0.0) || !(config_.startup_timeout_s > 0.0)) {
    throw ExternalEnvError("external env: timeouts must be positive");
  }
  name_ = config_.command.front();

  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0) {
    throw ExternalEnvError("external env '" + joined(config_.command) +
                           "': socketpair failed: " + std::strerror(errno));
  }
  fd_ = fds[0];
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  std::vector<char*> argv;
  for (std::string& arg : config_.command) argv.push_back(arg.data());
  argv.push_back(nullptr);
  const int rc = ::posix_spawnp(&pid_, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[1]);
  if (rc != 0) {
    pid_ = -1;
    ::close(fd_);
    fd_ = -1;
    throw ExternalEnvError("external env '" + joined(config_.command) +
                           "': cannot start the child: " + std::strerror(rc));
  }

  try {
    read_spec();
  } catch (...) {
    shut_down(false);  // the destructor does not run for a failed constructor
    throw;
  }
}

void ExternalEnv::read_spec() {
  const Json reply = request(Json{{"cmd", "spec"}}.dump(), "spec", config_.startup_timeout_s);
  try {
    const external_protocol::Spec spec = external_protocol::parse_spec(reply);
    if (!spec.name.empty()) name_ = spec.name;
    observation_space_ = spec.observation_space;
    action_space_ = spec.action_space;
  } catch (const std::runtime_error& e) {
    fail("bad reply to 'spec': " + std::string(e.what()));
  }
}

ExternalEnv::~ExternalEnv() { shut_down(true); }

void ExternalEnv::shut_down(bool polite) {
  if (pid_ > 0) {
    if (polite && fd_ >= 0) {
      const std::string line = Json{{"cmd", "close"}}.dump() + "\n";
      (void)::send(fd_, line.data(), line.size(), MSG_NOSIGNAL);
      ::shutdown(fd_, SHUT_WR);
    }
    if (!polite || !wait_for_exit(pid_, std::chrono::milliseconds(2000))) {
      ::kill(pid_, SIGKILL);
      int status = 0;
      while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
      }
    }
    pid_ = -1;
  }
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

void ExternalEnv::fail(const std::string& message) {
  shut_down(false);
  throw ExternalEnvError("external env '" + joined(config_.command) + "': " + message);
}

// Sends one line and returns the parsed reply (an error reply is turned into an exception).
nlohmann::json ExternalEnv::request(const std::string& line, const std::string& what, double timeout_s) {
  if (pid_ < 0) {
    throw ExternalEnvError("external env '" + joined(config_.command) +
                           "': the child process is gone (an earlier error ended it)");
  }
  const auto child_gone = [&](const std::string& while_doing) {
    ::shutdown(fd_, SHUT_RDWR);
    const std::optional<int> status = wait_for_exit(pid_, std::chrono::milliseconds(1000));
    if (status) pid_ = -1;  // reaped
    fail(std::string("the child ") + (status ? describe_exit(*status) : "closed its stdout") + " " + while_doing +
         " '" + what + "'");
  };

  const std::string framed = line + "\n";
  std::size_t sent = 0;
  while (sent < framed.size()) {
    const ssize_t n = ::send(fd_, framed.data() + sent, framed.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) child_gone("before it read the request");
    sent += static_cast<std::size_t>(n);
  }

  const auto deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  while (true) {
    const std::size_t newline = buffer_.find('\n');
    if (newline != std::string::npos) {
      const std::string reply = buffer_.substr(0, newline);
      buffer_.erase(0, newline + 1);
      try {
        return external_protocol::parse_line(reply, what);
      } catch (const std::runtime_error& e) {
        fail(e.what());
      }
    }
    if (buffer_.size() > kMaxLineBytes) fail("reply to '" + what + "' exceeds 64 MiB");
    const auto remaining = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (remaining <= 0) {
      fail("no reply to '" + what + "' within " + fmt::format("{} s", timeout_s) + " (the child hangs?)");
    }
    pollfd pfd{fd_, POLLIN, 0};
    const int ready = ::poll(&pfd, 1, static_cast<int>(std::min<long long>(remaining, 1000)));
    if (ready < 0 && errno != EINTR) fail(std::string("poll failed: ") + std::strerror(errno));
    if (ready <= 0) continue;
    char chunk[65536];
    const ssize_t n = ::recv(fd_, chunk, sizeof(chunk), 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) child_gone("while the parent waited for its reply to");
    buffer_.append(chunk, static_cast<std::size_t>(n));
  }
}

Eigen::VectorXd ExternalEnv::reset(std::optional<std::uint64_t> seed) {
  Json message{{"cmd", "reset"}, {"seed", nullptr}};
  if (seed) message["seed"] = *seed;
  const Json reply = request(message.dump(), "reset", config_.timeout_s);
  Eigen::VectorXd observation;
  try {
    observation = external_protocol::parse_reset(reply, observation_space_.dim());
  } catch (const std::runtime_error& e) {
    fail("bad reply to 'reset': " + std::string(e.what()));
  }
  started_ = true;
  return observation;
}

StepResult ExternalEnv::step(const Eigen::VectorXd& action) {
  check_action(name_, action_space_, action);
  check_started(name_, started_);
  const Json message{{"cmd", "step"}, {"action", std::vector<double>(action.data(), action.data() + action.size())}};
  const Json reply = request(message.dump(), "step", config_.timeout_s);
  StepResult result;
  try {
    result = external_protocol::parse_step(reply, observation_space_.dim());
  } catch (const std::runtime_error& e) {
    fail("bad reply to 'step': " + std::string(e.what()));
  }
  return result;
}

}  // namespace safepilco::envs
