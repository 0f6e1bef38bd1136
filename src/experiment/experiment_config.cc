#include "experiment/experiment_config.h"

#include <algorithm>
#include <filesystem>
#include <set>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "base/error.h"

namespace lfgen::experiment {

namespace {

constexpr Condition kAll[] = {Condition::kScratch, Condition::kLfCurriculum,
                              Condition::kLfCurriculumNoisy, Condition::kHandcrafted,
                              Condition::kRandom};

[[noreturn]] void fail(const std::string& file, const YAML::Node& n, const std::string& key,
                       const std::string& msg) {
  throw Error(fmt::format("{}:{}: {}: {}", file, n.Mark().line + 1, key, msg));
}

void check_keys(const std::string& file, const YAML::Node& map, const std::string& where,
                const std::vector<std::string>& allowed) {
  if (!map.IsMap()) fail(file, map, where, "must be a mapping");
  std::set<std::string> seen;
  for (const auto& kv : map) {
    const auto k = kv.first.as<std::string>();
    const std::string key = where.empty() ? k : where + "." + k;
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
      std::string valid;
      for (const auto& a : allowed) valid += (valid.empty() ? "" : ", ") + a;
      fail(file, kv.first, key, "unknown key; valid keys here: " + valid);
    }
    if (!seen.insert(k).second) fail(file, kv.first, key, "given twice");
  }
}

long long positive(const std::string& file, const YAML::Node& n, const std::string& key,
                   long long min) {
  double v = 0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) ||
      v != static_cast<double>(static_cast<long long>(v)) || v < static_cast<double>(min)) {
    fail(file, n, key, fmt::format("must be an integer >= {}", min));
  }
  return static_cast<long long>(v);
}

std::string resolve(const std::string& base_file, const std::string& p) {
  namespace fs = std::filesystem;
  if (p.empty() || fs::path(p).is_absolute()) return p;
  return (fs::path(base_file).parent_path() / p).lexically_normal().string();
}

StageConfig read_stage(const std::string& file, const YAML::Node& n, const std::string& where,
                       bool lf) {
  StageConfig s;
  if (!n.IsDefined()) return s;
  std::vector<std::string> keys = {"algo", "agent", "source_steps", "target_steps"};
  if (lf) {
    keys.emplace_back("beam");
  } else {
    keys.insert(keys.end(), {"eval", "stop_at_threshold"});
  }
  check_keys(file, n, where, keys);
  if (!lf && n["stop_at_threshold"]) {
    const YAML::Node b = n["stop_at_threshold"];
    if (!b.IsScalar() || (b.Scalar() != "true" && b.Scalar() != "false"))
      fail(file, b, where + ".stop_at_threshold", "use true or false");
    s.stop_at_threshold = b.Scalar() == "true";
  }
  if (!lf && n["eval"]) {
    const YAML::Node e = n["eval"];
    check_keys(file, e, where + ".eval", {"every", "episodes"});
    if (e["every"]) s.eval_every = positive(file, e["every"], where + ".eval.every", 1);
    if (e["episodes"])
      s.eval_episodes = static_cast<int>(
          std::min(positive(file, e["episodes"], where + ".eval.episodes", 1), 1'000'000LL));
    if (s.eval_episodes && *s.eval_episodes > 4096)
      fail(file, e["episodes"], where + ".eval.episodes", "must be at most 4096");
  }
  if (n["algo"]) {
    s.algo = n["algo"].as<std::string>();
    if (s.algo != "ppo" && s.algo != "reinforce")
      fail(file, n["algo"], where + ".algo", "use ppo or reinforce");
  }
  if (n["agent"]) s.agent_file = resolve(file, n["agent"].as<std::string>());
  if (n["source_steps"])
    s.source_steps = positive(file, n["source_steps"], where + ".source_steps", 1);
  if (n["target_steps"])
    s.target_steps = positive(file, n["target_steps"], where + ".target_steps", 1);
  if (lf && n["beam"]) {
    const YAML::Node b = n["beam"];
    check_keys(file, b, where + ".beam", {"candidates", "width", "depth"});
    if (b["candidates"])
      s.candidates =
          static_cast<int>(positive(file, b["candidates"], where + ".beam.candidates", 1));
    if (b["width"])
      s.beam_width = static_cast<int>(positive(file, b["width"], where + ".beam.width", 1));
    if (b["depth"])
      s.depth = static_cast<int>(positive(file, b["depth"], where + ".beam.depth", 0));
  }
  return s;
}

}  // namespace

