// train(): tasks in sequence, segments of fresh env batches, the run directory and its
// checkpoints, progress output.
#include "rl/train.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/files.h"
#include "base/folder_lock.h"
#include "base/json_diff.h"
#include "base/json_parse.h"
#include "base/kill_point.h"
#include "base/quote.h"
#include "base/random.h"
#include "base/run_folder.h"
#include "env/vec_env.h"
#include "rl/checkpoint.h"
#include "rl/criterion.h"
#include "rl/row_file.h"
#include "rl/train_mix.h"
#include "rl/train_progress.h"
#include "rl/train_state.h"

namespace lfgen::rl {

namespace fs = std::filesystem;

Json TrainResult::to_json() const {
  Json j = Json::object();
  Json ts = Json::array();
  for (const auto& t : tasks) {
    Json e = Json::object();
    e["task"] = t.task;
    e["steps"] = t.steps;
    e["episodes"] = t.episodes;
    e["steps_to_threshold"] = t.steps_to_threshold ? Json(*t.steps_to_threshold) : Json(nullptr);
    e["final_success_rate"] = t.final_success_rate;
    ts.push_back(std::move(e));
  }
  j["tasks"] = std::move(ts);
  j["total_steps"] = total_steps;
  j["total_steps_to_threshold"] =
      total_steps_to_threshold ? Json(*total_steps_to_threshold) : Json(nullptr);
  j["final_success_rate"] = final_success_rate;
  j["wall_seconds"] = wall_seconds;
  j["finished"] = finished;
  return j;
}

TrainResult TrainResult::from_json(const Json& j) {
  TrainResult r;
  try {
    for (const auto& e : j.at("tasks")) {
      TaskResult t;
      t.task = e.at("task").get<std::string>();
      t.steps = e.at("steps").get<long long>();
      t.episodes = e.at("episodes").get<long long>();
      if (!e.at("steps_to_threshold").is_null()) {
        t.steps_to_threshold = e.at("steps_to_threshold").get<long long>();
      }
      t.final_success_rate = e.at("final_success_rate").get<double>();
      r.tasks.push_back(std::move(t));
    }
    r.total_steps = j.at("total_steps").get<long long>();
    if (!j.at("total_steps_to_threshold").is_null()) {
      r.total_steps_to_threshold = j.at("total_steps_to_threshold").get<long long>();
    }
    r.final_success_rate = j.at("final_success_rate").get<double>();
    r.wall_seconds = j.at("wall_seconds").get<double>();
    r.finished = j.at("finished").get<bool>();
  } catch (const nlohmann::json::exception& e) {
    throw Error(std::string("bad result.json: ") + e.what());
  }
  return r;
}

namespace {

using training::Clock;
using training::ProgressPrinter;
using training::RowFile;
using training::State;

void write_atomic(const fs::path& path, const std::string& bytes) {
  write_file_atomic(path.string(), bytes);
}

std::string read_file(const fs::path& path) {
  return lfgen::read_file(path.string());
}

// A file of the run (config.json, result.json), read as users' JSON is (base/json_parse.h).
Json parse_json_file(const fs::path& path) {
  const std::string text = read_file(path);
  try {
    return parse_json(text, quote(path.string()));
  } catch (const Error& e) {
    throw Error(std::string(e.what()) + "; delete the run directory to start again");
  }
}

Json config_json(const Agent& agent, const std::vector<TrainTask>& tasks, const StopCriterion& stop,
                 long long budget, const RunOptions& run) {
  Json j = Json::object();
  j["agent"] = agent.config();
  j["stop"] = stop;
  j["budget"] = budget;
  j["seed"] = run.seed;
  j["checkpoint_every"] = run.checkpoint_every;
  Json ts = Json::array();
  for (const auto& t : tasks) {
    Json e = t.record.is_object() ? t.record : Json::object();
    e["budget"] = t.budget;
    e["until_total_steps"] = t.until_total_steps;
    e["stop_at_threshold"] = t.stop_at_threshold;
    if (t.mix) e["teacher"] = training::mix_record(*t.mix);  // absent without: as it always was
    ts.push_back(std::move(e));
  }
  j["tasks"] = std::move(ts);
  j["eval"] =
      Json{{"every", run.eval.every}, {"episodes", run.eval.episodes}, {"seed", run.eval.seed}};
  j["extra"] = run.extra;
  return j;
}

const char* kCurveHeader =
    "global_step,task,episode,start_step,release_step,env,return,length,success,wall_seconds,"
    "steps_per_second,policy_loss,value_loss,entropy,approx_kl\n";
const char* kEvalHeader =
    "task,task_step,global_step,success_rate,mean_return,mean_length,greedy_success_rate,"
    "greedy_mean_return,greedy_mean_length\n";

// A batch of task t's training envs; with a teacher (`mix`), of its slot envs.
std::unique_ptr<env::VecEnv> make_batch(const TrainTask& t, const Agent& agent, std::uint64_t seed,
                                        training::TeacherRun* mix) {
  std::vector<std::unique_ptr<env::Env>> envs;
  envs.reserve(agent.num_envs());
  // Training envs only get the agent's exploration aid (Algorithm::prepare_training_env: HER's
  // held starts); evaluations make
  // their own envs from t.make_env and see the task as defined.
  const auto ready = [&agent](const TrainTask& task, env::Env& e) {
    const Algorithm& algorithm = agent.config().algorithm();
    if (algorithm.prepare_training_env != nullptr) {
      algorithm.prepare_training_env(agent.config(), e, task.env);
    }
  };
  if (mix != nullptr) mix->begin_batch();
  for (int i = 0; i < agent.num_envs(); ++i) {
    if (mix != nullptr) {
      envs.push_back(mix->make_slot(ready));
    } else {
      envs.push_back(t.make_env());
      ready(t, *envs.back());
    }
  }
  auto batch = std::make_unique<env::VecEnv>(std::move(envs), seed);
  if (!(batch->observation_space() == agent.observation_space()) ||
      !(batch->action_space() == agent.action_space())) {
    throw Error("env '" + t.env + "' for task '" + t.name + "' has spaces " +
                batch->observation_space().describe() + " / " + batch->action_space().describe() +
                ", the agent's are " + agent.observation_space().describe() + " / " +
                agent.action_space().describe() +
                ": a policy carries only between tasks of one fidelity");
  }
  return batch;
}

}  // namespace

TrainTask train_task(env::EnvRequest request, long long budget) {
  TrainTask t;
  t.env = request.env;
  t.name = request.task.describe();
  t.record = request.to_json();
  t.budget = budget;
  t.make_env = [r = std::move(request)] { return r.make(); };
  return t;
}

namespace {

// One call of train(): the run directory, the task loop, the segments of a task, the release of
// episodes to the stop criterion, evaluation and checkpoints, each a method over the shared
// state (State st_ is what a checkpoint holds besides the agent).
class Training {
 public:
  Training(Agent& agent, const std::vector<TrainTask>& tasks, const StopCriterion& stop,
           long long budget, const RunOptions& run)
      : agent_(agent),
        tasks_(tasks),
        stop_(stop),
        budget_(budget),
        run_(run),
        ntasks_(static_cast<int>(tasks.size())),
        has_dir_(!run.dir.empty()),
        dir_(run.dir),
        ckpt_path_(dir_ / "checkpoint.bin"),
        result_path_(dir_ / "result.json"),
        tracker_(stop),
        progress_(run.progress, run.log_every_seconds) {}

