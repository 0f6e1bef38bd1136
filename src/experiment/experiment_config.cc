#include "experiment/experiment_config.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/files.h"
#include "base/quote.h"
#include "experiment/config_yaml.h"
#include "oomdp/spec.h"

namespace lfgen::experiment {

namespace {

constexpr Condition kAll[] = {Condition::kScratch, Condition::kLfCurriculum,
                              Condition::kLfCurriculumNoisy, Condition::kHandcrafted,
                              Condition::kRandom};

}  // namespace

namespace config_yaml {

// "FILE:LINE: KEY: MSG", the file and key escaped; `msg` quotes what it repeats of the input.
void fail(const std::string& file, const YAML::Node& n, const std::string& key,
          const std::string& msg) {
  const int line = n.IsDefined() ? n.Mark().line + 1 : 0;
  throw Error(fmt::format("{}:{}: {}: {}", escape(file), line, escape(key), msg));
}

std::string text(const std::string& file, const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) fail(file, n, key, "must be a string");
  // An escape such as "\uD800" can make a scalar that is not UTF-8 (JSON holds UTF-8 only).
  if (first_invalid_utf8(n.Scalar()) != std::string::npos) {
    fail(file, n, key, quote(n.Scalar()) + " is not UTF-8 text");
  }
  return n.Scalar();
}

void check_keys(const std::string& file, const YAML::Node& map, const std::string& where,
                const std::vector<std::string>& allowed) {
  if (!map.IsMap()) fail(file, map, where.empty() ? "(top level)" : where, "must be a mapping");
  std::set<std::string> seen;
  for (const auto& kv : map) {
    const auto k = text(file, kv.first, where.empty() ? "(key)" : where);
    const std::string key = where.empty() ? k : where + "." + k;
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
      std::string valid;
      for (const auto& a : allowed) valid += (valid.empty() ? "" : ", ") + a;
      fail(file, kv.first, key, "unknown key; valid keys here: " + valid);
    }
    if (!seen.insert(k).second) fail(file, kv.first, key, "given twice");
  }
}

// An integer in [min, max].
long long integer(const std::string& file, const YAML::Node& n, const std::string& key,
                  long long min, long long max) {
  double v = 0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v) ||
      v != std::floor(v) || v < static_cast<double>(min) || v > static_cast<double>(max)) {
    fail(file, n, key, fmt::format("must be an integer in {}..{}", min, max));
  }
  return static_cast<long long>(v);
}

std::string resolve(const std::string& base_file, const std::string& p) {
  namespace fs = std::filesystem;
  if (p.empty() || fs::path(p).is_absolute()) return p;
  return (fs::path(base_file).parent_path() / p).lexically_normal().string();
}

YAML::Node load_root(const std::string& yaml_text, const std::string& path,
                     const std::string& what) {
  if (yaml_text.size() > oomdp::kMaxSpecBytes) {
    throw Error(fmt::format("{}: the config is {} bytes, more than the {} {} may be", escape(path),
                            yaml_text.size(), oomdp::kMaxSpecBytes, what));
  }
  require_utf8(yaml_text, path);
  try {
    return YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw Error(
        fmt::format("{}:{}: not valid YAML: {}", escape(path), e.mark.line + 1, escape(e.msg)));
  }
}

}  // namespace config_yaml

using namespace config_yaml;

namespace {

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
    if (e["every"]) {
      s.eval_every = integer(file, e["every"], where + ".eval.every", 1, oomdp::kMaxSteps);
    }
    if (e["episodes"]) {
      s.eval_episodes =
          static_cast<int>(integer(file, e["episodes"], where + ".eval.episodes", 1, 4096));
    }
  }
  if (n["algo"]) {
    s.algo = text(file, n["algo"], where + ".algo");
    if (s.algo != "ppo" && s.algo != "reinforce" && s.algo != "her")
      fail(file, n["algo"], where + ".algo",
           quote(s.algo) + " is unknown: use ppo, reinforce or her");
  }
  if (n["agent"]) s.agent_file = resolve(file, text(file, n["agent"], where + ".agent"));
  if (n["source_steps"]) {
    s.source_steps = integer(file, n["source_steps"], where + ".source_steps", 1, oomdp::kMaxSteps);
  }
  if (n["target_steps"]) {
    s.target_steps = integer(file, n["target_steps"], where + ".target_steps", 1, oomdp::kMaxSteps);
  }
  if (lf && n["beam"]) {
    const YAML::Node b = n["beam"];
    check_keys(file, b, where + ".beam", {"candidates", "width", "depth"});
    if (b["candidates"]) {
      s.candidates = static_cast<int>(
          integer(file, b["candidates"], where + ".beam.candidates", 1, oomdp::kMaxCandidates));
    }
    if (b["width"]) {
      s.beam_width = static_cast<int>(
          integer(file, b["width"], where + ".beam.width", 1, oomdp::kMaxBeamWidth));
    }
    if (b["depth"]) {
      s.depth =
          static_cast<int>(integer(file, b["depth"], where + ".beam.depth", 0, oomdp::kMaxDepth));
    }
    // The breadth limit holds for the pair; a value left out comes from the spec, checked there.
    if (const std::string why =
            oomdp::search_limits_problem(s.candidates.value_or(1), s.beam_width.value_or(1), 0);
        !why.empty()) {
      fail(file, b, where + ".beam", why);
    }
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
      fmt::format("unknown condition {}; valid: scratch, lf_curriculum, lf_curriculum_noisy, "
                  "handcrafted, random",
                  quote(s)));
}

