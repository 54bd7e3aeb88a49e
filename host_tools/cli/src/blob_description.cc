#include "safepilco/cli/blob_description.h"

#include <cstring>
#include <fmt/format.h>

#include "safepilco/blob_layout.h"

namespace safepilco::cli {
namespace {

using nlohmann::json;

std::uint32_t read_u32(const std::vector<std::uint8_t>& bytes, std::size_t offset) {
  std::uint32_t value = 0;
  std::memcpy(&value, bytes.data() + offset, sizeof value);  // little-endian host, as the device
  return value;
}

std::uint16_t read_u16(const std::vector<std::uint8_t>& bytes, std::size_t offset) {
  std::uint16_t value = 0;
  std::memcpy(&value, bytes.data() + offset, sizeof value);
  return value;
}

// Reads `count` float32 values at `offset`; advances offset past them.
json read_floats(const std::vector<std::uint8_t>& bytes, std::size_t& offset, std::size_t count) {
  json values = json::array();
  for (std::size_t i = 0; i < count; ++i, offset += blob::kFloatSize) {
    float value = 0.0f;
    std::memcpy(&value, bytes.data() + offset, sizeof value);
    values.push_back(value);
  }
  return values;
}

// Row-major rows x cols floats as an array of rows.
json read_matrix(const std::vector<std::uint8_t>& bytes, std::size_t& offset, std::size_t rows, std::size_t cols) {
  json matrix = json::array();
  for (std::size_t r = 0; r < rows; ++r) matrix.push_back(read_floats(bytes, offset, cols));
  return matrix;
}

json describe_policy(const BlobFile& file) {
  const Policy& p = file.blob->policy;
  const std::size_t D = p.state_dim, U = p.action_dim, N = p.basis_count;
  std::size_t offset = blob::header::kSize + blob::policy::kArrays;
  json policy = {{"kind", p.kind == blob::PolicyKind::kRbf ? "rbf" : "linear"}, {"state_dim", D}, {"action_dim", U}};
  if (p.kind == blob::PolicyKind::kRbf) policy["basis_functions"] = N;
  policy["input_mean"] = read_floats(file.bytes, offset, D);
  policy["input_scale"] = read_floats(file.bytes, offset, D);
  policy["max_action"] = read_floats(file.bytes, offset, U);
  if (p.kind == blob::PolicyKind::kLinear) {
    policy["weights"] = read_matrix(file.bytes, offset, U, D);
    policy["bias"] = read_floats(file.bytes, offset, U);
  } else {
    policy["centres"] = read_matrix(file.bytes, offset, N, D);
    policy["lengthscales"] = read_matrix(file.bytes, offset, U, D);
    policy["weights"] = read_matrix(file.bytes, offset, U, N);
  }
  return policy;
}

json action_array(const ActionVector& v, std::size_t U) {
  json values = json::array();
  for (std::size_t a = 0; a < U; ++a) values.push_back(v(static_cast<Eigen::Index>(a)));
  return values;
}

json describe_gate(const LoadedBlob& b) {
  const std::size_t U = b.policy.action_dim;
  const GateSettings& g = b.gate;
  json gate = {{"fallback", g.fallback_kind == blob::FallbackKind::kConstant ? "constant" : "firmware"},
               {"safe_set", safe_set_json(g.safe_set)},
               {"safe_set_text", format_safe_set(g.safe_set)}};
  if (g.fallback_kind == blob::FallbackKind::kConstant) gate["fallback_action"] = action_array(g.fallback_action, U);
  if ((g.flags & blob::gate::kFlagActionBounds) != 0) {
    gate["action_lo"] = action_array(g.action_lo, U);
    gate["action_hi"] = action_array(g.action_hi, U);
  }
  if ((g.flags & blob::gate::kFlagSlewLimit) != 0) gate["slew_limit"] = action_array(g.slew_limit, U);
  return gate;
}

json describe_metadata(const BlobMetadata& m) {
  return {{"task", m.task_name},
          {"trainer_version", m.trainer_version},
          {"seed", m.seed},
          {"predicted_risk", m.predicted_risk},
          {"epsilon", m.risk_threshold},
          {"certified", !m.export_forced},  // the exporter's decision (exporter.cc)
          {"export_forced", m.export_forced},
          {"content_id", fmt::format("{:016x}", m.content_id)}};
}

const char* relation_name(Relation relation) {
  switch (relation) {
    case Relation::kInside: return "inside";
    case Relation::kOutside: return "outside";
    case Relation::kAtMost: return "at_most";
    case Relation::kAtLeast: return "at_least";
  }
  return "unknown";
}

std::string format_literal(const Literal& l) {
  switch (l.relation) {
    case Relation::kInside: return fmt::format("x[{}] in [{:g}, {:g}]", l.dim, l.lo, l.hi);
    case Relation::kOutside: return fmt::format("x[{}] outside [{:g}, {:g}]", l.dim, l.lo, l.hi);
    case Relation::kAtMost: return fmt::format("x[{}] <= {:g}", l.dim, l.hi);
    case Relation::kAtLeast: return fmt::format("x[{}] >= {:g}", l.dim, l.lo);
  }
  return "?";
}

std::string format_numbers(const json& values) {
  std::string text;
  for (const json& v : values) text += fmt::format("{}{:.6g}", text.empty() ? "" : " ", v.get<double>());
  return "[" + text + "]";
}

void append_matrix(std::string& out, const char* name, const json& rows) {
  out += fmt::format("  {:<15} {} x {}\n", name, rows.size(), rows.empty() ? 0 : rows[0].size());
  for (const json& row : rows) out += fmt::format("    {}\n", format_numbers(row));
}

}  // namespace

json safe_set_json(const SafeSet& set) {
  json clauses = json::array();
  for (std::size_t c = 0; c < set.count; ++c) {
    json literals = json::array();
    for (std::size_t l = 0; l < set.clauses[c].count; ++l) {
      const Literal& lit = set.clauses[c].literals[l];
      json literal = {{"dim", lit.dim}};
      switch (lit.relation) {
        case Relation::kInside:
        case Relation::kOutside: literal[relation_name(lit.relation)] = {lit.lo, lit.hi}; break;
        case Relation::kAtMost: literal["at_most"] = lit.hi; break;
        case Relation::kAtLeast: literal["at_least"] = lit.lo; break;
      }
      literals.push_back(literal);
    }
    clauses.push_back({{"literals", literals}});
  }
  return clauses;
}

std::string format_safe_set(const SafeSet& set) {
  if (set.count == 0) return "everything (no constraints)";
  std::string text;
  for (std::size_t c = 0; c < set.count; ++c) {
    std::string clause;
    for (std::size_t l = 0; l < set.clauses[c].count; ++l) {
      clause += (l == 0 ? "" : " or ") + format_literal(set.clauses[c].literals[l]);
    }
    const bool wrap = set.count > 1 && set.clauses[c].count > 1;
    text += (c == 0 ? "" : " and ") + (wrap ? "(" + clause + ")" : clause);
  }
  return text;
}

namespace {

// The v2 model section: dims and the per-output hyperparameters (device units).
json describe_model(const GateModel& m) {
  const std::size_t F = m.input_dim, E = m.output_dim;
  json lengthscales = json::array();
  for (std::size_t a = 0; a < E; ++a)
    lengthscales.push_back(std::vector<float>(m.lengthscales + a * F, m.lengthscales + (a + 1) * F));
  return {{"inducing_points", m.point_count},
          {"input_dim", F},
          {"output_dim", E},
          {"input_mean", std::vector<float>(m.input_mean, m.input_mean + F)},
          {"input_scale", std::vector<float>(m.input_scale, m.input_scale + F)},
          {"target_mean", std::vector<float>(m.target_mean, m.target_mean + E)},
          {"target_scale", std::vector<float>(m.target_scale, m.target_scale + E)},
          {"lengthscales", lengthscales},
          {"signal_variance", std::vector<float>(m.signal_variance, m.signal_variance + E)},
          {"noise_variance", std::vector<float>(m.noise_variance, m.noise_variance + E)}};
}

}  // namespace

json describe_blob(const BlobFile& file) {
  json d = {{"file", file.path},
            {"valid", true},
            {"format", fmt::format("{}.{}", read_u16(file.bytes, blob::header::kVersionMajor),
                                   read_u16(file.bytes, blob::header::kVersionMinor))},
            {"size_bytes", read_u32(file.bytes, blob::header::kTotalSize)},
            {"policy", describe_policy(file)},
            {"gate", describe_gate(*file.blob)},
            {"metadata", describe_metadata(file.blob->metadata)}};
  if (file.model != nullptr && file.model->present()) d["gate"]["model"] = describe_model(*file.model);
  return d;
}

std::string format_blob_description(const json& d) {
  const json& m = d["metadata"];
  const json& p = d["policy"];
  const json& g = d["gate"];
  std::string out = fmt::format("{}: valid SafePILCO policy blob, format {}, {} bytes\n", d["file"].get<std::string>(),
                                d["format"].get<std::string>(), d["size_bytes"].get<std::uint32_t>());
  out += fmt::format("task            {}\ntrainer         {}\nseed            {}\ncontent id      {}\n",
                     m["task"].get<std::string>(), m["trainer_version"].get<std::string>(),
                     m["seed"].get<std::uint64_t>(), m["content_id"].get<std::string>());
  out += fmt::format(
      "predicted risk  {:.6g} (epsilon {:.6g}): {}\n", m["predicted_risk"].get<double>(), m["epsilon"].get<double>(),
      m["certified"].get<bool>()
          ? "certified"
          : (m["export_forced"].get<bool>() ? "NOT certified, export forced (--force)" : "NOT certified"));
  out += fmt::format("\npolicy          {}, state dim {}, action dim {}", p["kind"].get<std::string>(),
                     p["state_dim"].get<int>(), p["action_dim"].get<int>());
  if (p.contains("basis_functions")) out += fmt::format(", {} basis functions", p["basis_functions"].get<int>());
  out += "\n";
  out += fmt::format("  {:<15} {}\n  {:<15} {}\n  {:<15} {}\n", "input mean", format_numbers(p["input_mean"]),
                     "input scale", format_numbers(p["input_scale"]), "max action", format_numbers(p["max_action"]));
  if (p["kind"] == "linear") {
    append_matrix(out, "weights", p["weights"]);
    out += fmt::format("  {:<15} {}\n", "bias", format_numbers(p["bias"]));
  } else {
    append_matrix(out, "centres", p["centres"]);
    append_matrix(out, "lengthscales", p["lengthscales"]);
    append_matrix(out, "weights", p["weights"]);
  }
  out += fmt::format("\nsafety gate\n  {:<15} {}\n  {:<15} {}\n", "safe set", g["safe_set_text"].get<std::string>(),
                     "fallback", g["fallback"].get<std::string>());
  for (const char* key : {"fallback_action", "action_lo", "action_hi", "slew_limit"}) {
    if (g.contains(key)) out += fmt::format("  {:<15} {}\n", key, format_numbers(g[key]));
  }
  if (g.contains("model")) {
    const json& mo = g["model"];
    out += fmt::format("  {:<15} sparse GP, {} inducing points, {} inputs [x, u], {} outputs (x_next - x)\n",
                       "dynamics model", mo["inducing_points"].get<int>(), mo["input_dim"].get<int>(),
                       mo["output_dim"].get<int>());
    out += fmt::format("  {:<15} {}\n  {:<15} {}\n", "target scale", format_numbers(mo["target_scale"]),
                       "noise variance", format_numbers(mo["noise_variance"]));
    append_matrix(out, "lengthscales", mo["lengthscales"]);
  }
  return out;
}

}  // namespace safepilco::cli
