// lfgen's JSON type: insertion-ordered, so that documents keep the spec's order of classes,
// parameters and objects (and golden files are stable).
#pragma once

#include <nlohmann/json_fwd.hpp>

namespace lfgen {
using Json = nlohmann::ordered_json;
}  // namespace lfgen
