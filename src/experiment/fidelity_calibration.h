// The fidelity report's calibration summary (fidelity.h, run_fidelity's `calibrate`): every
// candidate discretization's agreements side by side and the X the evidence favours.
// Internal to the experiment layer.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>  // CandidateScore holds a Json

#include "base/json.h"
#include "lfgen/discretization_option.h"
#include "oomdp/spec.h"

namespace lfgen::experiment {

// One candidate's report, as calibration.json holds it.
struct CandidateScore {
  double x = 0.0;
  std::string folder;  // its folder, relative to the report's ("." for the report itself)
  Json report;         // its fidelity.json
};

// calibration.json and calibration.md: each candidate's agreement, and the X whose agreement is
// highest (transfer agreement when the report has pairs: it is what the search relies on; else
// difficulty agreement; an undefined rho ranks last, ties go to the candidate given first).
// `spec_path` is written into the `lfgen generate` command that takes the best X.
std::pair<Json, std::string> calibration_report(const std::string& spec_path,
                                                const oomdp::Spec& spec,
                                                const DiscretizationOption& option,
                                                const std::vector<CandidateScore>& candidates);

}  // namespace lfgen::experiment
