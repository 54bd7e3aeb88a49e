// The external-env bridge against a standard-library Python child (fake_env.py served by the
// documented adapter), its happy path and every failure mode.
#include "safepilco/envs/external_env.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <stdlib.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "safepilco/envs/registry.h"

namespace safepilco::envs {
namespace {

const std::string kTestDir = SAFEPILCO_ENVS_TEST_DIR;
const std::string kAdapterDir = kTestDir + "/../../host_tools/envs/python";

ExternalEnvConfig fake(const std::string& mode, double timeout_s = 10.0) {
  ExternalEnvConfig config;
  // -B: no __pycache__ in the source tree.
  config.command = {SAFEPILCO_PYTHON, "-B", kTestDir + "/fake_env.py", kAdapterDir, mode};
  config.timeout_s = timeout_s;
  return config;
}

Eigen::VectorXd scalar(double a) { return Eigen::VectorXd::Constant(1, a); }

// True once the process is gone and reaped (kill(pid, 0) still succeeds on a zombie).
bool reaped(pid_t pid) { return ::kill(pid, 0) == -1 && errno == ESRCH; }

// Runs `body` expecting an ExternalEnvError whose message contains `needle`.
template <typename F>
void expect_error(F body, const std::string& needle) {
  try {
    body();
    FAIL() << "no ExternalEnvError, expected one mentioning '" << needle << "'";
  } catch (const ExternalEnvError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

// Runs `body` expecting a std::runtime_error (the protocol parser's) containing `needle`.
template <typename F>
void expect_parse_error(F body, const std::string& needle) {
  try {
    body();
    FAIL() << "no error, expected one mentioning '" << needle << "'";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(ExternalProtocol, RepliesAreParsedApartFromTheProcess) {
  namespace protocol = external_protocol;
  const nlohmann::json spec = protocol::parse_line(
      R"({"protocol": 1, "name": "n", "observation_space": {"low": [null, -1], "high": [null, 1]},)"
      R"( "action_space": {"low": [-2], "high": [2]}})"
      "\r",
      "spec");
  const protocol::Spec parsed = protocol::parse_spec(spec);
  EXPECT_EQ(parsed.name, "n");
  EXPECT_EQ(parsed.observation_space.dim(), 2);
  EXPECT_TRUE(std::isinf(parsed.observation_space.low[0]));
  EXPECT_EQ(parsed.action_space.high[0], 2.0);
  expect_parse_error([] { protocol::parse_line("garbage", "step"); },
                     "malformed reply to 'step' (not a JSON object): garbage");
  expect_parse_error([] { protocol::parse_line(R"({"error": "boom"})", "reset"); },
                     "the child reported an error for 'reset': boom");
  const double inf = std::numeric_limits<double>::infinity();
  nlohmann::json step = {{"observation", {inf, 0.0}}, {"reward", 0.0}, {"terminated", false}, {"truncated", false}};
  expect_parse_error([&] { protocol::parse_step(step, 2); }, "'observation' entry 0 is not finite");
  step["observation"] = {0.0, 0.0};
  step["reward"] = inf;
  expect_parse_error([&] { protocol::parse_step(step, 2); }, "'reward' is not a finite number");
  step["reward"] = 1.5;
  EXPECT_EQ(protocol::parse_step(step, 2).reward, 1.5);
  expect_parse_error(
      [] {
        protocol::parse_reset(nlohmann::json{{"observation", {1.0}}}, 2);
      },
      "'observation' has 1 entries, expected 2");
}

TEST(ExternalEnv, SpecResetStepFollowTheChild) {
  ExternalEnv env(fake("ok"));
  EXPECT_EQ(env.name(), "double-integrator");
  const Box obs = env.observation_space();
  ASSERT_EQ(obs.dim(), 2);
  EXPECT_TRUE(std::isinf(obs.low[0]) && obs.low[0] < 0);  // null bound = unbounded
  EXPECT_EQ(obs.high[1], 10.0);
  EXPECT_EQ(env.action_space().high[0], 1.0);

  const Eigen::VectorXd x0 = env.reset(5);
  ASSERT_EQ(x0.size(), 2);
  EXPECT_LE(std::abs(x0[0]), 1.0);
  EXPECT_EQ(x0[1], 0.0);
  const StepResult r = env.step(scalar(0.5));
  EXPECT_DOUBLE_EQ(r.observation[1], 0.05);
  EXPECT_DOUBLE_EQ(r.observation[0], x0[0] + 0.1 * 0.05);
  EXPECT_DOUBLE_EQ(r.reward, -r.observation[0] * r.observation[0]);
  EXPECT_FALSE(r.terminated);
  EXPECT_FALSE(r.truncated);
  EXPECT_EQ(env.reset(5), x0);  // the seed reaches the child

  StepResult last;
  for (int i = 0; i < 20; ++i) last = env.step(scalar(0.0));
  EXPECT_TRUE(last.truncated);
}

TEST(ExternalEnv, AdapterCommandLineWithAFactoryFunction) {
  // The documented quick start: safepilco_env_adapter.py module:function.
  ASSERT_EQ(::setenv("PYTHONPATH", kTestDir.c_str(), 1), 0);
  ExternalEnvConfig config;
  config.command = {SAFEPILCO_PYTHON, "-B", kAdapterDir + "/safepilco_env_adapter.py", "fake_env:make_env"};
  ExternalEnv env(config);
  ::unsetenv("PYTHONPATH");
  EXPECT_EQ(env.name(), "fake_env:make_env");
  EXPECT_EQ(env.reset(5).size(), 2);
  EXPECT_DOUBLE_EQ(env.step(scalar(1.0)).observation[1], 0.1);
}

TEST(ExternalEnv, CreatedByTheFactory) {
  EnvOptions options;
  const ExternalEnvConfig config = fake("ok");
  options.command = config.command;
  auto env = make_env("external", options);
  EXPECT_EQ(env->observation_space().dim(), 2);
  env->reset(1);
  EXPECT_EQ(env->step(scalar(1.0)).observation.size(), 2);
  EXPECT_THROW(make_env("external", EnvOptions{}), std::invalid_argument);
}

TEST(ExternalEnv, DestructorClosesAndReapsTheChild) {
  pid_t pid = -1;
  {
    ExternalEnv env(fake("ok"));
    pid = env.pid();
    ASSERT_GT(pid, 0);
    env.reset(0);
  }
  EXPECT_TRUE(reaped(pid));
}

TEST(ExternalEnv, ChildThatIgnoresCloseIsKilled) {
  pid_t pid = -1;
  const auto start = std::chrono::steady_clock::now();
  {
    ExternalEnv env(fake("linger"));
    pid = env.pid();
  }
  EXPECT_TRUE(reaped(pid));
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10));
}

TEST(ExternalEnv, ChildThatDiesIsReported) {
  ExternalEnv env(fake("die-on-step"));
  const pid_t pid = env.pid();
  env.reset(0);
  expect_error([&] { env.step(scalar(0.0)); }, "exited with status 3");
  EXPECT_TRUE(reaped(pid));
  expect_error([&] { env.reset(0); }, "the child process is gone");
}

TEST(ExternalEnv, ChildThatCrashesAtStartIsReported) {
  expect_error([] { ExternalEnv env(fake("crash-on-start")); }, "exited with status 2");
}

TEST(ExternalEnv, SlowStartUpIsTimedOut) {
  ExternalEnvConfig config = fake("ok");
  config.startup_timeout_s = 0.001;  // less than any Python start-up
  expect_error([&] { ExternalEnv env(config); }, "no reply to 'spec' within 0.001 s");
}

TEST(ExternalEnv, HangingChildTimesOutAndIsKilled) {
  ExternalEnv env(fake("hang-on-step", 2.0));
  const pid_t pid = env.pid();
  env.reset(0);
  const auto start = std::chrono::steady_clock::now();
  expect_error([&] { env.step(scalar(0.0)); }, "no reply to 'step' within 2 s");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10));
  EXPECT_GE(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(1900));
  EXPECT_TRUE(reaped(pid));
}

TEST(ExternalEnv, MalformedLineIsReported) {
  ExternalEnv env(fake("malformed-on-step"));
  const pid_t pid = env.pid();
  env.reset(0);
  expect_error([&] { env.step(scalar(0.0)); }, "malformed reply to 'step' (not a JSON object): this is not json");
  EXPECT_TRUE(reaped(pid));
}

TEST(ExternalEnv, WrongObservationSizeIsReported) {
  ExternalEnv env(fake("wrong-dim"));
  env.reset(0);
  expect_error([&] { env.step(scalar(0.0)); }, "'observation' has 3 entries, expected 2");
}

TEST(ExternalEnv, ChildErrorsAreForwarded) {
  ExternalEnv env(fake("error-on-reset"));
  expect_error([&] { env.reset(4); }, "ValueError: cannot reset from seed 4");
}

TEST(ExternalEnv, NonFiniteObservationIsReported) {
  ExternalEnv env(fake("nan-on-step"));
  env.reset(0);
  expect_error([&] { env.step(scalar(0.0)); }, "Out of range float values are not JSON compliant");
}

TEST(ExternalEnv, ProtocolVersionIsChecked) {
  expect_error([] { ExternalEnv env(fake("bad-version")); }, "protocol version 2 is not 1");
}

TEST(ExternalEnv, MissingProgramIsReported) {
  expect_error([] { ExternalEnv env({{"/nonexistent/safepilco-env"}}); }, "cannot start the child");
}

TEST(ExternalEnv, ProgramThatIsNotAnEnvIsReported) {
  // `true` exits at once without answering.
  expect_error([] { ExternalEnv env({{"true"}}); }, "exited with status 0");
}

TEST(ExternalEnv, LocalChecksBeforeSending) {
  ExternalEnv env(fake("ok"));
  EXPECT_THROW(env.step(scalar(0.0)), std::logic_error);  // before reset
  env.reset(0);
  EXPECT_THROW(env.step(Eigen::VectorXd::Zero(2)), std::invalid_argument);
  EXPECT_THROW(env.step(scalar(NAN)), std::invalid_argument);
  EXPECT_EQ(env.step(scalar(0.1)).observation.size(), 2);  // still usable afterwards
}

TEST(ExternalEnv, DocumentedAdapterIsTheTestedOne) {
  const auto slurp = [](const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  const std::string adapter = slurp(kAdapterDir + "/safepilco_env_adapter.py");
  const std::string doc = slurp(kTestDir + "/../../docs/external-env-protocol.md");
  ASSERT_FALSE(adapter.empty());
  EXPECT_NE(doc.find(adapter), std::string::npos)
      << "docs/external-env-protocol.md must contain host_tools/envs/python/"
         "safepilco_env_adapter.py verbatim";
}

}  // namespace
}  // namespace safepilco::envs
