// The LF curriculum search on a spec, as `lfgen optimize` and Python's `lfgen.optimize` run it:
// ACuTE beam search with the spec's curriculum settings (each overridable), optionally scoring
// the none, random and handcrafted baselines. Writes OUT/curriculum.json (the best curriculum,
// its score and every node of the search; curriculum::search_json), OUT/search.log, the
// finished nodes in OUT/nodes/ and OUT/inputs.json (experiment/inputs.h). Needs
// lfgen_rl.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>  // SpecOptimizeResult holds a Json

#include "base/json.h"
#include "curriculum/beam_search.h"
#include "oomdp/spec.h"
#include "rl/config.h"

namespace lfgen::experiment {

struct SpecOptimizeRequest {
  std::string spec_path;    // recorded in the search's fingerprint
  std::string out;          // output folder (required)
  std::string config_path;  // LF agent file (YAML); empty: the defaults of algo
  std::string algo = "ppo";
  std::uint64_t seed = 0;
  int jobs = 1;  // candidates trained in parallel
  // nullopt: the spec's curriculum section.
  std::optional<int> candidates, width, depth;
  std::optional<long long> source_steps, target_steps;
  bool baselines = false;
  std::string handcrafted;  // handcrafted curriculum file scored with the baselines (only)
  // The priced search (curriculum/beam_search.h): an HF cost model file (lfgen fidelity's
  // cost_model.json; empty: the unpriced search) and the HF budget per source task that caps a
  // source's predicted HF steps (nullopt: uncapped).
  std::string cost_model;
  std::optional<long long> hf_source_steps;
  // Another search's output folder (an earlier optimize of the same spec, agent, settings and
  // seed, priced or not) whose trained nodes this search takes instead of training them again
  // (curriculum/beam_search.h, "Shared nodes"); the result is the same. Empty: none.
  std::string share_nodes;
  // Progress lines (the search's log); called from worker threads, one call at a time. Empty:
  // none.
  std::function<void(const std::string&)> log;
};

struct SpecOptimizeResult {
  Json document;        // curriculum.json's content
  std::string report;   // what `lfgen optimize` prints: the best curriculum and the search cost
  std::string written;  // path of curriculum.json
};

// The beam search's shape and budgets, as lfgen optimize and lfgen experiment both set them:
// each value given, else the spec's `curriculum:` section; refused (lfgen::Error) past the
// search's limits or the step budgets, or with jobs < 1.
struct SearchShape {
  std::optional<int> candidates, width, depth;
  std::optional<long long> source_steps, target_steps;
};
curriculum::BeamSearchConfig beam_search_config(const oomdp::Spec& spec, const SearchShape& shape,
                                                int jobs);
// What a search's stored nodes were made with (BeamSearchConfig::fingerprint): a resumed search
// with another agent, stop criterion or spec is refused.
Json search_fingerprint(const rl::AgentFile& agent, const std::string& spec_path);

// Throws lfgen::Error, before the search, for bad settings, an agent file that cannot be used or
// whose agent cannot learn in the LF env, a handcrafted file that is not an LF curriculum of the
// task space (or is given without baselines), a cost model that cannot be read or has no term
// for a goal of the task space (or an HF source budget without one), an output folder that
// cannot be used,
// an output folder another search is writing (OUT/lfgen.lock, base/folder_lock.h), or one whose
// search was made with another spec or agent (OUT/inputs.json, experiment/inputs.h).
SpecOptimizeResult optimize_on_spec(const oomdp::Spec& spec, const SpecOptimizeRequest& request);

}  // namespace lfgen::experiment
