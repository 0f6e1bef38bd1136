// train(): an agent trained along a sequence of tasks (a curriculum; one task = learning from
// scratch). The same networks carry on from task to task (a fidelity's observation layout does
// not change with its task); the optimiser is reset at each task. A task ends when the stop
// criterion holds (unless the task asks to go on after it: its steps-to-threshold is recorded
// either way) or its step budget is spent; then the next task begins. No libtorch here.
//
// Episode order: the stop criterion sees a task's episodes in start order, each once every
// episode that started at or before it has ended (rl/criterion.h, shared with the experiment's
// metrics). Steps to threshold is the task's step count at the release of the episode with which
// the criterion first holds; it includes the wait for the earlier-started episodes to end (at
// most num_envs x the episode limit).
//
// Segments: the envs of a task are built afresh every `checkpoint_every` steps (rounded up to
// whole updates) with seed derive_seed(derive_seed(seed, task), segment). At a segment's end the
// episodes still running are dropped and every finished one is released. That is what makes a
// run resumable bit for bit: a checkpoint is taken at a segment's end, where nothing but the
// agent and the counters needs saving. A run with a directory and one without make the same
// learning. A segment also ends at a pause (RunOptions::pause_at_total_steps). Dropping the
// running episodes is not neutral for a criterion on training episodes (the dropped ones are the
// longer ones, more often failures): measured on crafter's HF target, scratch cut into 12.5k-step
// segments met its criterion at 0.84x the steps of the same seeds in one segment (8 seeds), so
// runs that are compared keep the same checkpoint_every, and a pause adds only one segment end.
//
// Evaluation (RunOptions::eval): the last task of the sequence (the target) is evaluated at its
// step 0, every eval.every steps (at the first batch step at or past each multiple) and at its
// end, with rl/evaluate.h on fixed seeds; training is not affected by it. With an evaluation
// stop criterion (StopCriterion::source, rl/config.h) every task is evaluated so, on the
// criterion's schedule (stop.eval_every, stop.eval_episodes; RunOptions::eval may only repeat
// it), and a task's steps to threshold is the step of its first passing evaluation.
//
// The HF teacher (TrainTask::mix, below): the last task's episodes draw their task from a set.
//
// A run directory holds:
//   config.json   what the run was made with (agent config, stop criterion, budget, seed,
//                 tasks, evaluation, and the caller's extra fields); a different config in a
//                 used directory is refused
//   curve.csv     one row per episode the criterion saw, in the order it saw them: global_step
//                 (when the episode ended), task, episode (1-based, in release order),
//                 start_step and release_step (global steps), env, return, length, success,
//                 wall_seconds, steps_per_second, policy_loss, value_loss, entropy, approx_kl
//                 (the losses of the agent's latest update); wall_seconds and steps_per_second
//                 are wall-clock columns, every other one is a function of the seeds
//   eval.csv      one row per evaluation (of the last task; of every task with an evaluation
//                 criterion): task, task_step, global_step, then success_rate,
//                 mean_return, mean_length for the stochastic and the greedy policy; each row
//                 is on disk when its evaluation ends
//   checkpoint.bin  the agent and the trainer's counters, written atomically (temp + rename)
//                 at each segment's end and each task's end
//   result.json   written last, when the run has finished (TrainResult::to_json)
//   teacher.json  with the HF teacher only: its draws and HF steps per task (TaskMix)
//   lfgen.lock    held (base/folder_lock.h) while train() writes the directory: a second
//                 train() on it, in this process or another, is refused naming the holder
// train() on a finished directory trains nothing: it loads the final agent and returns the
// stored result (without a checkpoint too, where RunOptions::needs_final_agent is false). On a
// cut-off directory it resumes from the checkpoint (curve.csv and eval.csv are cut back to the
// checkpoint's rows) and ends as the uninterrupted run would have.
//
// A NaN or infinity in a loss, a gradient norm or a parameter stops the run with lfgen::Error;
// the last checkpoint (all finite) stays.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "base/json.h"
#include "env/env.h"
#include "env/registry.h"
#include "rl/agent.h"
#include "rl/config.h"
#include "rl/evaluate.h"
#include "rl/teacher.h"

