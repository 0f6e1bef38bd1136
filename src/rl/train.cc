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
#include "base/random.h"
#include "env/vec_env.h"
#include "rl/checkpoint.h"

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

using Clock = std::chrono::steady_clock;

void write_atomic(const fs::path& path, const std::string& bytes) {
  write_file_atomic(path.string(), bytes);
}

std::string read_file(const fs::path& path) {
  return lfgen::read_file(path.string());
}

Json parse_json_file(const fs::path& path) {
  try {
    return Json::parse(read_file(path));
  } catch (const nlohmann::json::exception& e) {
    throw Error("'" + path.string() + "' is not valid JSON (" + e.what() +
                "); delete the run directory to start again");
  }
}

// The trainer's counters: everything besides the agent that a resumed run needs.
struct State {
  int task = 0;          // the task being trained (== tasks.size() when done)
  bool started = false;  // begin_task() was called for `task`
  long long task_steps = 0;
  long long task_episodes = 0;
  long long released = 0;  // episodes the stop criterion has seen (see the loop)
  long long segment = 0;   // segments of `task` completed
  long long total_steps = 0;
  double wall_before = 0.0;              // wall seconds of earlier sessions
  std::vector<unsigned char> successes;  // the task's recent episodes
  std::vector<double> returns;
  std::vector<TaskResult> done;  // finished tasks
  std::uintmax_t curve_bytes = 0;

  // Clears the counters of the task being trained (at its start and after it ends).
  void reset_task() {
    task_steps = 0;
    task_episodes = 0;
    released = 0;
    segment = 0;
    successes.clear();
    returns.clear();
  }

  Json to_json(int history) const {
    Json j = Json::object();
    j["task"] = task;
    j["started"] = started;
    j["task_steps"] = task_steps;
    j["task_episodes"] = task_episodes;
    j["released"] = released;
    j["segment"] = segment;
    j["total_steps"] = total_steps;
    j["wall_before"] = wall_before;
    const auto n = static_cast<long long>(successes.size());
    const long long from = std::max<long long>(0, n - history);
    j["successes"] = std::vector<int>(successes.begin() + from, successes.end());
    j["returns"] = std::vector<double>(returns.begin() + from, returns.end());
    TrainResult r;
    r.tasks = done;
    j["done"] = r.to_json()["tasks"];
    j["curve_bytes"] = curve_bytes;
    return j;
  }

  static State from_json(const Json& j) {
    State s;
    s.task = j.at("task").get<int>();
    s.started = j.at("started").get<bool>();
    s.task_steps = j.at("task_steps").get<long long>();
    s.task_episodes = j.at("task_episodes").get<long long>();
    s.released = j.at("released").get<long long>();
    s.segment = j.at("segment").get<long long>();
    s.total_steps = j.at("total_steps").get<long long>();
    s.wall_before = j.at("wall_before").get<double>();
    for (int v : j.at("successes")) s.successes.push_back(static_cast<unsigned char>(v));
    s.returns = j.at("returns").get<std::vector<double>>();
    Json r = Json::object();
    r["tasks"] = j.at("done");
    r["total_steps"] = 0;
    r["total_steps_to_threshold"] = nullptr;
    r["final_success_rate"] = 0.0;
    r["wall_seconds"] = 0.0;
    r["finished"] = false;
    s.done = TrainResult::from_json(r).tasks;
    s.curve_bytes = j.at("curve_bytes").get<std::uintmax_t>();
    return s;
  }
};

double success_rate(const std::vector<unsigned char>& s, int window) {
  const auto n = static_cast<long long>(s.size());
  const long long m = std::min<long long>(window, n);
  if (m == 0) return 0.0;
  long long wins = 0;
  for (long long i = n - m; i < n; ++i) wins += s[i];
  return static_cast<double>(wins) / static_cast<double>(m);
}

std::string human_count(double v) {
  if (v >= 1e9) return fmt::format("{:.2f}G", v / 1e9);
  if (v >= 1e6) return fmt::format("{:.2f}M", v / 1e6);
  if (v >= 1e3) return fmt::format("{:.1f}k", v / 1e3);
  return fmt::format("{:.0f}", v);
}

std::string human_time(double s) {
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
    Json e = Json::object();
    e["env"] = t.env_name;
    e["task"] = t.task;
    Json opts = Json::object();
    for (const auto& [k, v] : t.options.values) opts[k] = v;
    e["options"] = std::move(opts);
    e["layout"] = t.options.layout;
    e["budget"] = t.budget;
    ts.push_back(std::move(e));
  }
  j["tasks"] = std::move(ts);
  j["extra"] = run.extra;
  return j;
}

const char* kCurveHeader =
    "global_step,task,episode,return,length,success,wall_seconds,steps_per_second,policy_loss,"
    "value_loss,entropy,approx_kl\n";

