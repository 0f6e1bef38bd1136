// One fidelity's stage of a campaign (experiment/campaign.h) as every experiment kind's config
// gives it: the algorithm, the agent file, the budgets and the target's evaluations. Read from
// YAML in one place (config_yaml::read_stage); torch-free, so that the config readers build
// without libtorch (fuzz/).
#pragma once

#include <optional>
#include <string>

#include "base/json.h"
#include "oomdp/domain.h"  // Fidelity
#include "rl/config.h"

namespace lfgen::experiment {

// One fidelity's stage of a campaign: its agent and budgets. Each kind's config file reads the
// keys it has (config_yaml::read_stage, StageKeys); the others stay unset.
struct StageConfig {
  std::string algo = "ppo";  // an rl algorithm name (rl/algorithm.h)
  std::string agent_file;    // empty: the defaults for the algorithm and fidelity
  std::optional<int> candidates, beam_width, depth;  // the LF curriculum search's beam
  // The budget of each run's task (the fidelity report's `steps`).
  std::optional<long long> steps;
  std::optional<long long> source_steps, target_steps;  // per source task; the target's
  bool stop_at_threshold = false;                       // the target stops when it holds
  std::optional<long long> eval_every;                  // the target's evaluations
  std::optional<int> eval_episodes;

  // The agent file for fidelity `f` (rl::agent_file_for). Throws lfgen::Error for a bad file.
  rl::AgentFile agent(oomdp::Fidelity f) const;
  // config.json's form: algo and agent, then each key that is set.
  Json to_json() const;
};

// The keys a kind's stage has beyond algo and agent.
struct StageKeys {
  bool steps = false;         // steps
  bool target_steps = false;  // target_steps
  bool beam = false;          // beam: {candidates, width, depth}
  bool eval = false;          // eval: {every, episodes} and stop_at_threshold
};

}  // namespace lfgen::experiment