  TrainResult run() {
    if (has_dir_) {
      if (auto finished = open_run_dir()) return *finished;
    }
    session_start_ = Clock::now();
    session_start_steps_ = st_.total_steps;
    while (st_.task < ntasks_) {
      if (paused() || !train_task(tasks_[st_.task])) return cut_result();
    }
    return final_result();
  }

 private:
  // Whether the run directory holds a finished run: what the read-back below returns without
  // writing (a config.json to compare, the result, the final checkpoint when it is needed).
  bool finished_on_disk(const fs::path& config_path) const {
    return fs::exists(config_path) && fs::exists(result_path_) &&
           (fs::exists(ckpt_path_) || !run_.needs_final_agent);
  }

  // Creates or checks the run directory and resumes from its checkpoint; the stored result
  // when the run had finished.
  std::optional<TrainResult> open_run_dir() {
    std::error_code ec;
    fs::create_directories(dir_, ec);
    if (ec) throw Error("cannot create run directory '" + run_.dir + "': " + ec.message());
    check_run_folder(run_.dir, RunKind::kTraining);  // not another command's folder
    const Json config = config_json(agent_, tasks_, stop_, budget_, run_);
    const fs::path config_path = dir_ / "config.json";
    // Held until train() returns: one writer per run. A finished run is only read back, so it
    // takes no lock (which needs a writable folder): it reads back from a read-only disk too.
    if (!finished_on_disk(config_path)) lock_ = FolderLock(run_.dir);
    if (fs::exists(config_path)) {
      if (const Json old = parse_json_file(config_path); old != config) {
        // A larger budget is not a continuation: PPO's learning-rate decay, the evaluations'
        // schedule and a task's end all follow the budget, so the run would not be the one a
        // run with that budget from the start makes.
        const bool budget =
            old.is_object() && old.contains("budget") && old.at("budget") != config.at("budget");
        throw Error("run directory '" + run_.dir + "' holds a run made with another config (" +
                    describe_differences(old, config) + "): choose another --out or delete that " +
                    "directory" +
                    (budget ? "; a run is not continued with a larger budget, which would "
                              "change its learning-rate schedule and evaluations"
                            : ""));
      }
    } else {
      write_atomic(config_path, config.dump(2) + "\n");
    }
    if (fs::exists(ckpt_path_)) {
      const CheckpointParts parts = decode_checkpoint(read_file(ckpt_path_), ckpt_path_.string());
      try {
        st_ = State::from_json(parts.state);
      } catch (const nlohmann::json::exception& e) {
        throw Error("'" + ckpt_path_.string() + "' is damaged: " + e.what());
      }
      if (st_.task < 0 || st_.task > ntasks_ || st_.task_steps < 0 || st_.total_steps < 0) {
        throw Error("'" + ckpt_path_.string() + "' is damaged: its counters are out of range");
      }
      agent_.load_state(parts.agent);
      // What a run paused here reports of its task before training any further (cut_result).
      if (!st_.criterion.is_null()) tracker_.load_json(st_.criterion);
    }
    if (fs::exists(result_path_) && (fs::exists(ckpt_path_) || !run_.needs_final_agent)) {
      try {
        return TrainResult::from_json(parse_json_file(result_path_));  // finished: nothing to do
      } catch (const Error& e) {
        throw Error("'" + result_path_.string() + "' is damaged (" + e.what() + "): " +
                    (fs::exists(ckpt_path_)
                         ? "delete it and run again to write it from the final checkpoint"
                         : "the run has no checkpoint to write it from: delete the run "
                           "directory to run it again"));
      }
    }
    curve_.open(dir_ / "curve.csv", kCurveHeader, &st_.curve_bytes);
    if (writes_evals()) evals_.open(dir_ / "eval.csv", kEvalHeader, &st_.eval_bytes);
    return std::nullopt;
  }

