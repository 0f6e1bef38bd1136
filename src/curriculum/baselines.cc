#include "curriculum/baselines.h"

#include <fmt/format.h>

#include "base/error.h"
#include "base/random.h"

namespace lfgen::curriculum {

Curriculum none_curriculum(const TaskSpace& space) {
  return {"lf", {space.lf_target()}};
}

Curriculum random_curriculum(const TaskSpace& space, int length, std::uint64_t seed) {
  Rng rng(seed);
  Curriculum c{"lf", {}};
  for (int i = 0; i < length; ++i) {
    auto t = space.sample(rng, c.tasks);
    if (!t)
      throw Error("no valid source task could be drawn: check the spec's curriculum constraints");
    c.tasks.push_back(*t);
  }
  c.tasks.push_back(space.lf_target());
  return c;
}

Curriculum handcrafted_curriculum(const TaskSpace& space, const std::string& path) {
  Curriculum c = load_curriculum(path);
  if (const std::string why = fidelity_problem(c, oomdp::Fidelity::kLow); !why.empty()) {
    throw Error(
        fmt::format("{}: {}; a handcrafted curriculum is of LF tasks, which lfgen maps to "
                    "HF itself: give the LF one",
                    path, why));
  }
  c.fidelity = "lf";
  std::vector<oomdp::Task> prefix;
  for (std::size_t i = 0; i + 1 < c.tasks.size(); ++i) {
    const std::string why = space.why_invalid(c.tasks[i], prefix);
    if (!why.empty()) throw Error(fmt::format("{}: task {}: {}", path, i + 1, why));
    prefix.push_back(c.tasks[i]);
  }
  if (!(c.tasks.back() == space.lf_target())) {
    throw Error(fmt::format("{}: the last task must be the LF target task", path));
  }
  return c;
}

}  // namespace lfgen::curriculum
