// Fuzz target `mapping`: an affine mapping's JSON ({OBJECT: {PARAM: {"k": K, "l": L}}}, the
// "mapping" member of `lfgen generate`'s document), read by parse_affine_map and applied both
// ways to the crafter target tasks.
#include <nlohmann/json.hpp>

#include "fuzz/fuzz_target.h"
#include "lfgen/affine_map.h"

namespace lfgen::fuzz {
namespace {

void mapping_target(std::string_view input) {
  const Crafter& c = crafter();
  refusal_allowed([&] {
    const AffineMap m = parse_affine_map(input, "mapping.json");
    (void)Json(m).dump();
    refusal_allowed([&] { (void)m.to_hf(c.lf.lf_target).describe(); });
    refusal_allowed([&] { (void)m.to_lf(c.spec.target, c.lf.lf_domain).describe(); });
  });
}

}  // namespace
}  // namespace lfgen::fuzz

LFGEN_FUZZ_TARGET("mapping", lfgen::fuzz::mapping_target)