  // Trains the current task to its end (criterion or budget) and records it; false when the
  // run was cut (RunOptions::stop_after_updates).
  bool train_task(const TrainTask& tt) {
    eval_ = task_eval(st_.task);
    evaluated_ = eval_.every > 0;
    if (tt.mix) mix_ = std::make_unique<training::TeacherRun>(tt, run_.seed, st_.teacher);
    if (!st_.started) {
      st_.reset_task();
      st_.task_budget = tt.until_total_steps > 0
                            ? std::max<long long>(tt.until_total_steps - st_.total_steps, 1)
                            : (tt.budget > 0 ? tt.budget : budget_);
      agent_.begin_task(st_.task_budget);
      st_.started = true;
    }
    tracker_ = CriterionTracker(stop_);
    if (!st_.criterion.is_null()) tracker_.load_json(st_.criterion);
    if (evaluated_ && st_.last_eval < 0) {
      evaluate(tt);  // the policy the task starts from (jumpstart)
      st_.next_eval = eval_.every;
    }
    over_ = st_.reached && tt.stop_at_threshold;
    while (!over_ && st_.task_steps < st_.task_budget) {
      if (!train_segment(tt)) return false;
    }
    if (evaluated_ && st_.last_eval != st_.task_steps) evaluate(tt);  // the final policy
    finish_task(tt);
    return true;
  }

