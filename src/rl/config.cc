// Agent files and config.json's agent: the stop criterion's field table, and every registered
// algorithm's section read, written and checked through its own (rl/config_fields.h).
#include "rl/config.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/files.h"
#include "base/quote.h"
#include "base/yaml_reader.h"
#include "oomdp/spec.h"
#include "rl/config_fields.h"

namespace lfgen::rl {

AgentConfig::AgentConfig() {
  for (const Algorithm& a : algorithms()) sections_.push_back(a.settings->initial());
}

AgentConfig AgentConfig::defaults(const std::string& algo, oomdp::Fidelity fidelity) {
  AgentConfig c;
  c.algo = rl::algorithm(algo).name;
  const auto& all = algorithms();
  for (std::size_t i = 0; i < all.size(); ++i) c.sections_[i] = all[i].settings->defaults(fidelity);
  return c;
}

StopCriterion StopCriterion::defaults(oomdp::Fidelity fidelity) {
  StopCriterion s;
  if (fidelity == oomdp::Fidelity::kHigh) s.min_episodes = 40;
  return s;
}

int StopCriterion::history() const {
  int h = 0;
  for (int w : windows) h = std::max(h, w);
  return h;
}

bool StopCriterion::holds_for_evaluation(double stochastic_success, double greedy_success) const {
  return (eval_policy == EvalPolicy::kGreedy ? greedy_success : stochastic_success) > threshold;
}

bool StopCriterion::holds(long long episodes, const std::vector<unsigned char>& successes,
                          const std::vector<double>& returns) const {
  if (episodes < min_episodes || successes.empty()) return false;
  const auto n = static_cast<long long>(successes.size());
  for (int w : windows) {
    const long long m = std::min<long long>(w, n);
    long long wins = 0;
    for (long long i = n - m; i < n; ++i) wins += successes[i];
    if (!(static_cast<double>(wins) / static_cast<double>(m) > threshold)) return false;
  }
  if (min_mean_return) {
    const auto r = static_cast<long long>(returns.size());
    const long long m = std::min<long long>(history(), r);
    if (m == 0) return false;
    double sum = 0.0;
    for (long long i = r - m; i < r; ++i) sum += returns[i];
    if (sum / static_cast<double>(m) < *min_mean_return) return false;
  }
  return true;
}

namespace {

using fields::NoLimit;
using fields::NonNegative;
using fields::Positive;
using fields::yget;

// stop.windows: 1 to 16 windows, each of 1 to kMaxWindow episodes (found by argument lookup
// from fields::validate).
struct WindowList {};
void check(const std::vector<int>& windows, WindowList, const std::string& file,
           const std::string& key) {
  if (windows.empty()) throw Error(file + ": " + key + " must not be empty");
  for (int w : windows) fields::positive(w, file, key);
  fields::at_most(static_cast<long long>(windows.size()), 16, file, key + " (count)");
  for (int w : windows) fields::at_most(w, kMaxWindow, file, key);
}

// The stop criterion's field table (rl/config_fields.h).
struct StopTable {
  template <class F>
  static void fields(StopCriterion& c, F&& f) {
    f("min_episodes", c.min_episodes, NonNegative{kMaxWindow});
    f("windows", c.windows, WindowList{});
    f("threshold", c.threshold, fields::InRange{0, 1});
    f("min_mean_return", c.min_mean_return, NoLimit{});
    f("source", c.source, NoLimit{});
    f("eval_every", c.eval_every, Positive{kMaxCheckpointEvery});
    f("eval_episodes", c.eval_episodes, Positive{kMaxWindow});
    f("eval_policy", c.eval_policy, NoLimit{});
  }
};

// The evaluation source's keys: left out of the JSON of an episode criterion, so that the
// config.json and summary.json of runs made before the source existed stay as they were.
constexpr const char* kEvaluationKeys[] = {"source", "eval_every", "eval_episodes", "eval_policy"};

// Every section of the file within its table's limits, then threads and checkpoint_every.
void validate(const AgentFile& f, const std::string& file) {
  const std::string name = escape(file);
  for (const Algorithm& a : algorithms()) a.settings->validate(f.agent.section(a.name), name);
  fields::check(f.agent.threads, Positive{kMaxThreads}, name, "threads");
  fields::validate<StopTable>(f.stop, name, "stop");
  if (f.checkpoint_every) {
    fields::check(*f.checkpoint_every, Positive{kMaxCheckpointEvery}, name, "checkpoint_every");
  }
}

void read_agent_yaml(const YAML::Node& root, AgentFile& base, const yaml::Reader& r) {
  std::vector<std::string> keys = {"threads"};
  for (const Algorithm& a : algorithms()) keys.push_back(a.name);
  keys.insert(keys.end(), {"stop", "checkpoint_every"});
  r.check_keys(root, "", keys);
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    if (key == "stop") {
      fields::from_yaml<StopTable>(base.stop, kv.second, r, "stop");
    } else if (key == "threads") {
      yget(r, kv.second, base.agent.threads, key);
    } else if (key == "checkpoint_every") {
      base.checkpoint_every = r.integer(kv.second, key);
    } else {
      algorithm(key).settings->read_yaml(base.agent.section(key), kv.second, r, key);
    }
  }
}

}  // namespace

