// Running mean/std normaliser (see normalizer.h).
#include "rl/normalizer.h"

#include <algorithm>
#include <cmath>

#include "base/error.h"

namespace lfgen::rl {

Normalizer::Normalizer(int dim, double obs_clip, double clip, double eps)
    : dim_(dim),
      obs_clip_(obs_clip),
      clip_(clip),
      eps_(eps),
      sum_(dim, 0.0),
      sumsq_(dim, 0.0),
      mean_(dim, 0.0),
      std_(dim, 1.0),
      fmean_(dim, 0.0F),
      finv_std_(dim, 1.0F) {
  LFGEN_CHECK(dim > 0 && obs_clip > 0 && clip > 0 && eps > 0);
}

void Normalizer::update(std::span<const float> x) {
  LFGEN_CHECK(dim_ > 0 && x.size() % dim_ == 0);
  const std::size_t rows = x.size() / dim_;
  for (std::size_t r = 0; r < rows; ++r) {
    const float* row = x.data() + r * dim_;
    for (int k = 0; k < dim_; ++k) {
      const double v = std::clamp(static_cast<double>(row[k]), -obs_clip_, obs_clip_);
      sum_[k] += v;
      sumsq_[k] += v * v;
    }
  }
  count_ += static_cast<double>(rows);
  recompute();
}

void Normalizer::recompute() {
  if (count_ <= 0) return;
  for (int k = 0; k < dim_; ++k) {
    mean_[k] = sum_[k] / count_;
    const double var = sumsq_[k] / count_ - mean_[k] * mean_[k];
    std_[k] = std::sqrt(std::max(eps_ * eps_, var));
    fmean_[k] = static_cast<float>(mean_[k]);
    finv_std_[k] = static_cast<float>(1.0 / std_[k]);
  }
}

void Normalizer::normalize(std::span<const float> x, std::span<float> out) const {
  LFGEN_CHECK(dim_ > 0 && x.size() % dim_ == 0 && out.size() == x.size());
  const auto oc = static_cast<float>(obs_clip_);
  const auto c = static_cast<float>(clip_);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const std::size_t k = i % dim_;
    const float v = std::clamp(x[i], -oc, oc);
    out[i] = std::clamp((v - fmean_[k]) * finv_std_[k], -c, c);
  }
}

std::vector<double> Normalizer::to_doubles() const {
  std::vector<double> v;
  v.reserve(1 + 2 * static_cast<std::size_t>(dim_));
  v.push_back(count_);
  v.insert(v.end(), sum_.begin(), sum_.end());
  v.insert(v.end(), sumsq_.begin(), sumsq_.end());
  return v;
}

void Normalizer::from_doubles(std::span<const double> v) {
  if (v.size() != 1 + 2 * static_cast<std::size_t>(dim_)) {
    throw Error("normaliser state of the wrong size");
  }
  count_ = v[0];
  std::copy(v.begin() + 1, v.begin() + 1 + dim_, sum_.begin());
  std::copy(v.begin() + 1 + dim_, v.end(), sumsq_.begin());
  recompute();
}

}  // namespace lfgen::rl