namespace lfgen::rl {

struct TaskMix;

// One task of a sequence: what makes its envs, and how it is named and recorded. The trainer
// knows nothing else of a task (train_task() below makes one for a registered env).
struct TrainTask {
  std::string env;   // the env's name, for messages
  std::string name;  // the task, for people: TaskResult::task, messages
  Json record;       // what config.json records of the task (with the fields below)
  // Makes one env of the task (rl/evaluate.h): called num_envs times per segment and once per
  // evaluation episode; every env it makes must have the agent's spaces.
  EnvMaker make_env;
  long long budget = 0;  // steps on this task; 0: train()'s budget
  // > 0: the task's budget is this many steps of the whole run, less the steps of the tasks
  // before it (at least one batch): every run of a comparison then covers the same steps.
  long long until_total_steps = 0;
  // false: the task goes on after the criterion holds, until its budget is spent.
  bool stop_at_threshold = true;
  // The HF teacher (rl/teacher.h): set on the last task alone, its training episodes draw their
  // task from mix->sources and this one (see TaskMix). Null: every episode plays this task.
  std::shared_ptr<const TaskMix> mix;
};

// A task trained with the HF teacher: each env slot of the batch holds an env of every task of
// the set (the sources, then the target: the TrainTask that holds the mix), built once per
// segment, and at each episode's reset plays the task the teacher draws (TSCL-style learning
// progress with an exploration floor and a cap on each source's HF steps; the seed is
// derive_seed(RunOptions::seed, 0x7EAC)). The task's steps are the steps of every task (all HF
// steps of the run), so its steps to threshold counts them all; its budget, evaluations
// (make_env: the target's) and stop criterion are the target's, and curve.csv and the criterion
// see the target's episodes alone (in their place in the start order of all episodes).
// teacher.json in the run directory reports the draws, episodes, successes and HF steps per
// task (TaskTeacher::report), rewritten at each checkpoint; checkpoints hold the teacher's state.
// The sources' budget and until_total_steps are not read.
struct TaskMix {
  std::vector<TrainTask> sources;
  TeacherConfig teacher;  // its seed is set by train()
};

// One finished episode, as a curve.csv row.
struct EpisodeRecord {
  long long global_step = 0;   // env steps since the run began, when the episode ended
  long long start_step = 0;    // ... when it began
  long long release_step = 0;  // ... when the stop criterion saw it
  int env = 0;                 // its env's index in the batch
  int task = 0;                // index in the task sequence
  long long episode = 0;       // 1-based, within the task, in release order
  double episode_return = 0.0;
  int length = 0;
  bool success = false;
  double wall_seconds = 0.0;
  double steps_per_second = 0.0;
  UpdateStats update;  // the agent's latest update
};

enum class Progress {
  kNone,   // silent
  kAuto,   // kTty when stderr is a terminal, else kPlain
  kTty,    // one live line on stderr (task, steps, steps/s, success rate, ETA)
  kPlain,  // a plain line on stderr every log_every_seconds and at each task's end
};

struct RunOptions {
  std::uint64_t seed = 0;                  // seeds the envs (the agent has its own seed)
  std::string dir;                         // run directory; empty: nothing is written
  long long checkpoint_every = 1'000'000;  // steps per segment (see above)
  Progress progress = Progress::kNone;
  double log_every_seconds = 10.0;
  Json extra = Json::object();  // more fields for config.json (e.g. the CLI's spec path)
  EvalOptions eval;             // evaluation of the last task (see above); every = 0: none
  // Called for each episode the criterion sees (after it is written to curve.csv).
  std::function<void(const EpisodeRecord&)> on_episode;
  // false: the caller does not use the agent after train() (the experiment's HF runs), so a
  // finished directory whose checkpoint.bin was removed (it holds the replay: tens of MB; an
  // archived run keeps its small files) still counts as finished and is read back from its
  // result.json; the agent is then left as it was. true: a finished run needs its checkpoint,
  // whose final agent is loaded.
  bool needs_final_agent = true;
  // Test hook: stop (as if killed, writing nothing more) after this many updates in this call;
  // 0: never. The returned result has finished = false.
  long long stop_after_updates = 0;
  // > 0: pause at the first update (or task's end) where the run's total steps reach this many,
  // ending the segment there (see Segments above), its checkpoint written, and return with
  // finished = false and TrainResult::current; train() again on the directory with a larger
  // pause (or none) goes on from there, as the run with a segment end at the pause would: bit for
  // bit the run without the pause when the pause falls on one of its segment ends, and the same
  // bytes for the same pauses, killed and resumed or not. A run already past it returns at once.
  // An HF race pauses its candidates so (experiment/race.h). Without a directory, ignored.
  long long pause_at_total_steps = 0;
};

struct TaskResult {
  std::string task;  // oomdp::Task::describe()
  long long steps = 0;
  long long episodes = 0;
  // Steps on this task when the stop criterion first held; nullopt when it never did.
  std::optional<long long> steps_to_threshold;
  // Over the criterion's largest window (last episodes); with an evaluation criterion, the
  // last evaluation's success rate of its policy.
  double final_success_rate = 0.0;
  bool operator==(const TaskResult&) const = default;
};

struct TrainResult {
  std::vector<TaskResult> tasks;
  long long total_steps = 0;
  // Steps of every task before the last plus the last one's steps to threshold: the
  // curriculum's cost of reaching the target (nullopt when the last task never reached it).
  std::optional<long long> total_steps_to_threshold;
  double final_success_rate = 0.0;  // the last task's
  double wall_seconds = 0.0;        // summed over the sessions of a resumed run
  bool finished = false;  // false only when stop_after_updates cut or pause_at paused the run
  // A run that is not finished: its unfinished task so far (task empty when the cut fell between
  // tasks), its success rate as the stop criterion last saw it. Not part of to_json.
  TaskResult current;

  Json to_json() const;
  static TrainResult from_json(const Json& j);
};

// A registered env's task: name = task.describe(), record = request.to_json() (env, task,
// options with the role, layout), envs from request.make().
TrainTask train_task(env::EnvRequest request, long long budget = 0);

// Trains `agent` along `tasks` (at least one). `budget`: steps per task unless the task names
// its own. Throws lfgen::Error for an env that cannot be built, spaces that differ from the
// agent's, a run directory made with another config or being written by another train(), or a
// NaN/inf during training.
TrainResult train(Agent& agent, const std::vector<TrainTask>& tasks, const StopCriterion& stop,
                  long long budget, const RunOptions& run = {});

}  // namespace lfgen::rl
