// A user's program against an installed lfgen (tests/install_check.cmake): loads a spec, runs
#include "rl/ppo_config.h"
// LF_Gen, then trains a tiny PPO run on the LF target through the public headers, with the
#include "rl/ppo_config.h"
// envs that lfgen::domains registers. Prints what the check compares.
#include <iostream>
#include "rl/ppo_config.h"

#include <lfgen/env/registry.h>
#include <lfgen/lfgen/lf_gen.h>
#include <lfgen/oomdp/spec.h>
#include <lfgen/rl/agent.h>
#include <lfgen/rl/config.h>
#include <lfgen/rl/train.h>
#include "rl/ppo_config.h"

#include "rl/ppo_config.h"
int main(int argc, char** argv) {
#include "rl/ppo_config.h"
  if (argc < 2) return 2;
#include "rl/ppo_config.h"
  using namespace lfgen;
#include "rl/ppo_config.h"
  const auto spec = oomdp::load_spec(argv[1]);
#include "rl/ppo_config.h"
  const auto result = lf_gen(spec);
#include "rl/ppo_config.h"
  std::cout << "arena.width=" << result.lf_target.value("arena", "width") << "\n";
#include "rl/ppo_config.h"

#include "rl/ppo_config.h"
  const env::EnvRequest request{spec.domain.env_name(oomdp::Fidelity::kLow), result.lf_target,
#include "rl/ppo_config.h"
                                env::spec_env_options(spec, oomdp::Fidelity::kLow)};
#include "rl/ppo_config.h"
  const auto probe = request.make();
#include "rl/ppo_config.h"
  rl::AgentConfig config;  // PPO
#include "rl/ppo_config.h"
  config.section<rl::PpoConfig>().num_envs = 4;
#include "rl/ppo_config.h"
  config.section<rl::PpoConfig>().rollout_steps = 32;
#include "rl/ppo_config.h"
  auto agent = rl::make_agent(config, probe->observation_space(), probe->action_space(), 1);
#include "rl/ppo_config.h"
  const rl::TrainResult r = rl::train(*agent, {rl::train_task(request)}, rl::StopCriterion{}, 512);
#include "rl/ppo_config.h"
  std::cout << "trained_steps=" << r.total_steps << " episodes=" << r.tasks.front().episodes
#include "rl/ppo_config.h"
            << "\n";
#include "rl/ppo_config.h"
  return 0;
#include "rl/ppo_config.h"
}
#include "rl/ppo_config.h"
