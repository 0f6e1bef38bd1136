#include "oomdp/range.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"

namespace lfgen::oomdp {

namespace {

bool is_int(double v) {
  return std::isfinite(v) && v == std::floor(v);
}

std::string fmt_num(double v) {
  if (is_int(v) && std::fabs(v) < 1e15) return fmt::format("{}", static_cast<long long>(v));
  return fmt::format("{}", v);
}

}  // namespace

Range Range::continuous(double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) {
    throw Error(fmt::format("range [{}, {}] has a non-finite bound; write finite numbers", lo, hi));
  }
  if (lo > hi) {
    throw Error(fmt::format("range [{}, {}] has lo > hi; write [lo, hi] with lo <= hi", fmt_num(lo),
                            fmt_num(hi)));
  }
  return {Kind::kContinuous, lo, hi, {}};
}

Range Range::integer(std::int64_t lo, std::int64_t hi) {
  if (lo > hi) {
    throw Error(
        fmt::format("integer range [{}, {}] has lo > hi; write [lo, hi] with lo <= hi", lo, hi));
  }
  return {Kind::kInteger, static_cast<double>(lo), static_cast<double>(hi), {}};
}

Range Range::discrete(std::vector<double> values) {
  if (values.empty()) {
    throw Error("discrete set is empty; list at least one value, e.g. values: [0, 1]");
  }
  for (double v : values) {
    if (!std::isfinite(v)) {
      throw Error(
          fmt::format("discrete set holds a non-finite value ({}); write finite numbers", v));
    }
  }
  std::sort(values.begin(), values.end());
  if (std::adjacent_find(values.begin(), values.end()) != values.end()) {
    throw Error("discrete set lists a value twice; list each value once");
  }
  const double lo = values.front();
  const double hi = values.back();
  return {Kind::kDiscrete, lo, hi, std::move(values)};
}

double Range::cardinality() const {
  switch (kind_) {
    case Kind::kContinuous:
      return std::numeric_limits<double>::infinity();
    case Kind::kInteger:
      return hi_ - lo_ + 1.0;
    case Kind::kDiscrete:
      return static_cast<double>(values_.size());
  }
  return 0.0;
}

bool Range::is_integral() const {
  switch (kind_) {
    case Kind::kContinuous:
      return false;
    case Kind::kInteger:
      return true;
    case Kind::kDiscrete:
      return std::all_of(values_.begin(), values_.end(), is_int);
  }
  return false;
}

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  switch (kind_) {
    case Kind::kContinuous:
      return v >= lo_ && v <= hi_;
    case Kind::kInteger:
      return is_int(v) && v >= lo_ && v <= hi_;
    case Kind::kDiscrete:
      return std::binary_search(values_.begin(), values_.end(), v);
  }
  return false;
}

double Range::clamp(double v) const {
  if (std::isnan(v)) return v;
  switch (kind_) {
    case Kind::kContinuous:
      return std::clamp(v, lo_, hi_);
    case Kind::kInteger: {
      // Nearest integer, ties to the smaller one, then into [lo, hi].
      double r = std::ceil(v - 0.5);
      return std::clamp(r, lo_, hi_);
    }
    case Kind::kDiscrete: {
      auto it = std::lower_bound(values_.begin(), values_.end(), v);
      if (it == values_.begin()) return *it;
      if (it == values_.end()) return values_.back();
      const double above = *it;
      const double below = *(it - 1);
      return (above - v < v - below) ? above : below;
    }
  }
  return v;
}

double Range::at(std::size_t i) const {
  LFGEN_CHECK(kind_ != Kind::kContinuous && static_cast<double>(i) < cardinality());
  if (kind_ == Kind::kInteger) return lo_ + static_cast<double>(i);
  return values_[i];
}

std::string Range::describe() const {
  switch (kind_) {
    case Kind::kContinuous:
      return fmt::format("[{}, {}]", fmt_num(lo_), fmt_num(hi_));
    case Kind::kInteger:
      return fmt::format("integers {}..{}", fmt_num(lo_), fmt_num(hi_));
    case Kind::kDiscrete: {
      // A long set shows its first values and its last, so that a message stays short.
      constexpr std::size_t kShown = 12;
      std::string s = "{";
      for (std::size_t i = 0; i < values_.size(); ++i) {
        if (values_.size() > kShown + 1 && i == kShown) {
          s += fmt::format(", ... ({} values in all), {}", values_.size(), fmt_num(values_.back()));
          break;
        }
        if (i > 0) s += ", ";
        s += fmt_num(values_[i]);
      }
      return s + "}";
    }
  }
  return "";
}

Json number_json(double v) {
  if (is_int(v) && std::fabs(v) < 9e15) return Json(static_cast<long long>(v));
  return Json(v);
}

void to_json(Json& j, const Range& r) {
  j = Json::object();
  switch (r.kind()) {
    case Range::Kind::kContinuous:
      j["range"] = Json::array({number_json(r.lo()), number_json(r.hi())});
      break;
    case Range::Kind::kInteger:
      j["range"] = Json::array({number_json(r.lo()), number_json(r.hi())});
      j["integer"] = true;
      break;
    case Range::Kind::kDiscrete: {
      Json vals = Json::array();
      for (double v : r.values()) vals.push_back(number_json(v));
      j["values"] = vals;
      break;
    }
  }
}

Range range_from_json(const Json& j) {
  if (!j.is_object())
    throw Error("a range must be an object: {\"range\": [lo, hi]} or {\"values\": [..]}");
  if (j.contains("values")) {
    std::vector<double> v;
    for (const auto& x : j.at("values")) {
      if (!x.is_number()) throw Error("a range's values must be numbers");
      v.push_back(x.get<double>());
    }
    return Range::discrete(std::move(v));
  }
  if (!j.contains("range") || !j.at("range").is_array() || j.at("range").size() != 2) {
    throw Error("a range needs \"range\": [lo, hi] or \"values\": [..]");
  }
  const double lo = j.at("range")[0].get<double>();
  const double hi = j.at("range")[1].get<double>();
  if (j.value("integer", false)) {
    if (!is_int(lo) || !is_int(hi) || std::fabs(lo) > 9e15 || std::fabs(hi) > 9e15) {
      throw Error("an integer range needs integer bounds of at most 9e15 in magnitude");
    }
    return Range::integer(static_cast<std::int64_t>(lo), static_cast<std::int64_t>(hi));
  }
  return Range::continuous(lo, hi);
}

}  // namespace lfgen::oomdp
