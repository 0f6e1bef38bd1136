// The lf_raced condition's race settings (experiment/race.h), torch-free and header-only so
// that the config readers build without the trainer (fuzz/).
#pragma once

#include <nlohmann/json.hpp>

#include "base/json.h"

namespace lfgen::experiment {

struct RaceConfig {
  int candidates = 3;             // the LF search's best curricula raced beside scratch
  long long rung_steps = 50'000;  // the first rung's HF steps per candidate, sources included
  int eta = 2;                    // keep the best 1 / eta; multiply the budget by eta
  Json to_json() const {
    return Json{{"candidates", candidates}, {"rung_steps", rung_steps}, {"eta", eta}};
  }
};

}  // namespace lfgen::experiment
