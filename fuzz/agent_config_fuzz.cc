// Fuzz target `agent_config`: an agent file's text (`--config AGENT.yaml`), read by
// rl::parse_agent_file over two bases (PPO's LF defaults, REINFORCE's HF defaults). What it
// accepts must survive the JSON round trip a run directory's config.json makes.
#include <nlohmann/json.hpp>

#include "fuzz/fuzz_target.h"
#include "rl/config.h"

namespace lfgen::fuzz {
namespace {

void over(const std::string& text, const std::string& algo, oomdp::Fidelity fid) {
  rl::AgentFile base;
  base.agent = rl::AgentConfig::defaults(algo, fid);
  base.stop = rl::StopCriterion::defaults(fid);
  const rl::AgentFile f = rl::parse_agent_file(text, base, "agent.yaml");
  const Json agent = f.agent;
  const Json stop = f.stop;
  LFGEN_CHECK(rl::agent_config_from_json(Json::parse(agent.dump())) == f.agent);
  LFGEN_CHECK(rl::stop_criterion_from_json(Json::parse(stop.dump())) == f.stop);
}

void agent_config_target(std::string_view input) {
  const std::string text(input);
  refusal_allowed([&] { over(text, "ppo", oomdp::Fidelity::kLow); });
  refusal_allowed([&] { over(text, "reinforce", oomdp::Fidelity::kHigh); });
}

}  // namespace
}  // namespace lfgen::fuzz

LFGEN_FUZZ_TARGET("agent_config", lfgen::fuzz::agent_config_target)