ExperimentConfig parse_experiment_config(const std::string& yaml_text, const std::string& path) {
  const YAML::Node root = load_root(yaml_text, path, "an experiment config");
  ExperimentConfig c;
  c.path = path;
  try {
    check_keys(path, root, "",
               {"spec", "seeds", "conditions", "lf_optimization", "handcrafted", "noise_scale",
                "lf", "hf"});
    if (!root["spec"])
      throw Error(fmt::format("{}: spec: missing; name the spec file", escape(path)));
    c.spec = resolve(path, text(path, root["spec"], "spec"));
    if (const YAML::Node s = root["seeds"]; s) {
      if (s.IsSequence()) {
        if (s.size() > static_cast<std::size_t>(kMaxSeeds)) {
          fail(path, s, "seeds",
               fmt::format("lists {} seeds, more than the {} an experiment runs", s.size(),
                           kMaxSeeds));
        }
        std::set<std::uint64_t> seen;
        for (const auto& x : s) {
          const auto seed =
              static_cast<std::uint64_t>(integer(path, x, "seeds", 0, 9'000'000'000'000'000));
          if (!seen.insert(seed).second) {
            fail(path, x, "seeds", fmt::format("seed {} is listed twice; list each once", seed));
          }
          c.seeds.push_back(seed);
        }
      } else {
        const long long n = integer(path, s, "seeds", 1, kMaxSeeds);
        for (long long i = 0; i < n; ++i) c.seeds.push_back(static_cast<std::uint64_t>(i));
      }
    } else {
      c.seeds = {0};
    }
    if (c.seeds.empty()) fail(path, root["seeds"], "seeds", "list at least one seed");
    if (const YAML::Node cs = root["conditions"]; cs) {
      if (!cs.IsSequence()) fail(path, cs, "conditions", "must be a list");
      for (const auto& x : cs) {
        Condition cond{};
        try {
          cond = parse_condition(text(path, x, "conditions"));
        } catch (const Error& e) {
          fail(path, x, "conditions", e.what());
        }
        if (std::find(c.conditions.begin(), c.conditions.end(), cond) != c.conditions.end()) {
          fail(path, x, "conditions",
               fmt::format("{} is listed twice; list each once", condition_name(cond)));
        }
        c.conditions.push_back(cond);
      }
      if (c.conditions.empty()) fail(path, cs, "conditions", "list at least one condition");
    } else {
      c.conditions.assign(std::begin(kAll), std::end(kAll));
    }
    if (const YAML::Node o = root["lf_optimization"]; o) {
      const auto v = text(path, o, "lf_optimization");
      if (v != "per_seed" && v != "once") {
        fail(path, o, "lf_optimization", quote(v) + " is unknown: use per_seed or once");
      }
      c.optimize_once = v == "once";
    }
    if (root["handcrafted"]) {
      c.handcrafted = resolve(path, text(path, root["handcrafted"], "handcrafted"));
    }
    if (const YAML::Node ns = root["noise_scale"]; ns) {
      double v = 0;
      if (!ns.IsScalar() || !YAML::convert<double>::decode(ns, v) || !std::isfinite(v) || v < 0 ||
          v > 1e6) {
        fail(path, ns, "noise_scale", "must be a number in [0, 1e6] (1: the paper's sigma)");
      }
      c.noise_scale = v;
    }
    c.lf = read_stage(path, root["lf"], "lf", true);
    c.hf = read_stage(path, root["hf"], "hf", false);
  } catch (const YAML::Exception& e) {
    throw Error(fmt::format("{}:{}: {}", escape(path), e.mark.line + 1, escape(e.msg)));
  }
  const bool needs_handcrafted = std::find(c.conditions.begin(), c.conditions.end(),
                                           Condition::kHandcrafted) != c.conditions.end();
  if (needs_handcrafted && c.handcrafted.empty()) {
    throw Error(
        fmt::format("{}: handcrafted: missing; the handcrafted condition needs a curriculum file",
                    escape(path)));
  }
  return c;
}

ExperimentConfig load_experiment_config(const std::string& path) {
  std::error_code ec;  // a symlink loop or an over-long name: read_file's message, not a throw
  if (!std::filesystem::exists(path, ec) && !ec) {
    throw Error(fmt::format("experiment config {} does not exist: check the path (see configs/)",
                            quote(path)));
  }
  return parse_experiment_config(read_file(path, oomdp::kMaxSpecBytes), path);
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
