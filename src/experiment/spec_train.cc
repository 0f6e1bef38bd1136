#include "experiment/spec_train.h"

#include <filesystem>
#include <utility>

#include <fmt/format.h>

#include "base/error.h"
#include "env/registry.h"
#include "experiment/campaign.h"
#include "lfgen/lf_gen.h"
#include "rl/config.h"

namespace lfgen::experiment {

rl::TrainResult train_on_spec(const oomdp::Spec& spec, const SpecTrainRequest& request) {
  if (request.task && request.curriculum) throw Error("give a task or a curriculum, not both");
  if (const std::string why = oomdp::step_budget_problem(request.steps); !why.empty()) {
    throw Error("steps: " + why);
  }
  if (const std::string why = oomdp::step_budget_problem(request.source_steps); !why.empty()) {
    throw Error("source steps: " + why);
  }
  const std::string& algo = rl::algorithm(request.algo).name;
  const oomdp::Fidelity fidelity = request.fidelity;
  const bool lf = fidelity == oomdp::Fidelity::kLow;
  const LfGenResult gen = lf_gen(spec);
  const oomdp::Domain& domain = lf ? gen.lf_domain : spec.domain;
  const oomdp::Task& target = lf ? gen.lf_target : spec.target;
  const std::string env_name = spec.domain.env_name(fidelity);

  const env::EnvOptions base = env::spec_env_options(spec, fidelity);
  std::vector<env::EnvRequest> requests;
  if (request.curriculum) {
    const auto& tasks = request.curriculum->tasks;
    if (tasks.empty()) throw Error(request.tasks_name + ": the curriculum has no tasks");
    if (const std::string why = curriculum::fidelity_problem(*request.curriculum, fidelity);
        !why.empty()) {
      throw Error(fmt::format(
          "{}: {}; train it with fidelity {}, or give a curriculum of {} "
          "tasks (lfgen transfer maps an LF one to HF)",
          request.tasks_name, why, request.curriculum->fidelity, oomdp::fidelity_name(fidelity)));
    }
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      tasks[i].validate(domain, request.tasks_name + ": tasks[" + std::to_string(i) + "]");
    }
    requests = env::curriculum_requests(env_name, tasks, base);
  } else {
    if (request.task) request.task->validate(domain, request.tasks_name);
    env::EnvRequest r{env_name, request.task.value_or(target), base};
    r.options.role = r.task == target ? env::TaskRole::kTarget : env::TaskRole::kSource;
    requests.push_back(std::move(r));
  }

  std::vector<rl::TrainTask> train_tasks;
  for (std::size_t i = 0; i < requests.size(); ++i) {
    env::EnvRequest& r = requests[i];
    const bool source = r.options.role == env::TaskRole::kSource;
    long long budget = kHfDefaultSteps;
    if (source && request.source_steps > 0) {
      budget = request.source_steps;
    } else if (request.steps > 0) {
      budget = request.steps;
    } else if (lf) {
      budget = source ? spec.curriculum.source_steps : spec.curriculum.target_steps;
    }
    std::string why;
    if (!env::can_build(env_name, r.task, r.options, &why)) {
      throw Error("task " + std::to_string(i + 1) + " (" + r.task.describe() +
                  ") cannot be built by " + env_name + ": " + why);
    }
    train_tasks.push_back(rl::train_task(std::move(r), budget));
  }

  StageRun run;
  run.budget = train_tasks.front().budget;
  run.tasks = std::move(train_tasks);
  run.seed = request.seed;
  run.dir = request.out;
  run.eval.every = request.eval_every;
  run.eval.episodes = request.eval_episodes;
  run.progress = request.progress;
  run.on_episode = request.on_episode;
  run.extra = Json{{"spec", std::filesystem::absolute(request.spec_path).string()},
                   {"fidelity", oomdp::fidelity_name(fidelity)},
                   {"seed", request.seed},
                   {"command", "train"}};
  return train_stage(rl::agent_file_for(algo, fidelity, request.config_path), run).result;
}

}  // namespace lfgen::experiment
