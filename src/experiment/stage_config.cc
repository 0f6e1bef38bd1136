#include "experiment/stage_config.h"

#include <nlohmann/json.hpp>

namespace lfgen::experiment {

rl::AgentFile StageConfig::agent(oomdp::Fidelity f) const {
  return rl::agent_file_for(algo, f, agent_file);
}

Json StageConfig::to_json() const {
  Json o = Json::object();
  o["algo"] = algo;
  o["agent"] = agent_file;
  if (candidates) o["candidates"] = *candidates;
  if (beam_width) o["beam_width"] = *beam_width;
  if (depth) o["depth"] = *depth;
  if (steps) o["steps"] = *steps;
  if (source_steps) o["source_steps"] = *source_steps;
  if (target_steps) o["target_steps"] = *target_steps;
  if (stop_at_threshold) o["stop_at_threshold"] = true;
  if (eval_every) o["eval_every"] = *eval_every;
  if (eval_episodes) o["eval_episodes"] = *eval_episodes;
  return o;
}

}  // namespace lfgen::experiment
