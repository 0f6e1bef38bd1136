// Schema transfer: an LF curriculum's tasks mapped to HF through LF_Gen's mapping, exactly or
// with the paper's noisy mapping (appendix): P_noisy = P_exact + N(0, diag(sigma^2)) with
// sigma_i = scale * (max_i - min_i) / 6 over each parameter's HF range, clipped into the range,
// integer and discrete parameters rounded to the nearest member, the goal unchanged. A noisy task
// that breaks its goal's minimum requirements (or that the HF env cannot build) is drawn again.
// The target task is the HF target itself and is never perturbed.
#pragma once

#include <cstdint>
#include <functional>

#include "base/random.h"
#include "curriculum/curriculum.h"
#include "lfgen/lf_gen.h"
#include "oomdp/spec.h"

namespace lfgen::curriculum {

struct NoiseConfig {
  bool enabled = false;
  double scale = 1.0;  // multiplies sigma, for robustness sweeps
  std::uint64_t seed = 0;
  int max_tries = 10000;
};

// Whether an HF task can be built by the HF env (empty: always).
using HfBuildable = std::function<bool(const oomdp::Task& hf_task)>;

// The HF curriculum of an LF curriculum (fidelity "hf"). The last task becomes spec.target.
// Throws lfgen::Error for a curriculum that says it is HF, a task that is not valid in the LF
// domain, a last task that is not the LF target, and when a noisy task meeting the requirements
// is not found in max_tries.
Curriculum transfer(const Curriculum& lf, const oomdp::Spec& spec, const LfGenResult& lf_gen,
                    const NoiseConfig& noise = {}, const HfBuildable& buildable = {});

// Whether the spec's HF env (when registered) can build a task with the spec's HF options; empty
// when the HF env is not registered (every task is taken).
HfBuildable hf_buildable(const oomdp::Spec& spec);

// `lfgen transfer`'s output document: curriculum_json of transfer(lf, spec, lf_gen, noise,
// hf_buildable(spec)) plus "noise": {"scale", "seed"} (null for the exact mapping).
Json transfer_document(const Curriculum& lf, const oomdp::Spec& spec, const LfGenResult& lf_gen,
                       const NoiseConfig& noise);

// One noisy draw of an HF task (the exact image of an LF task), redrawn until valid.
oomdp::Task noisy_task(const oomdp::Task& exact_hf, const oomdp::Spec& spec, double scale, Rng& rng,
                       const HfBuildable& buildable = {}, int max_tries = 10000);

}  // namespace lfgen::curriculum