AgentFile parse_agent_file(const std::string& yaml_text, AgentFile base, const std::string& name) {
  const YAML::Node root = yaml::load(yaml_text, name, "an agent file", oomdp::kMaxSpecBytes);
  if (root.IsNull()) return base;
  const yaml::Reader r(name);
  if (!root.IsMap()) r.fail(root, "(top level)", "must be a mapping of agent settings");
  try {
    read_agent_yaml(root, base, r);
  } catch (const YAML::Exception& e) {
    throw Error(fmt::format("{}:{}: {}", escape(name), e.mark.line + 1, escape(e.msg)));
  }
  validate(base, name);
  return base;
}

AgentFile load_agent_file(const std::string& path, AgentFile base) {
  std::string text;
  try {
    text = read_file(path, oomdp::kMaxSpecBytes);
  } catch (const Error& e) {
    throw Error(std::string("agent config: ") + e.what());
  }
  return parse_agent_file(text, std::move(base), path);
}

void to_json(Json& j, const StopCriterion& c) {
  j = fields::to_json<StopTable>(c);
  if (!c.on_evaluation()) {
    for (const char* k : kEvaluationKeys) j.erase(k);
  }
}

void to_json(Json& j, const AgentConfig& c) {
  j = Json::object();
  j["algo"] = c.algo;
  j["threads"] = c.threads;
  // A section that is not always written goes in for its own runs, and wherever it is not at
  // its initial value: the config.json of earlier runs stays as it was (a used run directory
  // compares its config.json with the run's), and every config still round-trips through JSON.
  for (const Algorithm& a : algorithms()) {
    const Section& s = c.section(a.name);
    if (a.always_in_json || a.name == c.algo || !(s == a.settings->initial())) {
      j[a.name] = a.settings->to_json(s);
    }
  }
}

AgentConfig agent_config_from_json(const Json& j) {
  AgentConfig c;
  if (!j.is_object()) throw Error("agent config: expected an object");
  const auto& all = algorithms();
  for (auto it = j.begin(); it != j.end(); ++it) {
    const auto algo = std::find_if(all.begin(), all.end(),
                                   [&](const Algorithm& a) { return a.name == it.key(); });
    if (it.key() == "algo") {
      if (!it.value().is_string()) throw Error("agent config: algo must be a string");
      c.algo = algorithm(it.value().get<std::string>()).name;
    } else if (it.key() == "threads") {
      if (!it.value().is_number_integer()) throw Error("agent config: threads must be an integer");
      c.threads = it.value().get<int>();
    } else if (algo != all.end()) {
      algo->settings->from_json(c.section(algo->name), it.value(), "agent config: " + algo->name);
    } else {
      throw Error("agent config: unknown key " + quote(it.key()) + "; valid keys: algo, threads, " +
                  algorithm_names());
    }
  }
  return c;
}

StopCriterion stop_criterion_from_json(const Json& j) {
  StopCriterion s;
  fields::from_json<StopTable>(s, j, "stop criterion");
  return s;
}

AgentFile agent_file_for(const std::string& algo, oomdp::Fidelity f, const std::string& path) {
  AgentFile file{AgentConfig::defaults(algo, f), StopCriterion::defaults(f), std::nullopt};
  if (!path.empty()) file = load_agent_file(path, file);
  file.agent.algo = algorithm(algo).name;
  return file;
}

}  // namespace lfgen::rl
