// The trainer's progress lines on stderr (internal to src/rl/train.cc): a live line on a
// terminal, one line every few seconds elsewhere, none when asked.
#pragma once

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include <fmt/format.h>

#include "rl/train.h"
#include "rl/train_state.h"

namespace lfgen::rl::training {

using Clock = std::chrono::steady_clock;

inline std::string human_count(double v) {
  if (v >= 1e9) return fmt::format("{:.2f}G", v / 1e9);
  if (v >= 1e6) return fmt::format("{:.2f}M", v / 1e6);
  if (v >= 1e3) return fmt::format("{:.1f}k", v / 1e3);
  return fmt::format("{:.0f}", v);
}

inline std::string human_time(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long long t = std::llround(s);
  return fmt::format("{}:{:02}:{:02}", t / 3600, (t / 60) % 60, t % 60);
}

class ProgressPrinter {
 public:
  ProgressPrinter(Progress mode, double every) : every_(every) {
    if (mode == Progress::kAuto) mode = isatty(STDERR_FILENO) ? Progress::kTty : Progress::kPlain;
    mode_ = mode;
  }

  // Called every batch step; prints when due.
  void tick(const State& st, int tasks, long long budget, double sps, double success, bool force) {
    if (mode_ == Progress::kNone) return;
    const auto now = Clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (!force && since < (mode_ == Progress::kTty ? 0.25 : every_)) return;
    last_ = now;
    const double eta = sps > 0 ? static_cast<double>(budget - st.task_steps) / sps : NAN;
    const std::string line =
        fmt::format("task {}/{}  steps {}/{}  {} steps/s  episodes {}  success {:.2f}  ETA<={}",
                    st.task + 1, tasks, human_count(static_cast<double>(st.task_steps)),
                    human_count(static_cast<double>(budget)), human_count(sps), st.task_episodes,
                    success, human_time(eta));
    if (mode_ == Progress::kTty) {
      std::fprintf(stderr, "\r\033[K%s", line.c_str());
      live_ = true;
    } else {
      std::fprintf(stderr, "[train] %s\n", line.c_str());
    }
    std::fflush(stderr);
  }

  void message(const std::string& text) {
    if (mode_ == Progress::kNone) return;
    if (live_) std::fprintf(stderr, "\r\033[K");
    live_ = false;
    std::fprintf(stderr, "[train] %s\n", text.c_str());
    std::fflush(stderr);
  }

  ~ProgressPrinter() {
    if (live_) std::fprintf(stderr, "\n");
  }

 private:
  Progress mode_ = Progress::kNone;
  double every_;
  bool live_ = false;
  Clock::time_point last_ = Clock::now();
};

}  // namespace lfgen::rl::training