  // One segment: a fresh batch of envs, stepped until the task ends or, at an update, the
  // segment is long enough; then its episodes are released and a checkpoint is taken. False
  // when the run was cut.
  bool train_segment(const TrainTask& tt) {
    const std::uint64_t seed =
        derive_seed(derive_seed(run_.seed, static_cast<std::uint64_t>(st_.task)),
                    static_cast<std::uint64_t>(st_.segment));
    auto envs = make_batch(tt, agent_, seed, mix_.get());
    const int n = envs->num_envs();
    long long segment_steps = 0;
    EpisodeOrder order;
    order.begin_batch(n, st_.task_steps);
    FinishedEpisode ep;
    double sps = 0.0;
    while (true) {
      const bool updated = agent_.step(*envs);
      st_.task_steps += n;
      st_.total_steps += n;
      segment_steps += n;
      if (updated && !agent_.last_update().finite) throw_diverged();
      sps = session_sps();
      for (const auto& f : envs->finished()) {
        order.finish(f.env_index, st_.task_steps, f.success, f.episode_return, f.length,
                     mix_ ? mix_->ended_task(f.env_index) : 0);
      }
      while (!over_ && order.pop_released(&ep)) over_ = release(ep, tt, sps);
      progress_.tick(st_, ntasks_, st_.task_budget, sps, tracker_.success_rate(), false);
      if (evaluated_ && st_.task_steps >= st_.next_eval) {
        evaluate(tt);
        while (st_.next_eval <= st_.task_steps) st_.next_eval += eval_.every;
      }
      if (updated) {
        ++updates_this_call_;
        kill_point("train_update");
        if (run_.stop_after_updates > 0 && updates_this_call_ >= run_.stop_after_updates) {
          return false;
        }
      }
      if (over_ || st_.task_steps >= st_.task_budget) break;
      // A pause ends its segment at the first update past it, not at the next multiple of
      // checkpoint_every: each segment end drops the running episodes (longer ones, more often
      // failures), so a run cut into short segments would meet its criterion sooner.
      if (updated && (segment_steps >= run_.checkpoint_every || paused())) break;
    }
    // The batch goes: its running episodes are dropped, its finished ones all released.
    while (!over_ && order.pop_any(&ep)) over_ = release(ep, tt, sps);
    if (mix_) mix_->drop_running();
    agent_.end_segment();
    ++st_.segment;
    if (!over_ && st_.task_steps < st_.task_budget) {
      checkpoint();
      if (paused()) return false;
    }
    return true;
  }

  // The criterion sees an episode: a curve.csv row, the tracker, maybe the threshold. True:
  // the task is over.
  bool release(const FinishedEpisode& ep, const TrainTask& tt, double sps) {
    if (mix_ && ep.task != mix_->target()) return false;  // the teacher's other tasks
    ++st_.task_episodes;
    const long long task_start = st_.total_steps - st_.task_steps;
    EpisodeRecord rec;
    rec.global_step = task_start + ep.end_step;
    rec.start_step = task_start + ep.start_step;
    rec.release_step = st_.total_steps;
    rec.env = ep.env;
    rec.task = st_.task;
    rec.episode = st_.task_episodes;
    rec.episode_return = ep.episode_return;
    rec.length = ep.length;
    rec.success = ep.success;
    rec.wall_seconds = wall();
    rec.steps_per_second = sps;
    rec.update = agent_.last_update();
    if (has_dir_) {
      row_ = fmt::format("{},{},{},{},{},{},{},{},{},{:.3f},{:.0f},{},{},{},{}\n", rec.global_step,
                         rec.task, rec.episode, rec.start_step, rec.release_step, rec.env,
                         rec.episode_return, rec.length, rec.success ? 1 : 0, rec.wall_seconds,
                         rec.steps_per_second, rec.update.policy_loss, rec.update.value_loss,
                         rec.update.entropy, rec.update.approx_kl);
      curve_.write(row_);
    }
    if (run_.on_episode) run_.on_episode(rec);
    const bool holds = tracker_.add(ep.success, ep.episode_return);
    if (holds && !stop_.on_evaluation() && !st_.reached) st_.reached = st_.task_steps;
    return st_.reached && tt.stop_at_threshold;
  }

