// A spec file: the user's one input. It describes the HF domain as an OOMDP (classes,
// parameters with ranges and units, goals), the HF target task, LF_Gen's inputs (X, n), the
// curriculum's constraints and search settings, and options for each fidelity's env.
// See docs/reference.md ("The spec file") for the format; every key is checked and every mistake is
// refused with the file, line, key and what would be valid.
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "oomdp/domain.h"
#include "oomdp/lf_dynamics.h"
#include "oomdp/task.h"

namespace lfgen::oomdp {

// Limits of a spec. A spec is a small hand-written file (the shipped ones are ~1 KiB); past a
// limit it is refused with the limit named, so that a wrong or hostile file gets a message
// instead of exhausting memory or time:
//   - the YAML text: yaml-cpp holds ~80 bytes per byte of text (a 3.6 MB file took 290 MB);
//   - classes, parameters, goals and discrete values: everything later walks these lists;
//   - the beam: a search holds one policy per candidate of a depth (candidates x width of
//     them, ~50-200 KiB each) and every node it evaluated (depth x candidates x width);
//   - step budgets: 1e15 steps are years at lfgen's speed, and sums of budgets stay exact.
inline constexpr std::size_t kMaxSpecBytes = std::size_t{1} << 20;
inline constexpr int kMaxClasses = 1000;
inline constexpr int kMaxParameters = 100;  // per class
inline constexpr int kMaxGoals = 100;
inline constexpr int kMaxDiscreteValues = 100000;
inline constexpr int kMaxCandidates = 1000;
inline constexpr int kMaxBeamWidth = 100;
inline constexpr int kMaxBeamBreadth = 10000;  // candidates x width
inline constexpr int kMaxDepth = 20;
inline constexpr long long kMaxSteps = 1'000'000'000'000'000;  // per task budget
// What is beyond the limits above in a beam or a step budget, e.g. "candidates = 5000 is more
// than lfgen searches (at most 1000)"; "" when nothing is. Shared by the spec loader and the
// experiment config, which prefix the file, line and key.
std::string search_limits_problem(long long candidates, long long beam_width, long long depth);
std::string step_budget_problem(long long steps);

// LF_Gen's inputs (paper, Algorithm 1): n, the largest cardinality kept as is, and X[c, p], the
// HF units per LF unit for each parameter that needs discretization.
struct LfGenConfig {
  int max_cardinality = 0;
  std::map<ParamRef, double> discretization;
};

// LF_Gen's discretization of a parameter whose range needs X (paper, Algorithm 1): HF = X * LF,
// the LF range the integers {ceil(lo / X), ..., floor(hi / X)} (a quotient within 1e-9 of an
// integer taken as that integer: 0.4 / 0.05 = 8.000000000000002 is 8).
//
// What makes X unusable for `range`, "" when nothing does: X not a finite number > 0; an X so
// small that the LF range reaches beyond 9e15 cells (where doubles stop counting exactly); an X
// so large that the LF range holds fewer than two cells. That is what "X far beyond the range"
// means for LF_Gen: with one cell every HF value of the parameter becomes the same LF value
// (the LF env cannot tell them apart, the search cannot vary it, and the mapping sends it to
// one HF value, X * cell, whatever the target's); with none there is no LF value at all. An X
// of at most (hi - lo) / 2 always leaves two cells or more. The spec loader and lf_gen() refuse
// such an X with this message.
std::string discretization_problem(const Range& range, double x);
// The LF range of `range` discretized by X; discretization_problem(range, x) must be "".
Range discretized_range(const Range& range, double x);
// The LF cell of an HF value: round(v / X), before clamping into the LF range.
double lf_cell(double hf_value, double x);

// One minimum requirement of a goal: the sum of `ref` over the task's objects of that class is
// at least `min` (in HF units).
struct Requirement {
  ParamRef ref;
  double min = 0.0;
  bool operator==(const Requirement&) const = default;
};

// A goal's requirements: met when all requirements of at least one alternative hold (an empty
// list of alternatives is always met).
struct GoalRequirements {
  std::vector<std::vector<Requirement>> any_of;
  bool operator==(const GoalRequirements&) const = default;
};

// The spec's `curriculum:` section (defaults from the ACuTE reference implementation).
struct CurriculumSpec {
  std::map<std::string, GoalRequirements> requirements;  // by goal
  std::vector<ParamRef> non_decreasing;  // parameters that must not decrease along a curriculum
  bool unique_goals = false;             // each goal at most once among the source tasks
  int candidates = 15;                   // random candidate tasks per beam node
  int beam_width = 4;
  int depth = 3;                       // source tasks before the target
  long long source_steps = 200'000;    // LF step budget of one source task
  long long target_steps = 1'000'000;  // LF step budget of the target task
  // Whether `task` (HF values) meets its goal's requirements.
  bool meets_requirements(const Task& task) const;
  bool operator==(const CurriculumSpec&) const = default;
};

struct Spec {
  std::string path;  // the file it was read from ("<string>" when parsed from text)
  Domain domain;     // the HF domain
  Task target;       // the HF target task
  LfGenConfig lf_gen;
  CurriculumSpec curriculum;
  // Env options per fidelity ("lf", "hf"): name -> value. The env checks the names.
  std::map<std::string, std::map<std::string, double>> env_options;
  // The line (1-based) of each option's key in `path`, for messages: fidelity -> name -> line.
  std::map<std::string, std::map<std::string, int>> env_option_lines;
  // The declarative LF dynamics (`lf_dynamics:`, oomdp/lf_dynamics.h), null when the spec has
  // none; the declared_grid env runs it.
  std::shared_ptr<const LfDynamics> lf_dynamics;
};

// What the spec says, as JSON, its path left out: the domain, the target, LF_Gen's inputs, the
// curriculum section and the env options, in a fixed order (two specs that parse to the same
// values give the same document, whatever their comments, layout or file). Folders whose results
// depend on a spec (a search, an experiment) keep it, so that a resume with an edited spec is
// refused (experiment/inputs.h).
Json spec_content_json(const Spec& spec);

// Reads and validates a spec file. Throws lfgen::Error (file:line: key: problem; what is valid).
Spec load_spec(const std::string& path);
// The same, from YAML text; `name` stands for the file in messages. The fuzz target
// fuzz/spec_fuzz.cc calls this.
Spec parse_spec(const std::string& yaml_text, const std::string& name = "<string>");

}  // namespace lfgen::oomdp