std::unique_ptr<env::VecEnv> make_batch(const TrainTask& t, const Agent& agent,
                                        std::uint64_t seed) {
  std::vector<std::unique_ptr<env::Env>> envs;
  envs.reserve(agent.num_envs());
  for (int i = 0; i < agent.num_envs(); ++i) {
    envs.push_back(env::make_env(t.env_name, t.task, t.options));
  }
  auto batch = std::make_unique<env::VecEnv>(std::move(envs), seed);
  if (!(batch->observation_space() == agent.observation_space()) ||
      !(batch->action_space() == agent.action_space())) {
    throw Error("env '" + t.env_name + "' for task '" + t.task.describe() + "' has spaces " +
                batch->observation_space().describe() + " / " + batch->action_space().describe() +
                ", the agent's are " + agent.observation_space().describe() + " / " +
                agent.action_space().describe() +
                ": a policy carries only between tasks of one fidelity");
  }
  return batch;
}

}  // namespace

TrainResult train(Agent& agent, const std::vector<TrainTask>& tasks, const StopCriterion& stop,
                  long long budget, const RunOptions& run) {
  if (tasks.empty()) throw Error("train: no tasks to train on");
  if (budget <= 0) throw Error("train: the step budget must be positive");
  if (run.checkpoint_every <= 0) throw Error("train: checkpoint_every must be positive");
  configure_runtime(agent.config().threads);
  const int history = std::max(stop.history(), 1);
  const auto ntasks = static_cast<int>(tasks.size());
  const bool has_dir = !run.dir.empty();
  const fs::path dir(run.dir);
  const fs::path ckpt_path = dir / "checkpoint.bin";
  const fs::path curve_path = dir / "curve.csv";
  const fs::path result_path = dir / "result.json";

  State st;
  std::ofstream curve;
  if (has_dir) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw Error("cannot create run directory '" + run.dir + "': " + ec.message());
    const Json config = config_json(agent, tasks, stop, budget, run);
    const fs::path config_path = dir / "config.json";
    if (fs::exists(config_path)) {
      if (parse_json_file(config_path) != config) {
        throw Error("run directory '" + run.dir +
                    "' holds a run made with another config (see its config.json): choose "
                    "another --out or delete that directory");
      }
    } else {
      write_atomic(config_path, config.dump(2) + "\n");
    }
    if (fs::exists(ckpt_path)) {
      const CheckpointParts parts = decode_checkpoint(read_file(ckpt_path), ckpt_path.string());
      try {
        st = State::from_json(parts.state);
      } catch (const nlohmann::json::exception& e) {
        throw Error("'" + ckpt_path.string() + "' is damaged: " + e.what());
      }
      if (st.task < 0 || st.task > ntasks || st.task_steps < 0 || st.total_steps < 0) {
        throw Error("'" + ckpt_path.string() + "' is damaged: its counters are out of range");
      }
      agent.load_state(parts.agent);
    }
    if (fs::exists(result_path) && fs::exists(ckpt_path)) {
      return TrainResult::from_json(parse_json_file(result_path));  // finished: nothing to do
    }
    if (fs::exists(curve_path) && st.curve_bytes > 0) {
      fs::resize_file(curve_path, st.curve_bytes);
      curve.open(curve_path, std::ios::app | std::ios::binary);
    } else {
      curve.open(curve_path, std::ios::trunc | std::ios::binary);
      curve << kCurveHeader;
      curve.flush();
      st.curve_bytes = fs::file_size(curve_path);
    }
    if (!curve) throw Error("cannot write '" + curve_path.string() + "'");
  }

  const auto session_start = Clock::now();
  const long long session_start_steps = st.total_steps;
  auto wall = [&] {
    return st.wall_before + std::chrono::duration<double>(Clock::now() - session_start).count();
  };
  auto session_sps = [&] {
    const double s = std::chrono::duration<double>(Clock::now() - session_start).count();
    return s > 0 ? static_cast<double>(st.total_steps - session_start_steps) / s : 0.0;
  };

  auto checkpoint = [&] {
    if (!has_dir) return;
    curve.flush();
    if (!curve) throw Error("cannot write '" + curve_path.string() + "': is the disk full?");
    st.curve_bytes = fs::file_size(curve_path);
    State saved = st;
    saved.wall_before = wall();
    write_atomic(ckpt_path, encode_checkpoint(saved.to_json(history).dump(), agent.save_state()));
  };

  ProgressPrinter progress(run.progress, run.log_every_seconds);
  long long updates_this_call = 0;
  std::string row;

  while (st.task < ntasks) {
    const TrainTask& tt = tasks[st.task];
    const long long task_budget = tt.budget > 0 ? tt.budget : budget;
    if (!st.started) {
      agent.begin_task(task_budget);
      st.started = true;
      st.reset_task();
    }
    std::optional<long long> reached;
    while (!reached && st.task_steps < task_budget) {
      const std::uint64_t seed =
          derive_seed(derive_seed(run.seed, static_cast<std::uint64_t>(st.task)),
                      static_cast<std::uint64_t>(st.segment));
      auto envs = make_batch(tt, agent, seed);
      const int n = envs->num_envs();
      long long segment_steps = 0;
      // The criterion sees episodes in the order they started, and an episode only once every
      // episode that started before it has ended: in order of ending, a batch's first episodes
      // are its short ones (successes, in a goal task), which would fake an early threshold.
      long long batch_step = 0;
      std::vector<long long> started(n, 0);  // batch step at which env i's episode began
      std::map<std::pair<long long, int>, std::pair<bool, double>> pending;
      while (true) {
        const bool updated = agent.step(*envs);
        ++batch_step;
        st.task_steps += n;
        st.total_steps += n;
        segment_steps += n;
        if (updated && !agent.last_update().finite) {
          throw Error(fmt::format(
              "training diverged: a NaN or infinity in a loss or a parameter at update {} "
              "(task {}, step {}){}; try a lower learning rate or reward scale",
              agent.last_update().update, st.task + 1, st.task_steps,
              has_dir ? "; the last good checkpoint stays in " + ckpt_path.string() : ""));
        }
        const double sps = session_sps();
        for (const auto& ep : envs->finished()) {
          ++st.task_episodes;
          pending[{started[ep.env_index], ep.env_index}] = {ep.success, ep.episode_return};
          started[ep.env_index] = batch_step;
          EpisodeRecord rec;
          rec.global_step = st.total_steps;
          rec.task = st.task;
          rec.episode = st.task_episodes;
          rec.episode_return = ep.episode_return;
          rec.length = ep.length;
          rec.success = ep.success;
          rec.wall_seconds = wall();
          rec.steps_per_second = sps;
          rec.update = agent.last_update();
          if (has_dir) {
            row = fmt::format("{},{},{},{},{},{},{:.3f},{:.0f},{},{},{},{}\n", rec.global_step,
                              rec.task, rec.episode, rec.episode_return, rec.length,
                              rec.success ? 1 : 0, rec.wall_seconds, rec.steps_per_second,
                              rec.update.policy_loss, rec.update.value_loss, rec.update.entropy,
                              rec.update.approx_kl);
            curve << row;
          }
          if (run.on_episode) run.on_episode(rec);
        }
        // Released: every episode that started before the earliest start still in flight
        // (episodes that started together go together, in env order).
        const long long oldest = *std::min_element(started.begin(), started.end());
        while (!reached && !pending.empty() && pending.begin()->first.first < oldest) {
          const auto [success, ret] = pending.begin()->second;
          pending.erase(pending.begin());
          ++st.released;
          st.successes.push_back(success ? 1 : 0);
          st.returns.push_back(ret);
          if (static_cast<int>(st.successes.size()) > 4 * history) {
            st.successes.erase(st.successes.begin(), st.successes.end() - history);
            st.returns.erase(st.returns.begin(), st.returns.end() - history);
          }
          if (!reached && stop.holds(st.released, st.successes, st.returns)) {
            reached = st.task_steps;
          }
        }
        progress.tick(st, ntasks, task_budget, sps, success_rate(st.successes, history), false);
        if (updated) {
          ++updates_this_call;
          if (run.stop_after_updates > 0 && updates_this_call >= run.stop_after_updates) {
            TrainResult cut;
            cut.tasks = st.done;
            cut.total_steps = st.total_steps;
            cut.wall_seconds = wall();
            cut.finished = false;
            return cut;
          }
        }
        if (reached || st.task_steps >= task_budget) break;
        if (updated && segment_steps >= run.checkpoint_every) break;
      }
      agent.end_segment();
      ++st.segment;
      if (!reached && st.task_steps < task_budget) checkpoint();
    }
    TaskResult tr;
    tr.task = tt.task.describe();
    tr.steps = st.task_steps;
    tr.episodes = st.task_episodes;
    tr.steps_to_threshold = reached;
    tr.final_success_rate = success_rate(st.successes, history);
    progress.message(fmt::format("task {}/{} ({}): {} after {} steps, {} episodes, success {:.2f}",
                                 st.task + 1, ntasks, tr.task,
                                 reached ? "threshold reached" : "budget spent", tr.steps,
                                 tr.episodes, tr.final_success_rate));
    st.done.push_back(tr);
    ++st.task;
    st.started = false;
    st.reset_task();
    checkpoint();
  }

  TrainResult result;
  result.tasks = st.done;
  result.total_steps = st.total_steps;
  if (result.tasks.back().steps_to_threshold) {
    long long before = 0;
    for (std::size_t i = 0; i + 1 < result.tasks.size(); ++i) before += result.tasks[i].steps;
    result.total_steps_to_threshold = before + *result.tasks.back().steps_to_threshold;
  }
  result.final_success_rate = result.tasks.back().final_success_rate;
  result.wall_seconds = wall();
  result.finished = true;
  if (has_dir) write_atomic(result_path, result.to_json().dump(2) + "\n");
  return result;
}

}  // namespace lfgen::rl
