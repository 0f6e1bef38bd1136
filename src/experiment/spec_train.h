// Training on a spec's env, as `lfgen train` and Python's `lfgen.train` run it: one task
// (default: the fidelity's target) or a curriculum (its last task the target), each task's
// budget defaulted from the spec, the agent and the envs seeded from one seed. The CLI reads
// the files, this does the rest. Needs lfgen_rl.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "curriculum/curriculum.h"
#include "oomdp/domain.h"
#include "oomdp/spec.h"
#include "oomdp/task.h"
#include "rl/train.h"

namespace lfgen::experiment {

// LF budgets default to the spec's curriculum budgets; HF to this many steps per task.
inline constexpr long long kHfDefaultSteps = 20'000'000;

struct SpecTrainRequest {
  std::string spec_path;  // recorded in config.json (absolute)
  oomdp::Fidelity fidelity = oomdp::Fidelity::kLow;
  // At most one of the two; neither: the fidelity's target task. Each task is validated against
  // the fidelity's domain, `tasks_name` naming it in messages (a file path, "task").
  // A curriculum that says another fidelity ("fidelity": "hf" trained in LF) is refused.
  std::optional<oomdp::Task> task;
  std::optional<curriculum::Curriculum> curriculum;
  std::string tasks_name = "task";
  std::string algo = "ppo";    // ppo | reinforce
  long long steps = 0;         // budget of each task; 0: the defaults above
  long long source_steps = 0;  // budget of each source task when > 0 (else `steps`)
  // Seeds the agent (derive_seed(seed, 1)) and the envs (derive_seed(seed, 2)).
  std::uint64_t seed = 0;
  std::string config_path;  // agent file (YAML); empty: the defaults of algo and fidelity
  std::string out;          // run directory (rl/train.h); empty: nothing is written
  long long eval_every = 0;
  int eval_episodes = 32;
  rl::Progress progress = rl::Progress::kNone;
  // Called for each episode the stop criterion sees (rl::RunOptions::on_episode); an exception
  // from it stops the run as a kill would (the run directory resumes).
  std::function<void(const rl::EpisodeRecord&)> on_episode;
};

// Source tasks (all but a curriculum's last, or a task other than the target) have the source
// role (env::TaskRole). Throws lfgen::Error for a bad request, spec, task or agent file.
rl::TrainResult train_on_spec(const oomdp::Spec& spec, const SpecTrainRequest& request);

}  // namespace lfgen::experiment
