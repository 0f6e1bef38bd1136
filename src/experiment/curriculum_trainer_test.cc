// The curriculum search's trainer (curriculum_trainer.h): the policy it hands to a node's
// children is the agent's final state, without an off-policy replay unless the agent keeps it,
// and a child trained from it is the same child whatever the bytes left out.
#include "experiment/curriculum_trainer.h"

#include <gtest/gtest.h>

#include "oomdp/spec.h"
#include "rl/agent.h"
#include "rl/her_config.h"

namespace lfgen::experiment {
namespace {

rl::AgentConfig small_dqn(bool keep_replay) {
  rl::AgentConfig c;
  c.algo = "her";
  c.section<rl::HerConfig>().hidden = {32, 32};
  c.section<rl::HerConfig>().batch_size = 32;
  c.section<rl::HerConfig>().update_every = 10;
  c.section<rl::HerConfig>().keep_replay = keep_replay;
  return c;
}

oomdp::Task grid_task(const std::string& goal, int height) {
  return oomdp::Task(
      goal, {{"workspace", "wall", {{"length", 3.0}, {"width", 3.0}, {"height", double(height)}}},
             {"cubes", "object", {{"count", 1.0}}}});
}

// The weights of a policy (an agent of the trainer's config reading it).
std::vector<float> weights(const CurriculumTrainerConfig& cfg, const curriculum::PolicyBlob& p) {
  auto e = env::make_env(cfg.env_name, cfg.reference_task, cfg.options);
  auto agent = rl::make_agent(cfg.agent, e->observation_space(), e->action_space(), 1);
  agent->load_state(p);
  return agent->flat_parameters();
}

TEST(CurriculumTrainer, APolicyLeavesOutTheReplayTheNextTaskClears) {
  // That a child learns from this policy bit for bit as from the live agent is
  // HerAgent.FinishedRunKeepsNoReplayYetGoesOnAsTheLiveAgent (rl/her_test.cc).
  const oomdp::Spec spec =
      oomdp::load_spec(std::string(LFGEN_SOURCE_DIR) + "/src/domains/pick_place/pick_place.yaml");
  rl::StopCriterion never;
  never.threshold = 1.0;
  std::size_t bytes[2];
  for (int keep = 0; keep < 2; ++keep) {
    const CurriculumTrainerConfig cfg =
        curriculum_trainer_config(spec, oomdp::Fidelity::kLow, small_dqn(keep == 1), never);
    const auto train = make_curriculum_trainer(cfg);
    const auto source = train({}, grid_task("reach", 2), 600, 5);
    bytes[keep] = source.policy.size();
    // A child trains from it, the same child from the same seed (the bytes of two equal states
    // differ: libtorch numbers the modules it serialises; the weights are compared).
    const auto child = train(source.policy, grid_task("pick", 2), 400, 6);
    const auto again = train(source.policy, grid_task("pick", 2), 400, 6);
    EXPECT_EQ(child.steps, 400);
    EXPECT_EQ(weights(cfg, child.policy), weights(cfg, again.policy));
    EXPECT_NE(weights(cfg, child.policy), weights(cfg, source.policy));
  }
  // The stored transitions (17 + 1 floats each; all but the episode in progress of 600) are in
  // the policy only when the replay is kept.
  EXPECT_GE(bytes[1], bytes[0] + 550 * 18 * 4);
}

}  // namespace
}  // namespace lfgen::experiment
