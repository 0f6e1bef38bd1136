// Normalizer: a running per-dimension mean and standard deviation of a stream of vectors, and
// the clipped normalisation (x - mean) / std of the HER paper's code (OpenAI baselines'
// Normalizer): inputs clipped to +-obs_clip first, the standard deviation at least eps, the
// result clipped to +-clip. The HER agent keeps one over its flat observations (the desired
// goal's dimensions see the relabelled goals too) and carries it from task to task with its
// networks. Sums are kept in double, so the statistics do not depend on how the stream was cut
// into batches. No libtorch here; update() and normalize() allocate nothing.
#pragma once

#include <span>
#include <vector>

namespace lfgen::rl {

class Normalizer {
 public:
  Normalizer() = default;
  // `dim` values per vector.
  Normalizer(int dim, double obs_clip, double clip, double eps);

  int dim() const { return dim_; }
  // Adds the rows of `x` (a multiple of dim() floats), each clipped to +-obs_clip.
  void update(std::span<const float> x);
  // out = clip((clip(x, +-obs_clip) - mean) / std, +-clip), row by row; out may alias x.
  void normalize(std::span<const float> x, std::span<float> out) const;

  double count() const { return count_; }
  const std::vector<double>& mean() const { return mean_; }
  const std::vector<double>& stddev() const { return std_; }

  // The sums (count, then sum and sum of squares per dim) as doubles, and back.
  std::vector<double> to_doubles() const;
  void from_doubles(std::span<const double> v);

 private:
  void recompute();

  int dim_ = 0;
  double obs_clip_ = 200.0, clip_ = 5.0, eps_ = 0.01;
  double count_ = 0.0;
  std::vector<double> sum_, sumsq_;
  std::vector<double> mean_, std_;  // from the sums (mean 0, std 1 before any update)
  std::vector<float> fmean_, finv_std_;
};

}  // namespace lfgen::rl
