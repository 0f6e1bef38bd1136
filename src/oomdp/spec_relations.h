// A goal's requirement under curriculum.requires (internal to the spec loader): a minimum, or a
// relation between parameters (docs/lf_dynamics.md, Curriculum relations).
#pragma once

#include <functional>
#include <string>

#include <yaml-cpp/yaml.h>

#include "base/yaml_reader.h"
#include "oomdp/spec.h"

namespace lfgen::oomdp {

// `ref: MIN` or a relation `ref: other.param [+ N | - N]` (the total of ref at least that of
// other.param plus N), the value `v` read at `key`; `read_ref` reads a class.parameter (the
// loader's, with its messages). Throws lfgen::Error "FILE:LINE: KEY: problem; what is valid".
Requirement read_requirement(const yaml::Reader& r, ParamRef ref, const YAML::Node& v,
                             const std::string& key,
                             const std::function<ParamRef(const YAML::Node&)>& read_ref);

}  // namespace lfgen::oomdp
