// A user's environment in a child process, driven over JSON lines on its stdin/stdout
// (protocol: docs/external-env-protocol.md). Typically a Python gymnasium env behind the
// adapter given there.
#ifndef SAFEPILCO_ENVS_EXTERNAL_ENV_H_
#define SAFEPILCO_ENVS_EXTERNAL_ENV_H_

#include <sys/types.h>

#include <nlohmann/json_fwd.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "safepilco/envs/env.h"

namespace safepilco::envs {

struct ExternalEnvConfig {
  std::vector<std::string> command;  // argv; argv[0] is searched in PATH
  double timeout_s = 30.0;           // the longest wait for a reply to reset or step
  double startup_timeout_s = 60.0;   // the longest wait for the first reply (imports are slow)
};

// Any failure of the child: it could not start, died, hung past the timeout, sent a malformed
// or inconsistent line, or reported an error. The message names the problem and the request.
// After such an error the child is killed and reaped; further calls throw again.
class ExternalEnvError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The protocol's reply parsing, apart from the process (ExternalEnv uses it; so does the fuzz
// target fuzz/external_reply_fuzzer.cc). Each function throws std::runtime_error naming the
// problem (ExternalEnv adds the command and the request).
namespace external_protocol {

struct Spec {
  std::string name;  // empty when the reply names none
  Box observation_space;
  Box action_space;
};

// One reply line (a trailing '\r' tolerated) as a JSON object; an {"error": ...} reply throws
// "the child reported an error for '<what>': ...".
nlohmann::json parse_line(const std::string& line, const std::string& what);
Spec parse_spec(const nlohmann::json& reply);
// `state_dim`: the observation space's dimension; observations and rewards must be finite.
Eigen::VectorXd parse_reset(const nlohmann::json& reply, Eigen::Index state_dim);
StepResult parse_step(const nlohmann::json& reply, Eigen::Index state_dim);

}  // namespace external_protocol

class ExternalEnv final : public Env {
 public:
  // Starts the child and asks for its spec (name and spaces).
  explicit ExternalEnv(ExternalEnvConfig config);
  ~ExternalEnv() override;  // asks the child to close, kills it if it lingers, reaps it
  ExternalEnv(const ExternalEnv&) = delete;
  ExternalEnv& operator=(const ExternalEnv&) = delete;

  Eigen::VectorXd reset(std::optional<std::uint64_t> seed = std::nullopt) override;
  StepResult step(const Eigen::VectorXd& action) override;
  Box observation_space() const override { return observation_space_; }
  Box action_space() const override { return action_space_; }
  std::string name() const override { return name_; }
  pid_t pid() const { return pid_; }  // -1 once the child is gone

 private:
  nlohmann::json request(const std::string& line, const std::string& what, double timeout_s);
  void read_spec();
  [[noreturn]] void fail(const std::string& message);
  void shut_down(bool polite);

  ExternalEnvConfig config_;
  pid_t pid_ = -1;
  int fd_ = -1;         // our end of the socket pair wired to the child's stdin and stdout
  std::string buffer_;  // bytes read past the last line
  std::string name_;
  Box observation_space_;
  Box action_space_;
  bool started_ = false;
};

}  // namespace safepilco::envs

#endif  // SAFEPILCO_ENVS_EXTERNAL_ENV_H_
