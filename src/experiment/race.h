// The HF race (the lf_raced condition, experiment/runner.h): LF proposes, HF chooses. The LF
// search's best curricula and the empty one (scratch) train in HF side by side in rungs of
// growing budget, as successive halving does (Jamieson and Talwalkar 2016; Hyperband, Li et al.
// 2018): rung i lets every surviving candidate run to rung_steps * eta^i HF steps in all (its
// sources included), then keeps the best ceil(n / eta) of them by the progress order below.
// Survivors go on from their own checkpoint (rl::RunOptions::pause_at_total_steps), so no step
// is trained twice. A pause ends the candidate's segment at the first update past the rung's
// budget (rl/train.h, Segments), so a candidate's run differs from the same run unraced only by
// one segment end per rung; its segments are otherwise those of every other HF run, so that its
// time to threshold is measured as theirs is. The race ends when a candidate's target reaches its
// threshold, or when one candidate is left, which then trains to its end like any run.
//
// Progress order (a rung's ranking; earlier is better):
//   1. reached the target's threshold, at fewer HF steps in all;
//   2. training on the target (its sources done) before still on a source;
//   3. on the target: the target's success rate as the stop criterion last saw it; on a source:
//      more sources done, then the current source's success rate;
//   4. the lower candidate index (0 is scratch, then the LF ranking), so ties favour no
//      curriculum and then LF's choice.
// A candidate whose run has ended without the threshold (its budget spent) cannot progress and
// leaves the race unless it is the last.
//
// Cost: every HF step of every candidate counts, as if the candidates of a rung advanced in
// lockstep: one dropped at a rung is charged the HF steps it trained; when the winner's target
// reaches the threshold after T HF steps in all, every other candidate of that rung is charged
// min(its steps, T) (the steps it would have trained when the race ended in a lockstep race; the
// race trains them to the rung's end, since the rung's runs go on side by side). The condition's
// time to threshold is the winner's (sources and target) plus the others' charges.
//
// Resume: with a state file, each finished rung's standings are written to it; a race run again
// reads them back rather than asking its trainer again (a candidate's run is by then past that
// rung's pause), and goes on from the first rung it lacks. Deterministic when the trainer is.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "base/json.h"
#include "experiment/race_config.h"
#include "rl/train.h"

namespace lfgen::experiment {

// A candidate after a rung.
struct RaceStanding {
  int candidate = 0;
  long long steps = 0;     // HF steps trained in all
  int tasks_done = 0;      // tasks of its curriculum finished
  bool on_target = false;  // its sources are done
  bool ended = false;      // its run has finished (its budget spent or its target reached)
  double success = 0.0;    // the current task's success as the stop criterion last saw it
  std::optional<long long> reached;  // HF steps in all when its target reached the threshold
  Json to_json() const;
  static RaceStanding from_json(const Json& j);
};

// The standing of candidate `candidate` whose curriculum has `tasks` tasks (the target last)
// after `r`.
RaceStanding standing_of(int candidate, int tasks, const rl::TrainResult& r);

// Whether `a` ranks before `b` in the progress order above.
bool race_ahead(const RaceStanding& a, const RaceStanding& b);

// Trains candidate k until `pause_at` HF steps in all (0: to its run's end; rl::train's pause)
// and returns its result.
using RaceTrainer = std::function<rl::TrainResult(int candidate, long long pause_at)>;

struct RaceResult {
  int winner = 0;
  rl::TrainResult winner_result;   // its run, trained to its end
  std::vector<long long> charged;  // HF steps charged to each candidate (the winner's: 0)
  long long overhead = 0;          // their sum
  Json record;                     // the rungs and the outcome (race.json)
};

// Races the candidates (tasks[k]: candidate k's task count). Throws lfgen::Error for a state file
// made by another race or damaged, and what the trainer throws.
RaceResult run_race(const std::vector<int>& tasks, const RaceTrainer& train,
                    const RaceConfig& config, const std::string& state_path = "");

}  // namespace lfgen::experiment
