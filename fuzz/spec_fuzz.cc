// Fuzz target `spec`: a spec file's text, as `lfgen generate SPEC` reads it: parse and validate
// (oomdp::parse_spec), run LF_Gen, and write the generate document.
#include <nlohmann/json.hpp>

#include "fuzz/fuzz_target.h"

namespace lfgen::fuzz {
namespace {

void spec_target(std::string_view input) {
  refusal_allowed([&] {
    const oomdp::Spec spec = oomdp::parse_spec(std::string(input), "spec.yaml");
    const LfGenResult lf = lf_gen(spec);
    (void)generate_document(spec, lf).dump();
    // The mapping takes the target to LF and back.
    (void)lf.to_hf(lf.to_lf(spec.target));
  });
}

}  // namespace
}  // namespace lfgen::fuzz

LFGEN_FUZZ_TARGET("spec", lfgen::fuzz::spec_target)
