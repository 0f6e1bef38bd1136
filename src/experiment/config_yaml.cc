#include "experiment/config_yaml.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include <fmt/format.h>

#include "base/error.h"
#include "base/files.h"
#include "base/quote.h"
#include "base/yaml_reader.h"
#include "oomdp/spec.h"
#include "rl/config.h"

namespace lfgen::experiment::config_yaml {

// Each of these is base/yaml_reader.h's check for file `file`: one message contract for every
// YAML input.
void fail(const std::string& file, const YAML::Node& n, const std::string& key,
          const std::string& msg) {
  yaml::Reader(file).fail(n, key, msg);
}

std::string text(const std::string& file, const YAML::Node& n, const std::string& key) {
  return yaml::Reader(file).string(n, key);
}

void check_keys(const std::string& file, const YAML::Node& map, const std::string& where,
                const std::vector<std::string>& allowed) {
  const yaml::Reader r(file);
  if (!map.IsMap()) r.fail(map, where.empty() ? "(top level)" : where, "must be a mapping");
  r.check_keys(map, where, allowed);
}

long long integer(const std::string& file, const YAML::Node& n, const std::string& key,
                  long long min, long long max) {
  return yaml::Reader(file).integer(n, key, min, max);
}

std::string resolve(const std::string& base_file, const std::string& p) {
  namespace fs = std::filesystem;
  if (p.empty() || fs::path(p).is_absolute()) return p;
  return (fs::path(base_file).parent_path() / p).lexically_normal().string();
}

YAML::Node load_root(const std::string& yaml_text, const std::string& path,
                     const std::string& what) {
  return yaml::load(yaml_text, path, what, oomdp::kMaxSpecBytes);
}

StageConfig read_stage(const std::string& file, const YAML::Node& n, const std::string& where,
                       const StageKeys& has) {
  StageConfig s;
  if (!n.IsDefined()) return s;
  std::vector<std::string> keys = {"algo", "agent"};
  if (has.steps) keys.emplace_back("steps");
  keys.emplace_back("source_steps");
  if (has.target_steps) keys.emplace_back("target_steps");
  if (has.beam) keys.emplace_back("beam");
  if (has.eval) keys.insert(keys.end(), {"eval", "stop_at_threshold"});
  check_keys(file, n, where, keys);
  if (has.eval && n["stop_at_threshold"]) {
    const YAML::Node b = n["stop_at_threshold"];
    if (!b.IsScalar() || (b.Scalar() != "true" && b.Scalar() != "false"))
      fail(file, b, where + ".stop_at_threshold", "use true or false");
    s.stop_at_threshold = b.Scalar() == "true";
  }
  if (has.eval && n["eval"]) {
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
    // The one check of an algorithm's name: the registry's (rl/algorithm.h).
    try {
      rl::algorithm(s.algo);
    } catch (const Error&) {
      fail(file, n["algo"], where + ".algo",
           quote(s.algo) + " is unknown: use " + rl::algorithm_names(", ", " or "));
    }
  }
  if (n["agent"]) s.agent_file = resolve(file, text(file, n["agent"], where + ".agent"));
  if (has.steps && n["steps"]) {
    s.steps = integer(file, n["steps"], where + ".steps", 1, oomdp::kMaxSteps);
  }
  if (n["source_steps"]) {
    s.source_steps = integer(file, n["source_steps"], where + ".source_steps", 1, oomdp::kMaxSteps);
  }
  if (has.target_steps && n["target_steps"]) {
    s.target_steps = integer(file, n["target_steps"], where + ".target_steps", 1, oomdp::kMaxSteps);
  }
  if (has.beam && n["beam"]) {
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

}  // namespace lfgen::experiment::config_yaml
