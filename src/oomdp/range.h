// Range: the set of values an OOMDP parameter can take (paper, Section II-C: Range(C.p)).
//
// Three kinds:
//   continuous  [lo, hi]              cardinality infinite
//   integer     {lo, lo + 1, ..., hi}  cardinality hi - lo + 1
//   discrete    an explicit, sorted set of distinct values {v1, ..., vm}
// A Range is an immutable value. Its cardinality decides LF_Gen's branch (DESIGN.md).
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "base/json.h"

namespace lfgen::oomdp {

class Range {
 public:
  enum class Kind { kContinuous, kInteger, kDiscrete };

  // Factories validate their arguments and throw lfgen::Error on lo > hi, a non-finite bound,
  // an empty or non-finite set. Discrete values are sorted and must be distinct.
  static Range continuous(double lo, double hi);
  static Range integer(std::int64_t lo, std::int64_t hi);
  static Range discrete(std::vector<double> values);

  Kind kind() const { return kind_; }
  double lo() const { return lo_; }
  double hi() const { return hi_; }
  // The explicit values of a discrete range; empty for the other kinds.
  const std::vector<double>& values() const { return values_; }

  // Number of values; +infinity for a continuous range (even when lo == hi).
  double cardinality() const;
  // True when every value is an integer (integer ranges, discrete sets of integers).
  bool is_integral() const;
  bool contains(double v) const;
  // The member of the range nearest to v (ties go to the smaller value). NaN stays NaN.
  double clamp(double v) const;
  // The i-th value (0-based) of a finite range, in increasing order.
  double at(std::size_t i) const;
  // Human-readable form used in error messages: "[1, 3]", "integers 4..12", "{0, 1, 2}".
  std::string describe() const;

  bool operator==(const Range&) const = default;

 private:
  Range(Kind kind, double lo, double hi, std::vector<double> values)
      : kind_(kind), lo_(lo), hi_(hi), values_(std::move(values)) {}

  Kind kind_ = Kind::kContinuous;
  double lo_ = 0.0;
  double hi_ = 0.0;
  std::vector<double> values_;
};

// JSON form (the same keys as the spec file):
//   {"range": [lo, hi]}  {"range": [lo, hi], "integer": true}  {"values": [..]}
void to_json(Json& j, const Range& r);
Range range_from_json(const Json& j);

// Writes v as a JSON integer when it is integral, else as a double.
Json number_json(double v);

}  // namespace lfgen::oomdp
