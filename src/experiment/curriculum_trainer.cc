#include "experiment/curriculum_trainer.h"

#include <optional>

#include "experiment/campaign.h"
#include "lfgen/lf_gen.h"
#include "rl/agent.h"
#include "rl/train.h"

namespace lfgen::experiment {

using rl::TaskResult;
using rl::TrainResult;

curriculum::Trainer make_curriculum_trainer(const CurriculumTrainerConfig& config) {
  // Read the spaces once; every env of a fidelity has the same ones.
  const auto probe = env::make_env(config.env_name, config.reference_task, config.options);
  // An agent that cannot learn in the env is refused now, not at the search's first node.
  rl::make_agent_for(config.agent, *probe, 0);
  const env::Space obs = probe->observation_space();
  const env::Space act = probe->action_space();
  // The search's runs checkpoint nothing: no checkpoint_every (segments of the default length).
  const rl::AgentFile file{config.agent, config.stop, std::nullopt};
  return [config, file, obs, act](const curriculum::PolicyBlob& start, const oomdp::Task& task,
                                  long long budget, std::uint64_t seed) {
    // Source tasks get the env's source-task rewards (crafter: the break bonus); the target not.
    env::EnvRequest request{config.env_name, task, config.options};
    request.options.role =
        task == config.reference_task ? env::TaskRole::kTarget : env::TaskRole::kSource;
    StageRun run;
    run.tasks = {rl::train_task(std::move(request), budget)};
    run.budget = budget;
    run.seed = seed;
    run.observation_space = obs;
    run.action_space = act;
    run.start = start;
    const StageResult trained = train_stage(file, run);
    const TrainResult& r = trained.result;
    curriculum::TrainOutcome out;
    const TaskResult& t = r.tasks.front();
    out.reached = t.steps_to_threshold.has_value();
    out.steps = out.reached ? *t.steps_to_threshold : t.steps;
    out.success_rate = t.final_success_rate;
    // A beam node's policy only ever starts a new task (which clears an off-policy replay):
    // its final state, without the replay (rl/agent.h), is the same start in a fraction of the
    // bytes.
    out.policy = trained.agent->save_final_state();
    return out;
  };
}

CurriculumTrainerConfig curriculum_trainer_config(const oomdp::Spec& spec, oomdp::Fidelity fidelity,
                                                  const rl::AgentConfig& agent,
                                                  const rl::StopCriterion& stop) {
  CurriculumTrainerConfig c;
  c.agent = agent;
  c.stop = stop;
  c.env_name = spec.domain.env_name(fidelity);
  c.options = env::spec_env_options(spec, fidelity);
  c.reference_task = fidelity == oomdp::Fidelity::kLow ? lf_gen(spec).lf_target : spec.target;
  return c;
}

}  // namespace lfgen::experiment
