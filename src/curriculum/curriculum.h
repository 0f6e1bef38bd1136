// A curriculum (paper, Section II-B): an ordered list of tasks that ends on the target task.
// Its file form, read by `lfgen train --curriculum` and written by `lfgen optimize` and
// `lfgen transfer`, is {"fidelity": "lf"|"hf", "tasks": [TASK, ...]} with extra keys allowed
// (optimize's "steps", "score", "search"; a handwritten "about"). "fidelity" may be left out; when
// given it must be "lf" or "hf" and the fidelity the curriculum is used in (fidelity_problem).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "base/json.h"
#include "oomdp/domain.h"
#include "oomdp/task.h"

namespace lfgen::curriculum {

struct Curriculum {
  std::string fidelity;            // "lf", "hf" or "" (not said)
  std::vector<oomdp::Task> tasks;  // source tasks, then the target
  // The source tasks (all but the last).
  std::vector<oomdp::Task> sources() const;
  bool operator==(const Curriculum&) const = default;
};

// Longest curriculum lfgen reads: every task of it is trained on in turn.
inline constexpr int kMaxCurriculumTasks = 1000;

// What is wrong with using `c` in `used`: "" when it says that fidelity or none, else e.g.
// "it is an HF curriculum (\"fidelity\": \"hf\"), not an LF one". Whoever uses a curriculum
// (train, transfer, the handcrafted baselines) refuses it with this and the way out.
std::string fidelity_problem(const Curriculum& c, oomdp::Fidelity used);

Json curriculum_json(const Curriculum& c);
// Throws lfgen::Error naming the problem (and the task's index), a "fidelity" other than "lf"
// and "hf" included.
Curriculum curriculum_from_json(const Json& j);
// A curriculum file's text -> Curriculum; `name` (the file) prefixes every message. The fuzz
// target fuzz/curriculum_fuzz.cc calls this.
Curriculum parse_curriculum(std::string_view json_text, const std::string& name);
// Reads a curriculum file; throws lfgen::Error naming the file on any problem.
Curriculum load_curriculum(const std::string& path);

}  // namespace lfgen::curriculum
