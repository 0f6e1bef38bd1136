// The experiment layer's configs (the experiment's, the fidelity report's) read their keys and
// their stages through these: each is base/yaml_reader.h's check for the file, so that every
// YAML input's messages have one form: "FILE:LINE: KEY: problem; what is valid". Each throws
// lfgen::Error.
#pragma once

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "experiment/stage_config.h"

namespace lfgen::experiment::config_yaml {

// A config file's text parsed: refused when larger than oomdp::kMaxSpecBytes, not UTF-8 or not
// YAML. `what` names the config in messages ("an experiment config").
YAML::Node load_root(const std::string& yaml_text, const std::string& path,
                     const std::string& what);
// Throws "FILE:LINE: KEY: MSG", the file and key escaped; `msg` quotes what it repeats of the
// input.
[[noreturn]] void fail(const std::string& file, const YAML::Node& n, const std::string& key,
                       const std::string& msg);
// A UTF-8 string scalar.
std::string text(const std::string& file, const YAML::Node& n, const std::string& key);
// `map` is a mapping whose keys are among `allowed`, each once; `where` is its key ("" at the
// top level).
void check_keys(const std::string& file, const YAML::Node& map, const std::string& where,
                const std::vector<std::string>& allowed);
// An integer in [min, max].
long long integer(const std::string& file, const YAML::Node& n, const std::string& key,
                  long long min, long long max);
// `p` relative to the folder of `base_file` (absolute and empty paths unchanged).
std::string resolve(const std::string& base_file, const std::string& p);

// A campaign's stage (`where`: "lf", "hf") as every kind's config reads it: algo (checked by
// rl/algorithm.h), agent (resolved against the config's folder), source_steps, and the keys of
// `has`; `n` undefined: every default.
StageConfig read_stage(const std::string& file, const YAML::Node& n, const std::string& where,
                       const StageKeys& has);

}  // namespace lfgen::experiment::config_yaml
