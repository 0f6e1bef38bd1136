// The RL side of curriculum search: a curriculum::Trainer that trains an lfgen agent on one
// task from a serialised policy (Agent::save_final_state bytes; empty = a fresh network), until the
// stop criterion or the budget. beam_search and score_curriculum call it; no libtorch here.
// It lives above both layers it joins: the curriculum layer knows no agent, rl no curriculum.
#pragma once

#include <cstdint>
#include <string>

#include "curriculum/beam_search.h"
#include "env/registry.h"
#include "oomdp/spec.h"
#include "rl/config.h"

namespace lfgen::experiment {

struct CurriculumTrainerConfig {
  rl::AgentConfig agent;
  rl::StopCriterion stop;
  std::string env_name;     // the env of the fidelity being trained
  env::EnvOptions options;  // its options (the spec's env: section)
  // The fidelity's target task: it reads the spaces, and any other task is a source task.
  oomdp::Task reference_task;
};

// Thread-safe: each call builds its own agent and envs.
curriculum::Trainer make_curriculum_trainer(const CurriculumTrainerConfig& config);

// The config for a spec at a fidelity: its env, options and target (mapped to LF for kLow).
CurriculumTrainerConfig curriculum_trainer_config(const oomdp::Spec& spec, oomdp::Fidelity fidelity,
                                                  const rl::AgentConfig& agent,
                                                  const rl::StopCriterion& stop);

}  // namespace lfgen::experiment
