// Choosing one of n actions from a row of log-probabilities (internal to rl, no libtorch): the
// sampling PPO and REINFORCE share, written once so that both draw the same action for the same
// uniform number.
#pragma once

#include <cmath>

namespace lfgen::rl {

// The most likely action (the first of equals).
inline int argmax_action(const float* log_probs, int n) {
  int a = 0;
  for (int k = 1; k < n; ++k) a = log_probs[k] > log_probs[a] ? k : a;
  return a;
}

// The action whose cumulative probability first exceeds u (u uniform in [0, 1)); the last one
// when rounding leaves the sum below u.
inline int sample_action(const float* log_probs, int n, double u) {
  double cum = 0.0;
  for (int k = 0; k < n; ++k) {
    cum += std::exp(static_cast<double>(log_probs[k]));
    if (u < cum) return k;
  }
  return n - 1;
}

}  // namespace lfgen::rl
