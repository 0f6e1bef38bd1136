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

using namespace config_yaml;

namespace {

// The `teacher:` section (`n` undefined: every default).
TeacherKeys read_teacher(const std::string& path, const YAML::Node& n) {
  TeacherKeys t;
  if (!n) return t;
  if (!n.IsMap()) fail(path, n, "teacher", "must be a mapping of sources, window, epsilon, cap");
  check_keys(path, n, "teacher", {"sources", "window", "epsilon", "cap"});
  if (n["sources"])
    t.sources = static_cast<int>(integer(path, n["sources"], "teacher.sources", 1, 1000));
  if (n["window"])
    t.window = static_cast<int>(integer(path, n["window"], "teacher.window", 2, 100000));
  if (const YAML::Node e = n["epsilon"]; e) {
    double v = 0;
    if (!e.IsScalar() || !YAML::convert<double>::decode(e, v) || !std::isfinite(v) || v < 0 ||
        v > 1) {
      fail(path, e, "teacher.epsilon", "must be a share in [0, 1] (of uniform draws)");
    }
    t.epsilon = v;
  }
  if (n["cap"]) t.cap = integer(path, n["cap"], "teacher.cap", 0, 1'000'000'000'000LL);
  return t;
}

}  // namespace

Json TeacherKeys::to_json() const {
  return Json{{"sources", sources},
              {"window", window},
              {"epsilon", epsilon},
              {"cap", cap ? Json(*cap) : Json(nullptr)}};
}

ExperimentConfig parse_experiment_config(const std::string& yaml_text, const std::string& path) {
  const YAML::Node root = load_root(yaml_text, path, "an experiment config");
  ExperimentConfig c;
  c.path = path;
  try {
    check_keys(path, root, "",
               {"spec", "seeds", "conditions", "lf_optimization", "handcrafted", "noise_scale",
                "lf", "hf", "race", "cost_model", "teacher"});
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
      for (int i = 0; i < kPaperConditions; ++i)
        c.conditions.push_back(kConditions.entries[i].first);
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
    if (root["cost_model"]) {
      c.cost_model = resolve(path, text(path, root["cost_model"], "cost_model"));
    }
    if (const YAML::Node ns = root["noise_scale"]; ns) {
      double v = 0;
      if (!ns.IsScalar() || !YAML::convert<double>::decode(ns, v) || !std::isfinite(v) || v < 0 ||
          v > 1e6) {
        fail(path, ns, "noise_scale", "must be a number in [0, 1e6] (1: the paper's sigma)");
      }
      c.noise_scale = v;
    }
    if (const YAML::Node r = root["race"]; r) {
      if (!r.IsMap()) fail(path, r, "race", "must be a map {candidates, rung_steps, eta}");
      check_keys(path, r, "race", {"candidates", "rung_steps", "eta"});
      if (r["candidates"]) {
        c.race.candidates =
            static_cast<int>(integer(path, r["candidates"], "race.candidates", 1, 64));
      }
      if (r["rung_steps"]) {
        c.race.rung_steps = integer(path, r["rung_steps"], "race.rung_steps", 1, 1'000'000'000'000);
      }
      if (r["eta"]) c.race.eta = static_cast<int>(integer(path, r["eta"], "race.eta", 2, 16));
    }
    c.lf = read_stage(path, root["lf"], "lf", {.target_steps = true, .beam = true});
    c.hf = read_stage(path, root["hf"], "hf", {.target_steps = true, .eval = true});
    if (root["teacher"] || std::any_of(c.conditions.begin(), c.conditions.end(), is_teacher)) {
      c.teacher = read_teacher(path, root["teacher"]);
    }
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
  const bool needs_cost_model = std::find(c.conditions.begin(), c.conditions.end(),
                                          Condition::kLfPriced) != c.conditions.end();
  if (needs_cost_model && c.cost_model.empty()) {
    throw Error(
        fmt::format("{}: cost_model: missing; the lf_priced condition needs an HF cost model (the "
                    "cost_model.json that lfgen fidelity writes)",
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
  if (!cost_model.empty()) j["cost_model"] = cost_model;  // only then: older folders match
  j["lf"] = lf.to_json();
  j["hf"] = hf.to_json();
  // Only with the condition, so that folders made before the race keep their config.json.
  if (has(Condition::kLfRaced)) j["race"] = race.to_json();
  if (teacher) j["teacher"] = teacher->to_json();  // only then: other configs' form unchanged
  return j;
}

bool ExperimentConfig::has(Condition c) const {
  return std::find(conditions.begin(), conditions.end(), c) != conditions.end();
}

}  // namespace lfgen::experiment
