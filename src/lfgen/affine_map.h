// AffineMap: the LF <-> HF mapping F of the paper (Section II-D), one affine function per
// (object, parameter): HF = k * LF + l. LF_Gen produces it; schema transfer applies it.
#pragma once

#include <map>
#include <string>
#include <string_view>

#include "base/json.h"
#include "base/json_parse.h"
#include "oomdp/domain.h"
#include "oomdp/task.h"

namespace lfgen {

struct Affine {
  double k = 1.0;
  double l = 0.0;
  bool operator==(const Affine&) const = default;
};

class AffineMap {
 public:
  AffineMap() = default;

  // Sets the map of `object.param`.
  void set(const std::string& object, const std::string& param, Affine a);
  // Throws lfgen::Error when the map has no entry for `object.param`.
  const Affine& get(const std::string& object, const std::string& param) const;
  // object -> param -> (k, l), sorted by name.
  const std::map<std::string, std::map<std::string, Affine>>& entries() const { return entries_; }

  // HF task of an LF task: every value v becomes k * v + l (the goal is unchanged). Integral
  // results (counts) are exact. Throws lfgen::Error for an object or parameter with no entry.
  oomdp::Task to_hf(const oomdp::Task& lf_task) const;
  // LF task of an HF task: (v - l) / k rounded to the nearest value of the LF range and
  // clamped into it, the ranges read from `lf_domain`.
  oomdp::Task to_lf(const oomdp::Task& hf_task, const oomdp::Domain& lf_domain) const;

  bool operator==(const AffineMap&) const = default;

 private:
  std::map<std::string, std::map<std::string, Affine>> entries_;
};

// The reader's limits for a mapping's JSON: it has an entry for each object of a task, so that
// no object of it may have more members than a task may hold objects.
inline constexpr JsonLimits kMappingJsonLimits{
    oomdp::kMaxObjects, "a mapping has an entry for each object of a task, at most 1000"};

// JSON: {OBJECT: {PARAM: {"k": K, "l": L}}}. affine_map_from_json throws lfgen::Error on
// another shape, a key other than "k" and "l" in an entry, a non-number, a non-finite k or l,
// or k = 0.
void to_json(Json& j, const AffineMap& m);
AffineMap affine_map_from_json(const Json& j);
// A mapping's JSON text (e.g. `lfgen generate`'s "mapping" member written to a file) ->
// AffineMap; `name` prefixes every message. The fuzz target fuzz/mapping_fuzz.cc calls this.
AffineMap parse_affine_map(std::string_view json_text, const std::string& name);

}  // namespace lfgen
