// The stop criterion's view of a task's episodes, in one place: the trainer feeds it online and
// the experiment's metrics replay it from curve.csv, so "when was the threshold reached" has one
// definition (StopCriterion, rl/config.h, says when the criterion holds; this file says which
// episodes it sees, in which order, and when).
//
// Order. A batch of envs finishes its short episodes first; in a goal task those are its
// successes, so counted as they end, 64 envs would "reach" a success rate of 0.85 long before the
// policy has learnt anything. The criterion therefore sees episodes in the order they started
// (ties between envs that started on the same step broken by env index), and an episode only
// once no episode that started at or before it is still running: it is *released* at that step.
// When a batch of envs is replaced (a segment's end, a task's end) the episodes still running are
// dropped (they never ended) and every finished one is released.
//
// No libtorch here.
#pragma once

#include <cstdint>
#include <vector>

#include "base/json.h"
#include "rl/config.h"

namespace lfgen::rl {

// One finished episode. Steps count env steps (all envs of a batch together), as the trainer's
// counters do.
struct FinishedEpisode {
  long long start_step = 0;  // when it began
  long long end_step = 0;    // when it ended
  int env = 0;               // index of its env in the batch
  bool success = false;
  double episode_return = 0.0;
  int length = 0;
  // The task it played in a batch of mixed tasks (the HF teacher's, rl/teacher.h); 0 otherwise.
  // Every task's episodes take their place in the order; the trainer shows the criterion the
  // target's alone.
  int task = 0;
};

// Puts a batch's finished episodes into the criterion's order (see above). Allocation-free once
// its buffers have grown to the batch's needs.
class EpisodeOrder {
 public:
  // A new batch of `num_envs` envs whose first episodes all start at `step`. Nothing may be
  // pending (call release_all() first).
  void begin_batch(int num_envs, long long step);
  // The running episode of env `env` ended at `end_step`; the env's next one starts there.
  void finish(int env, long long end_step, bool success, double episode_return, int length,
              int task = 0);
  // The next episode the criterion may see, if any: the earliest (start, env) pending one that
  // started before every running episode.
  bool pop_released(FinishedEpisode* out);
  // The batch is being dropped: the next pending episode in order, whatever is running.
  bool pop_any(FinishedEpisode* out);
  bool empty() const { return pending_.empty(); }

 private:
  std::vector<long long> running_start_;  // per env: start step of its running episode
  std::vector<FinishedEpisode> pending_;  // a min-heap by (start_step, env)
};

// The released episodes of a task, fed in order; says when the stop criterion holds. Keeps the
// last episodes the criterion needs, no more.
class CriterionTracker {
 public:
  explicit CriterionTracker(StopCriterion criterion);

  // Adds the next released episode; returns whether the criterion holds with it.
  bool add(bool success, double episode_return);
  long long episodes() const { return episodes_; }
  // Success rate over the last `window` episodes (fewer while there are fewer; 0 with none).
  double success_rate(int window) const;
  // Over the criterion's largest window.
  double success_rate() const { return success_rate(criterion_.history()); }
  const StopCriterion& criterion() const { return criterion_; }

  // The tracker's state for checkpoints.
  Json to_json() const;
  void load_json(const Json& j);

 private:
  StopCriterion criterion_;
  int history_ = 1;
  long long episodes_ = 0;
  std::vector<unsigned char> successes_;
  std::vector<double> returns_;
};

}  // namespace lfgen::rl
