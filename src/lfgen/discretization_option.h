// Discretization constants given on the command line instead of the spec's
// lf_gen.discretization (issue 22): `lfgen fidelity --calibrate PARAM=X1,X2,...` tries each X,
// and `lfgen generate --discretization PARAM=X` takes the chosen one back.
//
// PARAM is CLASS.PARAM of a parameter that LF_Gen discretizes (its cardinality is above the
// spec's n), or several joined by '+' (`wall.width+wall.height=0.5`: one X for all of them, as
// an arena's two sides). Each X must be a number that LF_Gen accepts for every one of them
// (oomdp::discretization_problem); candidates are distinct.
#pragma once

#include <string>
#include <vector>

#include "oomdp/spec.h"

namespace lfgen {

inline constexpr int kMaxDiscretizationCandidates = 32;

struct DiscretizationOption {
  std::vector<oomdp::ParamRef> params;
  std::vector<double> values;  // in the order given
  // "wall.width=0.25" for values[i]: a name for the candidate (folder names, reports).
  std::string label(std::size_t i) const;
  std::string params_text() const;  // "wall.width+wall.height"
};

// Parses `text` against `spec`. Throws lfgen::Error naming `option` (e.g. "--calibrate"), the
// problem and what is valid: no '=', a parameter that is not CLASS.PARAM of the domain or that
// LF_Gen does not discretize, a value that is not a number or that LF_Gen refuses, a repeated
// value, no value, more than kMaxDiscretizationCandidates values, or more than `max_values`.
DiscretizationOption parse_discretization_option(const std::string& text, const oomdp::Spec& spec,
                                                 const std::string& option,
                                                 int max_values = kMaxDiscretizationCandidates);

// `spec` with lf_gen.discretization[p] = x for every p of `params`.
oomdp::Spec with_discretization(oomdp::Spec spec, const std::vector<oomdp::ParamRef>& params,
                                double x);

}  // namespace lfgen
