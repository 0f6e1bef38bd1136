#include "env/space.h"

#include <cmath>
#include <sstream>
#include <utility>

#include <nlohmann/json.hpp>

#include "base/error.h"

namespace lfgen::env {

Space Space::discrete(int n) {
  LFGEN_CHECK(n > 0);
  Space s;
  s.kind_ = Kind::kDiscrete;
  s.n_ = n;
  return s;
}

Space Space::box(std::vector<int> shape, std::vector<float> low, std::vector<float> high) {
  Space s;
  s.kind_ = Kind::kBox;
  s.shape_ = std::move(shape);
  s.low_ = std::move(low);
  s.high_ = std::move(high);
  const int size = s.flat_size();
  LFGEN_CHECK(size > 0);
  LFGEN_CHECK(static_cast<int>(s.low_.size()) == size);
  LFGEN_CHECK(static_cast<int>(s.high_.size()) == size);
  for (int i = 0; i < size; ++i) LFGEN_CHECK(s.low_[i] <= s.high_[i]);
  return s;
}

Space Space::box(std::vector<int> shape, float low, float high) {
  int size = 1;
  for (int d : shape) size *= d;
  LFGEN_CHECK(size > 0);
  return box(std::move(shape), std::vector<float>(size, low), std::vector<float>(size, high));
}

int Space::flat_size() const {
  if (kind_ == Kind::kDiscrete) return 1;
  int size = 1;
  for (int d : shape_) size *= d;
  return size;
}

bool Space::contains(std::span<const float> x) const {
  if (static_cast<int>(x.size()) != flat_size()) return false;
  if (kind_ == Kind::kDiscrete) {
    const float a = x[0];
    // Written so that NaN fails.
    if (!(a >= 0.0F && a < static_cast<float>(n_))) return false;
    return std::floor(a) == a;
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(x[i] >= low_[i] && x[i] <= high_[i])) return false;
  }
  return true;
}

std::string Space::describe() const {
  std::ostringstream os;
  if (kind_ == Kind::kDiscrete) {
    os << "Discrete(" << n_ << ")";
    return os.str();
  }
  os << "Box(shape [";
  for (std::size_t i = 0; i < shape_.size(); ++i) os << (i ? ", " : "") << shape_[i];
  os << "]";
  bool uniform = true;
  for (std::size_t i = 1; i < low_.size(); ++i) {
    uniform = uniform && low_[i] == low_[0] && high_[i] == high_[0];
  }
  if (uniform) os << ", low " << low_[0] << ", high " << high_[0];
  os << ")";
  return os.str();
}

void to_json(Json& j, const Space& s) {
  if (s.is_discrete()) {
    j = Json{{"kind", "discrete"}, {"n", s.n()}};
  } else {
    j = Json{{"kind", "box"}, {"shape", s.shape()}, {"low", s.low()}, {"high", s.high()}};
  }
}

}  // namespace lfgen::env