  // The evaluations of task `index`: the criterion's on every task when it reads evaluations,
  // else RunOptions::eval on the last task only (every = 0: none).
  EvalOptions task_eval(int index) const {
    if (stop_.on_evaluation()) {
      EvalOptions e = run_.eval;
      e.every = stop_.eval_every;
      e.episodes = stop_.eval_episodes;
      return e;
    }
    return index + 1 == ntasks_ ? run_.eval : EvalOptions{0, run_.eval.episodes, run_.eval.seed};
  }
  bool writes_evals() const { return run_.eval.every > 0 || stop_.on_evaluation(); }

  // Evaluates the policy on the current task and writes its eval.csv row; with the evaluation
  // criterion, the criterion may hold here (and the task then ends, if it stops there).
  void evaluate(const TrainTask& tt) {
    const EvalResult r = evaluate_policy(agent_, tt.make_env, eval_);
    st_.last_eval = st_.task_steps;
    if (stop_.on_evaluation()) {
      st_.eval_success = stop_.eval_policy == EvalPolicy::kGreedy ? r.greedy.success_rate
                                                                  : r.stochastic.success_rate;
      if (!st_.reached &&
          stop_.holds_for_evaluation(r.stochastic.success_rate, r.greedy.success_rate)) {
        st_.reached = st_.task_steps;
      }
      over_ = over_ || (st_.reached && tt.stop_at_threshold);
    }
    evals_.write(fmt::format("{},{},{},{},{},{},{},{},{}\n", st_.task, st_.task_steps,
                             st_.total_steps, r.stochastic.success_rate, r.stochastic.mean_return,
                             r.stochastic.mean_length, r.greedy.success_rate, r.greedy.mean_return,
                             r.greedy.mean_length));
    // On disk at once: an evaluation costs episodes, and a run killed before its next
    // checkpoint should still show what it measured (a resume cuts back to the checkpoint's).
    evals_.flush();
  }

  // After the last task (st_.task == ntasks_) the run is finished: its checkpoint keeps the
  // agent's final state, without what only going on with the same task would read.
  void checkpoint() {
    if (!has_dir_) return;
    st_.curve_bytes = curve_.flush();
    if (writes_evals()) st_.eval_bytes = evals_.flush();
    State saved = st_;
    saved.wall_before = wall();
    saved.criterion = tracker_.to_json();
    if (mix_) {
      saved.teacher = mix_->teacher().to_json();
      write_atomic(dir_ / "teacher.json", mix_->report().dump(2) + "\n");
    }
    const bool finished = st_.task == ntasks_;
    write_atomic(ckpt_path_,
                 encode_checkpoint(saved.to_json().dump(),
                                   finished ? agent_.save_final_state() : agent_.save_state()));
  }

  // Records the task's result and moves on to the next one.
  void finish_task(const TrainTask& tt) {
    TaskResult tr;
    tr.task = tt.name;
    tr.steps = st_.task_steps;
    tr.episodes = st_.task_episodes;
    tr.steps_to_threshold = st_.reached;
    tr.final_success_rate = stop_.on_evaluation() ? st_.eval_success : tracker_.success_rate();
    progress_.message(fmt::format("task {}/{} ({}): {} after {} steps, {} episodes, success {:.2f}",
                                  st_.task + 1, ntasks_, tr.task,
                                  st_.reached
                                      ? fmt::format("threshold reached at {} steps", *st_.reached)
                                      : std::string("threshold not reached"),
                                  tr.steps, tr.episodes, tr.final_success_rate));
    st_.done.push_back(tr);
    ++st_.task;
    st_.started = false;
    st_.reset_task();
    tracker_ = CriterionTracker(stop_);
    checkpoint();
  }

  [[noreturn]] void throw_diverged() const {
    throw Error(
        fmt::format("training diverged: a NaN or infinity in a loss or a parameter at update {} "
                    "(task {}, step {}){}; try a lower learning rate or reward scale",
                    agent_.last_update().update, st_.task + 1, st_.task_steps,
                    has_dir_ ? "; the last good checkpoint stays in " + ckpt_path_.string() : ""));
  }

  // RunOptions::pause_at_total_steps reached (only a run with a directory can go on later).
  bool paused() const {
    return has_dir_ && run_.pause_at_total_steps > 0 &&
           st_.total_steps >= run_.pause_at_total_steps;
  }

