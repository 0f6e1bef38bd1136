// Observation and action spaces (as in Gym): Discrete(n) or a Box of floats with a shape and
// per-element bounds. Agents see only spaces, never a domain's types.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "base/json.h"

namespace lfgen::env {

class Space {
 public:
  enum class Kind { kDiscrete, kBox };

  // Discrete(n): actions 0..n-1, carried as one float holding the index.
  static Space discrete(int n);
  // Box: `low` and `high` have one entry per element (product of `shape`).
  static Space box(std::vector<int> shape, std::vector<float> low, std::vector<float> high);
  // Box with the same bounds for every element.
  static Space box(std::vector<int> shape, float low, float high);

  Kind kind() const { return kind_; }
  bool is_discrete() const { return kind_ == Kind::kDiscrete; }
  int n() const { return n_; }  // number of actions of a Discrete space
  const std::vector<int>& shape() const { return shape_; }
  const std::vector<float>& low() const { return low_; }
  const std::vector<float>& high() const { return high_; }
  // Floats one element occupies in a buffer: 1 for Discrete, prod(shape) for Box.
  int flat_size() const;
  // Whether `x` (flat_size floats) is a member: an integral index in [0, n) or inside bounds.
  bool contains(std::span<const float> x) const;
  std::string describe() const;

  bool operator==(const Space&) const = default;

 private:
  Kind kind_ = Kind::kDiscrete;
  int n_ = 0;
  std::vector<int> shape_;
  std::vector<float> low_, high_;
};

void to_json(Json& j, const Space& s);

}  // namespace lfgen::env