const char* condition_name(Condition c) {
  switch (c) {
    case Condition::kScratch:
      return "scratch";
    case Condition::kLfCurriculum:
      return "lf_curriculum";
    case Condition::kLfCurriculumNoisy:
      return "lf_curriculum_noisy";
    case Condition::kHandcrafted:
      return "handcrafted";
    case Condition::kRandom:
      return "random";
  }
  return "?";
}

Condition parse_condition(const std::string& s) {
  for (Condition c : kAll) {
    if (s == condition_name(c)) return c;
  }
  throw Error(
      fmt::format("unknown condition '{}'; valid: scratch, lf_curriculum, lf_curriculum_noisy, "
                  "handcrafted, random",
                  s));
}

ExperimentConfig load_experiment_config(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) {
    throw Error(
        fmt::format("experiment config '{}' does not exist: check the path (see configs/)", path));
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw Error(fmt::format("{}:{}: not valid YAML: {}", path, e.mark.line + 1, e.msg));
  }
  ExperimentConfig c;
  c.path = path;
  try {
    check_keys(path, root, "",
               {"spec", "seeds", "conditions", "lf_optimization", "handcrafted", "noise_scale",
                "lf", "hf"});
    if (!root["spec"]) throw Error(fmt::format("{}: spec: missing; name the spec file", path));
    c.spec = resolve(path, root["spec"].as<std::string>());
    if (const YAML::Node s = root["seeds"]; s) {
      if (s.IsSequence()) {
        for (const auto& x : s)
          c.seeds.push_back(static_cast<std::uint64_t>(positive(path, x, "seeds", 0)));
      } else {
        const long long n = positive(path, s, "seeds", 1);
        for (long long i = 0; i < n; ++i) c.seeds.push_back(static_cast<std::uint64_t>(i));
      }
    } else {
      c.seeds = {0};
    }
    if (c.seeds.empty()) fail(path, root["seeds"], "seeds", "list at least one seed");
    if (const YAML::Node cs = root["conditions"]; cs) {
      if (!cs.IsSequence()) fail(path, cs, "conditions", "must be a list");
      for (const auto& x : cs) {
        try {
          c.conditions.push_back(parse_condition(x.as<std::string>()));
        } catch (const Error& e) {
          fail(path, x, "conditions", e.what());
        }
      }
    } else {
      c.conditions.assign(std::begin(kAll), std::end(kAll));
    }
    if (const YAML::Node o = root["lf_optimization"]; o) {
      const auto v = o.as<std::string>();
      if (v != "per_seed" && v != "once") fail(path, o, "lf_optimization", "use per_seed or once");
      c.optimize_once = v == "once";
    }
    if (root["handcrafted"]) c.handcrafted = resolve(path, root["handcrafted"].as<std::string>());
    if (root["noise_scale"]) c.noise_scale = root["noise_scale"].as<double>();
    c.lf = read_stage(path, root["lf"], "lf", true);
    c.hf = read_stage(path, root["hf"], "hf", false);
  } catch (const YAML::Exception& e) {
    throw Error(fmt::format("{}:{}: {}", path, e.mark.line + 1, e.msg));
  }
  const bool needs_handcrafted = std::find(c.conditions.begin(), c.conditions.end(),
                                           Condition::kHandcrafted) != c.conditions.end();
  if (needs_handcrafted && c.handcrafted.empty()) {
    throw Error(fmt::format(
        "{}: handcrafted: missing; the handcrafted condition needs a curriculum file", path));
  }
  return c;
}

Json ExperimentConfig::to_json() const {
  Json j = Json::object();
  j["spec"] = spec;
  j["seeds"] = seeds;
  j["conditions"] = Json::array();
  for (auto c : conditions) j["conditions"].push_back(condition_name(c));
  j["lf_optimization"] = optimize_once ? "once" : "per_seed";
  j["handcrafted"] = handcrafted;
  j["noise_scale"] = noise_scale;
  auto stage = [](const StageConfig& s) {
    Json o = Json::object();
    o["algo"] = s.algo;
    o["agent"] = s.agent_file;
    if (s.candidates) o["candidates"] = *s.candidates;
    if (s.beam_width) o["beam_width"] = *s.beam_width;
    if (s.depth) o["depth"] = *s.depth;
    if (s.source_steps) o["source_steps"] = *s.source_steps;
    if (s.target_steps) o["target_steps"] = *s.target_steps;
    if (s.stop_at_threshold) o["stop_at_threshold"] = true;
    if (s.eval_every) o["eval_every"] = *s.eval_every;
    if (s.eval_episodes) o["eval_episodes"] = *s.eval_episodes;
    return o;
  };
  j["lf"] = stage(lf);
  j["hf"] = stage(hf);
  return j;
}

}  // namespace lfgen::experiment
