// The lf_priced condition's parts of the experiment (runner.cc; issue 38): its cost model, read
// and checked before any work, and what summary.json, timing.json and summary.md say of its
// priced LF searches (lf_priced/seed_S/curriculum.json, curriculum::search_json with hf_cost and
// no_curriculum). Internal to the experiment layer.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "base/json.h"
#include "curriculum/cost_model.h"
#include "curriculum/task_space.h"
#include "experiment/experiment_config.h"

namespace lfgen::experiment {

// The config's cost_model (null without the lf_priced condition): a cost_model.json, or a fidelity
// report's fidelity.json, fitted here (curriculum::fit_cost_model on its cost_evidence), so that
// an archived report prices a search without its runs. Throws lfgen::Error naming the config and
// the problem: a file that cannot be read, is not a cost model or a report, a fit refused, or
// no term for a goal of `space`.
std::shared_ptr<const curriculum::CostModel> load_priced_cost_model(
    const ExperimentConfig& cfg, const curriculum::TaskSpace& space);

// summary.json's "lf_priced_optimization" (per seed: score, LF steps, predicted HF steps,
// no_curriculum, tasks) from the priced searches (by seed: curriculum.json with its cost); adds
// each search's LF steps and wall seconds to `lf_steps` and `lf_wall` and its cost to `timing`.
Json priced_searches_json(const std::map<std::uint64_t, Json>& searches, Json& timing,
                          long long& lf_steps, double& lf_wall);
// summary.md's line per priced search: its curriculum, its predicted HF steps and, when empty,
// that no curriculum pays (lf_priced trains from scratch).
std::string priced_searches_markdown(const std::map<std::uint64_t, Json>& searches, bool once);

}  // namespace lfgen::experiment
