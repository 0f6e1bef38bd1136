#include "experiment/race.h"

#include <algorithm>
#include <filesystem>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/files.h"
#include "base/json_parse.h"
#include "base/quote.h"

namespace lfgen::experiment {

Json RaceStanding::to_json() const {
  return Json{{"candidate", candidate},
              {"steps", steps},
              {"tasks_done", tasks_done},
              {"on_target", on_target},
              {"ended", ended},
              {"success", success},
              {"reached", reached ? Json(*reached) : Json(nullptr)}};
}

RaceStanding RaceStanding::from_json(const Json& j) {
  RaceStanding s;
  s.candidate = j.at("candidate").get<int>();
  s.steps = j.at("steps").get<long long>();
  s.tasks_done = j.at("tasks_done").get<int>();
  s.on_target = j.at("on_target").get<bool>();
  s.ended = j.at("ended").get<bool>();
  s.success = j.at("success").get<double>();
  if (!j.at("reached").is_null()) s.reached = j.at("reached").get<long long>();
  return s;
}

RaceStanding standing_of(int candidate, int tasks, const rl::TrainResult& r) {
  RaceStanding s;
  s.candidate = candidate;
  s.steps = r.total_steps;
  s.tasks_done = static_cast<int>(r.tasks.size());
  s.ended = r.finished;
  s.on_target = s.tasks_done >= tasks - 1;
  if (r.finished) {
    s.success = r.final_success_rate;
    s.reached = r.total_steps_to_threshold;
    return s;
  }
  s.success = r.current.final_success_rate;
  if (s.on_target && r.current.steps_to_threshold) {
    long long before = 0;
    for (const auto& t : r.tasks) before += t.steps;
    s.reached = before + *r.current.steps_to_threshold;
  }
  return s;
}

bool race_ahead(const RaceStanding& a, const RaceStanding& b) {
  if (a.reached.has_value() != b.reached.has_value()) return a.reached.has_value();
  if (a.reached && *a.reached != *b.reached) return *a.reached < *b.reached;
  if (a.on_target != b.on_target) return a.on_target;
  if (!a.on_target && a.tasks_done != b.tasks_done) return a.tasks_done > b.tasks_done;
  if (a.success != b.success) return a.success > b.success;
  return a.candidate < b.candidate;
}

namespace {

// The rungs already run, read back from the state file (empty when there is none).
std::vector<Json> read_rungs(const std::string& path, const Json& identity) {
  if (path.empty() || !std::filesystem::exists(path)) return {};
  const Json j = parse_json(read_file(path), quote(path));
  try {
    if (j.at("race") != identity) {
      throw Error(fmt::format("{} holds another race ({}): delete it to run this one", quote(path),
                              j.at("race").dump()));
    }
    return j.at("rungs").get<std::vector<Json>>();
  } catch (const nlohmann::json::exception& e) {
    throw Error(
        fmt::format("{} is damaged ({}): delete it to run the race again", quote(path), e.what()));
  }
}

}  // namespace

RaceResult run_race(const std::vector<int>& tasks, const RaceTrainer& train,
                    const RaceConfig& config, const std::string& state_path) {
  if (tasks.empty()) throw Error("a race needs at least one candidate");
  if (config.eta < 2 || config.rung_steps < 1) {
    throw Error("a race needs eta >= 2 and rung_steps >= 1");
  }
  const int n = static_cast<int>(tasks.size());
  const Json identity = Json{{"config", config.to_json()}, {"tasks", tasks}};
  const std::vector<Json> stored = read_rungs(state_path, identity);
  RaceResult out;
  out.charged.assign(n, 0);
  std::vector<int> alive(n);
  for (int k = 0; k < n; ++k) alive[k] = k;
  Json rungs = Json::array();
  std::optional<int> winner;
  long long budget = config.rung_steps;
  for (std::size_t rung = 0; !winner; ++rung, budget *= config.eta) {
    std::vector<RaceStanding> standings;
    if (rung < stored.size()) {
      for (const auto& s : stored[rung].at("standings")) {
        standings.push_back(RaceStanding::from_json(s));
      }
    } else {
      for (int k : alive) standings.push_back(standing_of(k, tasks[k], train(k, budget)));
    }
    std::sort(standings.begin(), standings.end(), race_ahead);
    const RaceStanding& best = standings.front();
    std::vector<int> kept;
    if (best.reached) {
      // The race ends: the others of this rung are charged as in a lockstep race.
      winner = best.candidate;
      for (const auto& s : standings) {
        if (s.candidate != best.candidate)
          out.charged[s.candidate] = std::min(s.steps, *best.reached);
      }
    } else {
      // Keep the best ceil(n / eta) that can still progress (the best one always).
      const auto keep = static_cast<std::size_t>(
          (standings.size() + static_cast<std::size_t>(config.eta) - 1) / config.eta);
      for (const auto& s : standings) {
        if (kept.empty() || (kept.size() < keep && !s.ended)) {
          kept.push_back(s.candidate);
        } else {
          out.charged[s.candidate] = s.steps;
        }
      }
      if (kept.size() == 1 || standings.front().ended) winner = kept.front();
    }
    Json jr = Json{{"budget", budget}, {"standings", Json::array()}, {"kept", kept}};
    for (const auto& s : standings) jr["standings"].push_back(s.to_json());
    rungs.push_back(jr);
    alive = kept;
    if (!state_path.empty() && rung >= stored.size()) {
      write_file_atomic(state_path, Json{{"race", identity}, {"rungs", rungs}}.dump(2) + "\n");
    }
  }
  out.winner = *winner;
  out.charged[out.winner] = 0;
  out.winner_result = train(out.winner, 0);  // the winner's run to its end
  for (long long c : out.charged) out.overhead += c;
  out.record = Json{{"race", identity},
                    {"rungs", rungs},
                    {"winner", out.winner},
                    {"charged", out.charged},
                    {"overhead", out.overhead}};
  if (!state_path.empty()) write_file_if_changed(state_path, out.record.dump(2) + "\n");
  return out;
}

}  // namespace lfgen::experiment
