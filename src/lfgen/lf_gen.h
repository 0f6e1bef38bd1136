// LF_Gen: the paper's Algorithm 1. From the HF domain and target task, the discretization
// constants X[c, p] and the cardinality bound n, it builds the LF domain, the LF target task and
// the affine mapping F between them.
//
// For each HF class, an LF class of the same name. For each parameter p of a class: when
// |Range(p)| <= n the LF range is the HF range and the map is the identity (k = 1, l = 0);
// otherwise the LF range is the integers {ceil(lo / X), ..., floor(hi / X)} and the map is
// k = X, l = 0 (HF = X * LF; the paper writes f = 1 / X for HF -> LF). Each object of the HF
// target gets an LF object of the same name and class, whose values are the HF ones or
// round(value / X) clamped into the LF range.
#pragma once

#include <string>

#include "base/json.h"
#include "lfgen/affine_map.h"
#include "oomdp/domain.h"
#include "oomdp/spec.h"
#include "oomdp/task.h"

namespace lfgen {

struct LfGenResult {
  oomdp::Domain lf_domain;
  oomdp::Task lf_target;
  AffineMap mapping;  // HF = k * LF + l, per object parameter of the target

  // mapping.to_lf(hf_task, lf_domain).
  oomdp::Task to_lf(const oomdp::Task& hf_task) const { return mapping.to_lf(hf_task, lf_domain); }
  oomdp::Task to_hf(const oomdp::Task& lf_task) const { return mapping.to_hf(lf_task); }
};

// Throws lfgen::Error when a parameter needs discretization and has no X, or an X that
// oomdp::discretization_problem refuses (not > 0, or so large that the parameter would keep
// fewer than two LF cells, or so small that its cells pass 9e15).
LfGenResult lf_gen(const oomdp::Domain& hf_domain, const oomdp::Task& hf_target,
                   const oomdp::LfGenConfig& config);
// lf_gen on a spec's domain, target and lf_gen section.
LfGenResult lf_gen(const oomdp::Spec& spec);

// The document `lfgen generate` prints:
//   {"domain": NAME,
//    "lf": {"envs": {..}, "goals": [..], "classes": {CLASS: {PARAM: RANGE}}, "target": TASK},
//    "hf": {"classes": .., "target": TASK},
//    "mapping": {OBJECT: {PARAM: {"k": K, "l": L}}}}
Json generate_document(const oomdp::Spec& spec, const LfGenResult& result);

}  // namespace lfgen
