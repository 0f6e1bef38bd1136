// `lfgen render --policy RUN_DIR -o out.mp4|out.gif`: a trained policy played for a few
// episodes in the env of the run's last task (LF or HF, as trained), each frame drawn by the
// env's own draw() (the code behind the still pictures) and written by cli/video.h.
#pragma once

#include <cstdint>
#include <string>

namespace lfgen::cli {

struct PolicyVideoArgs {
  std::string run_dir;
  std::string out;  // .mp4 or .gif
  int episodes = 1;
  bool stochastic = false;  // sample actions; default the greedy (most likely / mean) action
  std::uint64_t seed = 0;   // episode k is seeded derive_seed(seed, k), as lfgen rollout's
  int width_px = 640;
  int fps = 10;
};

// Prints the file and, per episode, its length, return and success as one JSON line. Throws
// lfgen::Error for a run directory that holds no policy, or a video that cannot be written.
void render_policy_video(const PolicyVideoArgs& args);

}  // namespace lfgen::cli
