// What changed between two JSON documents, for the refusal of a folder made with other settings
// (a run's config.json, a search's search.json, an experiment's config.json and inputs.json):
// the message names each setting that differs with its old and new value, not just "another
// config".
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "base/json.h"

namespace lfgen {

// One entry per value that differs, in the order of `before` then the keys only `after` has:
// "PATH OLD -> NEW", PATH the keys and indices from the top ("agent.ppo.learning_rate",
// "tasks[0].budget"), each value compact and cut after 60 bytes (json_excerpt); a key one side
// lacks shows "(none)" there. Arrays of the same length are compared element by element, others
// as a whole. Empty when the documents are equal.
std::vector<std::string> json_differences(const Json& before, const Json& after);

// json_differences joined for one line: "budget 100000 -> 120000, seed 1 -> 2", at most
// `max_listed` entries, then "and N more".
std::string describe_differences(const Json& before, const Json& after, std::size_t max_listed = 8);

}  // namespace lfgen