  TrainResult cut_result() const {
    TrainResult cut;
    if (st_.task < ntasks_ && st_.started) {
      cut.current.task = tasks_[st_.task].name;
      cut.current.steps = st_.task_steps;
      cut.current.episodes = st_.task_episodes;
      cut.current.steps_to_threshold = st_.reached;
      cut.current.final_success_rate =
          stop_.on_evaluation() ? st_.eval_success : tracker_.success_rate();
    }
    cut.tasks = st_.done;
    cut.total_steps = st_.total_steps;
    cut.wall_seconds = wall();
    cut.finished = false;
    return cut;
  }

  TrainResult final_result() const {
    TrainResult result;
    result.tasks = st_.done;
    result.total_steps = st_.total_steps;
    if (result.tasks.back().steps_to_threshold) {
      long long before = 0;
      for (std::size_t i = 0; i + 1 < result.tasks.size(); ++i) before += result.tasks[i].steps;
      result.total_steps_to_threshold = before + *result.tasks.back().steps_to_threshold;
    }
    result.final_success_rate = result.tasks.back().final_success_rate;
    result.wall_seconds = wall();
    result.finished = true;
    if (has_dir_) write_atomic(result_path_, result.to_json().dump(2) + "\n");
    return result;
  }

  double wall() const {
    return st_.wall_before + std::chrono::duration<double>(Clock::now() - session_start_).count();
  }
  double session_sps() const {
    const double s = std::chrono::duration<double>(Clock::now() - session_start_).count();
    return s > 0 ? static_cast<double>(st_.total_steps - session_start_steps_) / s : 0.0;
  }

  Agent& agent_;
  const std::vector<TrainTask>& tasks_;
  const StopCriterion& stop_;
  const long long budget_;
  const RunOptions& run_;
  const int ntasks_;
  const bool has_dir_;
  const fs::path dir_, ckpt_path_, result_path_;
  FolderLock lock_;  // declared before the files, so released after they are closed
  State st_;
  RowFile curve_, evals_;
  CriterionTracker tracker_;
  ProgressPrinter progress_;
  Clock::time_point session_start_ = Clock::now();
  long long session_start_steps_ = 0;
  long long updates_this_call_ = 0;
  EvalOptions eval_;        // the current task's evaluations
  bool evaluated_ = false;  // the current task is evaluated (eval_.every > 0)
  bool over_ = false;       // the current task's criterion held and it stops there
  std::string row_;         // curve.csv row buffer, reused
  std::unique_ptr<training::TeacherRun> mix_;  // the current task's teacher, if it has one
};

}  // namespace

TrainResult train(Agent& agent, const std::vector<TrainTask>& tasks, const StopCriterion& stop,
                  long long budget, const RunOptions& run) {
  if (tasks.empty()) throw Error("train: no tasks to train on");
  for (const auto& t : tasks) {
    LFGEN_CHECK(t.make_env);
    if (t.mix && &t != &tasks.back()) throw Error("train: only the last task may have a teacher");
  }
  if (budget <= 0) throw Error("train: the step budget must be positive");
  if (run.checkpoint_every <= 0) throw Error("train: checkpoint_every must be positive");
  if (run.eval.every < 0 || (run.eval.every > 0 && run.eval.episodes < 1)) {
    throw Error("train: evaluation needs every >= 0 steps and at least one episode");
  }
  if (stop.on_evaluation() && stop.eval_every < 1) {
    throw Error("train: the evaluation criterion needs stop.eval_every >= 1 step");
  }
  if (stop.on_evaluation() && stop.eval_episodes < 1) {
    throw Error("train: the evaluation criterion needs stop.eval_episodes >= 1");
  }
  if (stop.on_evaluation() && run.eval.every > 0 &&
      (run.eval.every != stop.eval_every || run.eval.episodes != stop.eval_episodes)) {
    // One schedule per run: the target's evaluations are the criterion's.
    throw Error(fmt::format(
        "train: the stop criterion evaluates every {} steps on {} episodes (stop.eval_every, "
        "stop.eval_episodes) but the run's evaluation asks every {} on {}: leave the run's "
        "evaluation out (--eval-every) or make the two the same",
        stop.eval_every, stop.eval_episodes, run.eval.every, run.eval.episodes));
  }
  configure_runtime(agent.config().threads);
  return Training(agent, tasks, stop, budget, run).run();
}

}  // namespace lfgen::rl
