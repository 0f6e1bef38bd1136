// TaskSpace: the source tasks a curriculum may use (ACuTE): tasks made by varying the parameters
// of the target task's objects inside their LF ranges, and the goal among the domain's goals,
// subject to the spec's declarative constraints (curriculum: section):
//   - each goal's minimum requirements (checked on the task mapped to HF, in HF units);
//   - parameters that must not decrease along the curriculum (nor exceed the target's value);
//   - optionally, each goal at most once among the source tasks;
//   - the task can be built by the envs of both fidelities (a predicate the caller gives;
//     TaskSpace::for_spec gives the usual one).
#pragma once

#include <functional>
#include <optional>
#include <span>
#include <string>

#include "base/random.h"
#include "lfgen/lf_gen.h"
#include "oomdp/spec.h"

namespace lfgen::curriculum {

// Whether an LF task (and its HF image) can be built; nullptr-equivalent: always true.
using BuildablePredicate = std::function<bool(const oomdp::Task& lf_task)>;

class TaskSpace {
 public:
  TaskSpace(oomdp::Spec spec, LfGenResult lf, BuildablePredicate buildable = {});
  // The task space of a spec with its registered envs: an LF task is allowed when the LF env
  // builds it, the HF env (when registered) builds its HF image, and its goal does not already
  // hold at reset (env::goal_holds_at_reset: such a source task ends at the first step, costs
  // the criterion's minimum of episodes and hands its policy on unchanged, so a search would keep
  // it as a free, useless step that fills a beam slot and an HF curriculum with nothing).
  static TaskSpace for_spec(oomdp::Spec spec, LfGenResult lf);

  const oomdp::Task& lf_target() const { return lf_.lf_target; }
  const LfGenResult& lf() const { return lf_; }
  const oomdp::Spec& spec() const { return spec_; }

  // Whether `task` may follow `prefix` (the source tasks before it) in a curriculum.
  bool valid(const oomdp::Task& task, std::span<const oomdp::Task> prefix) const;
  // Why not (empty when valid).
  std::string why_invalid(const oomdp::Task& task, std::span<const oomdp::Task> prefix) const;
  // Draws a source task uniformly (per parameter and goal) that may follow `prefix`, by
  // rejection; nullopt when none was found in `max_tries` draws.
  std::optional<oomdp::Task> sample(Rng& rng, std::span<const oomdp::Task> prefix,
                                    int max_tries = 100000) const;

 private:
  oomdp::Spec spec_;
  LfGenResult lf_;
  BuildablePredicate buildable_;
};

}  // namespace lfgen::curriculum
