// A user's program against an installed lfgen (tests/install_check.cmake): loads a spec, runs
// LF_Gen, then trains a tiny PPO run on the LF target through the public headers, with the
// envs that lfgen::domains registers. Prints what the check compares.
#include <iostream>

#include <lfgen/env/registry.h>
#include <lfgen/lfgen/lf_gen.h>
#include <lfgen/oomdp/spec.h>
#include <lfgen/rl/agent.h>
#include <lfgen/rl/config.h>
#include <lfgen/rl/train.h>

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  using namespace lfgen;
  const auto spec = oomdp::load_spec(argv[1]);
  const auto result = lf_gen(spec);
  std::cout << "arena.width=" << result.lf_target.value("arena", "width") << "\n";

  const env::EnvRequest request{spec.domain.env_name(oomdp::Fidelity::kLow), result.lf_target,
                                env::spec_env_options(spec, oomdp::Fidelity::kLow)};
  const auto probe = request.make();
  rl::AgentConfig config;  // PPO
  config.ppo.num_envs = 4;
  config.ppo.rollout_steps = 32;
  auto agent = rl::make_agent(config, probe->observation_space(), probe->action_space(), 1);
  const rl::TrainResult r = rl::train(*agent, {rl::train_task(request)}, rl::StopCriterion{}, 512);
  std::cout << "trained_steps=" << r.total_steps << " episodes=" << r.tasks.front().episodes
            << "\n";
  return 0;
}
