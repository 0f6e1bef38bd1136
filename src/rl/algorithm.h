// The algorithm registry: every RL algorithm lfgen can train with is one entry, as every env is
// one entry of env::Registry. An entry holds the algorithm's name (what `--algo`, experiment
// and fidelity configs, Python and config.json's "algo" say), its settings section (a config
// struct with one field table: each field's range and default, read from agent files, written
// to config.json and checked from that table alone), how to make the agent and what env it
// needs. Everything that names or lists algorithms asks this registry.
//
// Adding an algorithm: its files (the agent and its factory `make_NAME_agent`, its config struct,
// and NAME_config.cc with its field table and entry function `Algorithm NAME_algorithm()`) and
// one line in rl/algorithms.cc's list. Nothing else names it.
//
// No libtorch here: non-RL code may include this header.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "base/json.h"
#include "oomdp/domain.h"
#include "rl/section.h"

namespace YAML {
class Node;
}  // namespace YAML

namespace lfgen::yaml {
class Reader;
}  // namespace lfgen::yaml

namespace lfgen::env {
class Env;
class Space;
}  // namespace lfgen::env

namespace lfgen::rl {

class Agent;
struct AgentConfig;

// How one algorithm's settings section is made, read, written and checked. Implemented for a
// config struct by its field table (rl/config_fields.h's FieldSection).
class SectionType {
 public:
  virtual ~SectionType() = default;
  // The struct's defaults at a fidelity (the paper's per-fidelity values where it has them).
  virtual Section defaults(oomdp::Fidelity fidelity) const = 0;
  // The struct as default-constructed (what config.json leaves out for an unused algorithm).
  virtual Section initial() const = 0;
  // Applies the keys of the YAML mapping `node` (the section `key` of r's file) on top of `s`;
  // throws lfgen::Error "FILE:LINE: KEY.FIELD: problem; what is valid" (base/yaml_reader.h).
  virtual void read_yaml(Section& s, const YAML::Node& node, const yaml::Reader& r,
                         const std::string& key) const = 0;
  virtual Json to_json(const Section& s) const = 0;
  // Keys of `j` on top of `s`; `what` prefixes messages.
  virtual void from_json(Section& s, const Json& j, const std::string& what) const = 0;
  // Every field within its range, then the struct's own cross-field checks; `file` (escaped)
  // prefixes messages.
  virtual void validate(const Section& s, const std::string& file) const = 0;
  // Envs the agent steps as one batch.
  virtual int num_envs(const Section& s) const = 0;
};

using AgentFactory = std::unique_ptr<Agent> (*)(const AgentConfig& config,
                                                const env::Space& observation_space,
                                                const env::Space& action_space, std::uint64_t seed);

struct Algorithm {
  std::string name;     // lower case, as users write it
  std::string summary;  // one line: what it is, the actions and env it takes
  const SectionType* settings = nullptr;
  // Throws lfgen::Error for spaces it cannot learn. Set by rl/algorithms.cc (make_NAME_agent);
  // null in a build without agents (the fuzz build).
  AgentFactory make = nullptr;
  // What the algorithm needs of an env (the factory refuses other action spaces itself).
  bool discrete_actions = false;
  bool box_actions = false;
  bool goal_env = false;  // the observation holds achieved and desired goals (env/goal_env.h)
  // The section is written into every config.json, not only into its own algorithm's runs (true
  // for ppo and reinforce, whose runs' config.json has always held both).
  bool always_in_json = false;
  // Optional: refuses (lfgen::Error naming `env_name` and the fix) an env these settings cannot
  // train in, before any work; then readies a training env (not an evaluation env).
  void (*check_env)(const AgentConfig& config, const env::Env& env,
                    const std::string& env_name) = nullptr;
  void (*prepare_training_env)(const AgentConfig& config, env::Env& env,
                               const std::string& env_name) = nullptr;
};

// Every registered algorithm, in registration order (config.json writes sections in it).
const std::vector<Algorithm>& algorithms();
// The entry called `name`; throws lfgen::Error "unknown algorithm 'x': valid ones are ..." for
// any other name.
const Algorithm& algorithm(std::string_view name);
// The position of `name` in algorithms() (an internal invariant that it is registered).
std::size_t algorithm_index(std::string_view name);
// "ppo, reinforce, her, random": the registered names, for messages and help; with a `last`
// separator, e.g. (", ", " or "): "ppo, reinforce, her or random".
std::string algorithm_names(std::string_view separator = ", ");
std::string algorithm_names(std::string_view separator, std::string_view last);

}  // namespace lfgen::rl
