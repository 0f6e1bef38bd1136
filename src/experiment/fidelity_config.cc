// The fidelity report's config (fidelity.h): read, checked and written back as config.json.
#include <algorithm>
#include <filesystem>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/files.h"
#include "base/quote.h"
#include "experiment/config_yaml.h"
#include "experiment/fidelity.h"
#include "oomdp/spec.h"

namespace lfgen::experiment {

namespace fs = std::filesystem;
using namespace config_yaml;

Json FidelityConfig::to_json() const {
  Json j{{"tasks", tasks},
         {"seed", seed},
         {"transfer", transfer.value_or(tasks)},
         {"lf", lf.to_json()},
         {"hf", hf.to_json()}};
  // Only when set: a report made before these keys existed reads back the same config.
  if (!goals.empty()) j["goals"] = goals;
  if (max_size < 1.0) j["max_size"] = max_size;
  return j;
}

FidelityConfig parse_fidelity_config(const std::string& yaml_text, const std::string& path) {
  const YAML::Node root = load_root(yaml_text, path, "a fidelity config");
  FidelityConfig c;
  c.path = path;
  if (root.IsNull()) return c;  // an empty file: every default
  try {
    check_keys(path, root, "", {"tasks", "seed", "transfer", "goals", "max_size", "lf", "hf"});
    if (const YAML::Node gs = root["goals"]; gs) {
      if (!gs.IsSequence() || gs.size() == 0) {
        fail(path, gs, "goals", "must be a non-empty list of the spec's goals");
      }
      for (const auto& g : gs) {
        std::string goal = text(path, g, "goals");
        if (std::find(c.goals.begin(), c.goals.end(), goal) != c.goals.end()) {
          fail(path, g, "goals",
               fmt::format("{} is listed twice: list each goal once", quote(goal)));
        }
        c.goals.push_back(std::move(goal));
      }
    }
    if (const YAML::Node ms = root["max_size"]; ms) {
      double v = 0;
      if (!ms.IsScalar() || !YAML::convert<double>::decode(ms, v) || !(v > 0.0) || v > 1.0) {
        fail(path, ms, "max_size",
             "must be a number in (0, 1]: the largest task size drawn (1: every size)");
      }
      c.max_size = v;
    }
    if (root["tasks"]) {
      c.tasks = static_cast<int>(integer(path, root["tasks"], "tasks", 1, kMaxFidelityTasks));
    }
    if (root["seed"]) {
      c.seed =
          static_cast<std::uint64_t>(integer(path, root["seed"], "seed", 0, 9'000'000'000'000'000));
    }
    if (root["transfer"]) {
      c.transfer =
          static_cast<int>(integer(path, root["transfer"], "transfer", 0, kMaxFidelityTasks));
      if (*c.transfer > c.tasks) {
        fail(path, root["transfer"], "transfer",
             fmt::format("{} source tasks, more than the {} tasks drawn: at most tasks ({})",
                         *c.transfer, c.tasks, c.tasks));
      }
    }
    c.lf = read_stage(path, root["lf"], "lf", {.steps = true});
    c.hf = read_stage(path, root["hf"], "hf", {.steps = true});
  } catch (const YAML::Exception& e) {
    throw Error(fmt::format("{}:{}: {}", escape(path), e.mark.line + 1, escape(e.msg)));
  }
  return c;
}

FidelityConfig load_fidelity_config(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec) && !ec) {
    throw Error(fmt::format("fidelity config {} does not exist: check the path (see configs/)",
                            quote(path)));
  }
  return parse_fidelity_config(read_file(path, oomdp::kMaxSpecBytes), path);
}

}  // namespace lfgen::experiment
