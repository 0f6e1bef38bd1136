// Fuzz target `curriculum`: a curriculum file (`--curriculum C.json`, `lfgen transfer`), read
// by curriculum::parse_curriculum; each task is validated against the crafter LF domain and,
// when valid, mapped to HF, as `lfgen transfer` does.
#include <nlohmann/json.hpp>

#include "curriculum/curriculum.h"
#include "fuzz/fuzz_target.h"

namespace lfgen::fuzz {
namespace {

void curriculum_target(std::string_view input) {
  const Crafter& c = crafter();
  refusal_allowed([&] {
    const curriculum::Curriculum cur = curriculum::parse_curriculum(input, "curriculum.json");
    (void)curriculum::curriculum_json(cur).dump();
    for (const auto& t : cur.tasks) {
      refusal_allowed([&] {
        t.validate(c.lf.lf_domain, "curriculum.json");
        (void)c.lf.to_hf(t).describe();
      });
    }
  });
}

}  // namespace
}  // namespace lfgen::fuzz

LFGEN_FUZZ_TARGET("curriculum", lfgen::fuzz::curriculum_target)
