// Baseline curricula of the same form as an optimised one (LF tasks, ending on the target):
//   none         the target alone;
//   random       `length` random valid source tasks (TaskSpace::sample, in sequence);
//   handcrafted  a curriculum file shipped with the domain (crafter: the reference
//                implementation's hand-set curriculum, src/domains/crafter/handcrafted.json).
#pragma once

#include <cstdint>
#include <string>

#include "curriculum/curriculum.h"
#include "curriculum/task_space.h"

namespace lfgen::curriculum {

Curriculum none_curriculum(const TaskSpace& space);
// Throws lfgen::Error when no valid task can be drawn.
Curriculum random_curriculum(const TaskSpace& space, int length, std::uint64_t seed);
// Reads `path` (LF tasks: a file that says "fidelity": "hf" is refused), checks every source
// task against the space's constraints and that the last one is the LF target.
Curriculum handcrafted_curriculum(const TaskSpace& space, const std::string& path);

}  // namespace lfgen::curriculum
