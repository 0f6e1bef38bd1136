// Reads and checks a spec's `lf_dynamics:` section (oomdp/lf_dynamics.h; internal to
// lfgen::core, called by the spec loader).
#pragma once

#include <memory>
#include <string>

#include <yaml-cpp/yaml.h>

#include "base/yaml_reader.h"
#include "oomdp/domain.h"
#include "oomdp/lf_dynamics.h"

namespace lfgen::oomdp {

using yaml::Reader;

// `node` is the section itself (a mapping) or a file name (relative to the spec's folder) that
// holds it. Throws lfgen::Error "FILE:LINE: lf_dynamics.KEY: problem; what is valid".
std::shared_ptr<const LfDynamics> read_lf_dynamics(const Reader& r, const YAML::Node& node,
                                                   const Domain& domain);

}  // namespace lfgen::oomdp
