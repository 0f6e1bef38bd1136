// A curriculum (paper, Section II-B): an ordered list of tasks that ends on the target task.
// Its file form, read by `lfgen train --curriculum` and written by `lfgen optimize` and
// `lfgen transfer`, is {"fidelity": "lf"|"hf", "tasks": [TASK, ...]} with extra keys allowed.
#pragma once

#include <string>
#include <vector>

#include "base/json.h"
#include "oomdp/task.h"

namespace lfgen::curriculum {

struct Curriculum {
  std::string fidelity;            // "lf" or "hf"
  std::vector<oomdp::Task> tasks;  // source tasks, then the target
  // The source tasks (all but the last).
  std::vector<oomdp::Task> sources() const;
  bool operator==(const Curriculum&) const = default;
};

Json curriculum_json(const Curriculum& c);
Curriculum curriculum_from_json(const Json& j);
// Reads a curriculum file; throws lfgen::Error naming the file on any problem.
Curriculum load_curriculum(const std::string& path);

}  // namespace lfgen::curriculum
