// Agent configs: one field table per struct serves YAML reading, JSON writing and JSON reading,
// so a key cannot be known to one and not to the others.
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
#include "oomdp/spec.h"

namespace lfgen::rl {

const char* algo_name(Algo a) {
  switch (a) {
    case Algo::kPpo:
      return "ppo";
    case Algo::kReinforce:
      return "reinforce";
    case Algo::kHer:
      return "her";
  }
  return "?";
}

Algo parse_algo(const std::string& s) {
  if (s == "ppo") return Algo::kPpo;
  if (s == "reinforce") return Algo::kReinforce;
  if (s == "her") return Algo::kHer;
  throw Error("unknown algorithm " + quote(s) + ": valid ones are ppo, reinforce, her");
}

const char* variant_name(OffPolicyVariant v) {
  switch (v) {
    case OffPolicyVariant::kAuto:
      return "auto";
    case OffPolicyVariant::kDdpg:
      return "ddpg";
    case OffPolicyVariant::kTd3:
      return "td3";
    case OffPolicyVariant::kSac:
      return "sac";
    case OffPolicyVariant::kDqn:
      return "dqn";
  }
  return "?";
}

OffPolicyVariant parse_variant(const std::string& s) {
  if (s == "ddpg") return OffPolicyVariant::kDdpg;
  if (s == "td3") return OffPolicyVariant::kTd3;
  if (s == "sac") return OffPolicyVariant::kSac;
  if (s == "dqn") return OffPolicyVariant::kDqn;
  if (s == "auto") return OffPolicyVariant::kAuto;
  throw Error("unknown off-policy variant " + quote(s) +
              ": valid ones are ddpg, td3, sac (Box actions), dqn (Discrete actions) and auto "
              "(the default: ddpg or dqn by the action space)");
}

const char* criterion_source_name(CriterionSource s) {
  return s == CriterionSource::kEpisodes ? "episodes" : "evaluation";
}

CriterionSource parse_criterion_source(const std::string& s) {
  if (s == "episodes") return CriterionSource::kEpisodes;
  if (s == "evaluation") return CriterionSource::kEvaluation;
  throw Error("unknown stop criterion source " + quote(s) +
              ": valid ones are episodes, evaluation");
}

const char* eval_policy_name(EvalPolicy p) {
  return p == EvalPolicy::kGreedy ? "greedy" : "stochastic";
}

EvalPolicy parse_eval_policy(const std::string& s) {
  if (s == "greedy") return EvalPolicy::kGreedy;
  if (s == "stochastic") return EvalPolicy::kStochastic;
  throw Error("unknown evaluation policy " + quote(s) + ": valid ones are greedy, stochastic");
}

const char* activation_name(Activation a) {
  return a == Activation::kRelu ? "relu" : "tanh";
}

Activation parse_activation(const std::string& s) {
  if (s == "relu") return Activation::kRelu;
  if (s == "tanh") return Activation::kTanh;
  throw Error("unknown activation " + quote(s) + ": valid ones are relu, tanh");
}

AgentConfig AgentConfig::defaults(Algo algo, oomdp::Fidelity fidelity) {
  AgentConfig c;
  c.algo = algo;
  if (fidelity == oomdp::Fidelity::kHigh) {
    c.ppo.gamma = 0.995;
    c.reinforce.hidden = {16};
    c.reinforce.gamma = 0.995;
  }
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

// ---- the field tables -----------------------------------------------------------------------

template <class F>
void ppo_fields(PpoConfig& c, F&& f) {
  f("num_envs", c.num_envs);
  f("rollout_steps", c.rollout_steps);
  f("epochs", c.epochs);
  f("minibatches", c.minibatches);
  f("learning_rate", c.learning_rate);
  f("linear_lr_decay", c.linear_lr_decay);
  f("adam_epsilon", c.adam_epsilon);
  f("gamma", c.gamma);
  f("gae_lambda", c.gae_lambda);
  f("clip_range", c.clip_range);
  f("value_clip", c.value_clip);
  f("value_coef", c.value_coef);
  f("entropy_coef", c.entropy_coef);
  f("max_grad_norm", c.max_grad_norm);
  f("normalize_advantages", c.normalize_advantages);
  f("reward_scale", c.reward_scale);
  f("normalize_rewards", c.normalize_rewards);
  f("reward_clip", c.reward_clip);
  f("hidden", c.hidden);
  f("activation", c.activation);
  f("shared_network", c.shared_network);
  f("init_log_std", c.init_log_std);
}

template <class F>
void reinforce_fields(ReinforceConfig& c, F&& f) {
  f("num_envs", c.num_envs);
  f("batch_episodes", c.batch_episodes);
  f("hidden", c.hidden);
  f("activation", c.activation);
  f("learning_rate", c.learning_rate);
  f("rmsprop_alpha", c.rmsprop_alpha);
  f("rmsprop_epsilon", c.rmsprop_epsilon);
  f("epsilon", c.epsilon);
  f("gamma", c.gamma);
  f("normalize_returns", c.normalize_returns);
}

template <class F>
void her_fields(HerConfig& c, F&& f) {
  f("variant", c.variant);
  f("num_envs", c.num_envs);
  f("buffer_size", c.buffer_size);
  f("batch_size", c.batch_size);
  f("update_every", c.update_every);
  f("gradient_steps", c.gradient_steps);
  f("target_update_every", c.target_update_every);
  f("actor_lr", c.actor_lr);
  f("critic_lr", c.critic_lr);
  f("gamma", c.gamma);
  f("tau", c.tau);
  f("hidden", c.hidden);
  f("replay_k", c.replay_k);
  f("noise_eps", c.noise_eps);
  f("random_eps", c.random_eps);
  f("action_l2", c.action_l2);
  f("obs_clip", c.obs_clip);
  f("norm_clip", c.norm_clip);
  f("norm_eps", c.norm_eps);
  f("clip_target", c.clip_target);
  f("keep_replay", c.keep_replay);
  f("policy_delay", c.policy_delay);
  f("target_noise", c.target_noise);
  f("target_noise_clip", c.target_noise_clip);
  f("init_alpha", c.init_alpha);
  f("alpha_lr", c.alpha_lr);
  f("target_entropy", c.target_entropy);
  f("reward_scale", c.reward_scale);
  f("held_start", c.held_start);
}

template <class F>
void stop_fields(StopCriterion& c, F&& f) {
  f("min_episodes", c.min_episodes);
  f("windows", c.windows);
  f("threshold", c.threshold);
  f("min_mean_return", c.min_mean_return);
  f("source", c.source);
  f("eval_every", c.eval_every);
  f("eval_episodes", c.eval_episodes);
  f("eval_policy", c.eval_policy);
}

// The evaluation source's keys: left out of the JSON of an episode criterion, so that the
// config.json and summary.json of runs made before the source existed stay as they were.
constexpr const char* kEvaluationKeys[] = {"source", "eval_every", "eval_episodes", "eval_policy"};

template <class Fields, class C>
std::string valid_keys(Fields fields, C& c) {
  std::string keys;
  fields(c,
         [&](const char* name, auto&) { keys += (keys.empty() ? "" : ", ") + std::string(name); });
  return keys;
}

// ---- JSON ------------------------------------------------------------------------------------

void put(Json& j, const char* k, const Activation& a) {
  j[k] = activation_name(a);
}
void put(Json& j, const char* k, const OffPolicyVariant& v) {
  j[k] = variant_name(v);
}
void put(Json& j, const char* k, const CriterionSource& v) {
  j[k] = criterion_source_name(v);
}
void put(Json& j, const char* k, const EvalPolicy& v) {
  j[k] = eval_policy_name(v);
}
void put(Json& j, const char* k, const std::optional<double>& v) {
  if (v) {
    j[k] = *v;
  } else {
    j[k] = nullptr;
  }
}
template <class T>
void put(Json& j, const char* k, const T& v) {
  j[k] = v;
}

void get(const Json& j, Activation& a) {
  a = parse_activation(j.get<std::string>());
}
void get(const Json& j, OffPolicyVariant& v) {
  v = parse_variant(j.get<std::string>());
}
void get(const Json& j, CriterionSource& v) {
  v = parse_criterion_source(j.get<std::string>());
}
void get(const Json& j, EvalPolicy& v) {
  v = parse_eval_policy(j.get<std::string>());
}
void get(const Json& j, std::optional<double>& v) {
  if (j.is_null()) {
    v.reset();
  } else {
    v = j.get<double>();
  }
}
template <class T>
void get(const Json& j, T& v) {
  v = j.get<T>();
}

template <class Fields, class C>
Json fields_to_json(Fields fields, C c) {
  Json j = Json::object();
  fields(c, [&](const char* name, auto& v) { put(j, name, v); });
  return j;
}

template <class Fields, class C>
void fields_from_json(Fields fields, C& c, const Json& j, const std::string& what) {
  if (!j.is_object()) throw Error(what + ": expected an object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool found = false;
    fields(c, [&](const char* name, auto& v) {
      if (it.key() != name) return;
      found = true;
      try {
        get(it.value(), v);
      } catch (const nlohmann::json::exception& e) {
        throw Error(what + "." + escape(it.key()) + ": " + escape(e.what(), 400));
      }
    });
    if (!found) {
      throw Error(what + ": unknown key " + quote(it.key()) +
                  "; valid keys: " + valid_keys(fields, c));
    }
  }
}

// ---- YAML ------------------------------------------------------------------------------------

std::string at(const std::string& name, const YAML::Node& n) {
  return fmt::format("{}:{}", escape(name), n.Mark().line + 1);
}

// A mapping key (a scalar); `where` prefixes the message.
std::string key_of(const YAML::Node& k, const std::string& where) {
  if (!k.IsScalar()) throw Error(where + ": a key must be a plain name, not a list or mapping");
  return k.Scalar();
}

template <class T>
T scalar(const YAML::Node& n, const std::string& where, const char* expected) {
  if (!n.IsScalar()) throw Error(where + ": expected " + expected);
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    throw Error(where + ": expected " + expected + ", got " + quote(n.Scalar()));
  }
}

void yget(const YAML::Node& n, int& v, const std::string& w) {
  v = scalar<int>(n, w, "an integer");
}
void yget(const YAML::Node& n, long long& v, const std::string& w) {
  v = scalar<long long>(n, w, "an integer");
}
void yget(const YAML::Node& n, double& v, const std::string& w) {
  v = scalar<double>(n, w, "a number");
  if (!std::isfinite(v)) throw Error(w + ": expected a finite number");
}
void yget(const YAML::Node& n, bool& v, const std::string& w) {
  v = scalar<bool>(n, w, "true or false");
}
void yget(const YAML::Node& n, Activation& v, const std::string& w) {
  try {
    v = parse_activation(scalar<std::string>(n, w, "relu or tanh"));
  } catch (const Error& e) {
    throw Error(w + ": " + e.what());
  }
}
void yget(const YAML::Node& n, OffPolicyVariant& v, const std::string& w) {
  try {
    v = parse_variant(scalar<std::string>(n, w, "auto, ddpg, td3, sac or dqn"));
  } catch (const Error& e) {
    throw Error(w + ": " + e.what());
  }
}
void yget(const YAML::Node& n, CriterionSource& v, const std::string& w) {
  try {
    v = parse_criterion_source(scalar<std::string>(n, w, "episodes or evaluation"));
  } catch (const Error& e) {
    throw Error(w + ": " + e.what());
  }
}
void yget(const YAML::Node& n, EvalPolicy& v, const std::string& w) {
  try {
    v = parse_eval_policy(scalar<std::string>(n, w, "greedy or stochastic"));
  } catch (const Error& e) {
    throw Error(w + ": " + e.what());
  }
}
void yget(const YAML::Node& n, std::optional<double>& v, const std::string& w) {
  if (n.IsNull()) {
    v.reset();
    return;
  }
  double d = 0;
  yget(n, d, w);
  v = d;
}
void yget(const YAML::Node& n, std::vector<int>& v, const std::string& w) {
  if (!n.IsSequence()) throw Error(w + ": expected a list of integers, e.g. [64, 64]");
  v.clear();
  for (const auto& e : n) v.push_back(scalar<int>(e, w, "a list of integers"));
}

template <class Fields, class C>
void fields_from_yaml(Fields fields, C& c, const YAML::Node& node, const std::string& name,
                      const std::string& section) {
  if (!node.IsMap()) throw Error(at(name, node) + ": " + section + ": expected a mapping");
  std::set<std::string> seen;  // yaml-cpp keeps a key given twice; one of them would be lost
  for (const auto& kv : node) {
    const auto key = key_of(kv.first, at(name, kv.first) + ": " + section);
    if (!seen.insert(key).second) {
      throw Error(at(name, kv.first) + ": " + section + "." + escape(key) +
                  ": given twice; give it once");
    }
    bool found = false;
    fields(c, [&](const char* field, auto& v) {
      if (key != field) return;
      found = true;
      yget(kv.second, v, at(name, kv.second) + ": " + section + "." + escape(key));
    });
    if (!found) {
      throw Error(at(name, kv.first) + ": " + section + ": unknown key " + quote(key) +
                  "; valid keys: " + valid_keys(fields, c));
    }
  }
}

auto ppo_table = [](PpoConfig& c, auto&& f) { ppo_fields(c, f); };
auto reinforce_table = [](ReinforceConfig& c, auto&& f) { reinforce_fields(c, f); };
auto her_table = [](HerConfig& c, auto&& f) { her_fields(c, f); };
auto stop_table = [](StopCriterion& c, auto&& f) { stop_fields(c, f); };

void check_positive(long long v, const std::string& what) {
  if (v <= 0) throw Error(what + " must be positive, got " + std::to_string(v));
}

// The limits of config.h, and the ranges of the rates and coefficients.
void check_limits(const AgentFile& f, const std::string& name) {  // `name` escaped
  auto at_most = [&](long long v, long long max, const std::string& what) {
    if (v > max) {
      throw Error(
          fmt::format("{}: {} = {} is more than lfgen allows (at most {})", name, what, v, max));
    }
  };
  auto in = [&](double v, double lo, double hi, const std::string& what, bool open_lo = false) {
    if (v < lo || v > hi || (open_lo && v == lo)) {
      throw Error(fmt::format("{}: {} = {} must be in {}{}, {}]", name, what, v,
                              open_lo ? "(" : "[", lo, hi));
    }
  };
  auto net = [&](const std::vector<int>& hidden, const std::string& what) {
    at_most(static_cast<long long>(hidden.size()), kMaxLayers, what + " (layers)");
    for (int h : hidden) at_most(h, kMaxWidth, what);
  };
  const auto& p = f.agent.ppo;
  at_most(p.num_envs, kMaxEnvs, "ppo.num_envs");
  at_most(static_cast<long long>(p.num_envs) * p.rollout_steps, kMaxBatch,
          "ppo.num_envs x ppo.rollout_steps");
  at_most(p.epochs, kMaxEpochs, "ppo.epochs");
  net(p.hidden, "ppo.hidden");
  in(p.learning_rate, 0, 1, "ppo.learning_rate", true);
  in(p.adam_epsilon, 0, 1, "ppo.adam_epsilon", true);
  in(p.gamma, 0, 1, "ppo.gamma");
  in(p.gae_lambda, 0, 1, "ppo.gae_lambda");
  in(p.clip_range, 0, 10, "ppo.clip_range", true);
  in(p.value_clip, 0, 1e6, "ppo.value_clip");
  in(p.value_coef, 0, 1e6, "ppo.value_coef");
  in(p.entropy_coef, 0, 1e6, "ppo.entropy_coef");
  in(p.max_grad_norm, 0, 1e6, "ppo.max_grad_norm");
  in(p.reward_scale, 0, 1e6, "ppo.reward_scale", true);
  in(p.reward_clip, 0, 1e6, "ppo.reward_clip");
  in(p.init_log_std, -20, 20, "ppo.init_log_std");
  const auto& r = f.agent.reinforce;
  at_most(r.num_envs, kMaxEnvs, "reinforce.num_envs");
  at_most(r.batch_episodes, kMaxBatchEpisodes, "reinforce.batch_episodes");
  net(r.hidden, "reinforce.hidden");
  in(r.learning_rate, 0, 1, "reinforce.learning_rate", true);
  in(r.rmsprop_alpha, 0, 1, "reinforce.rmsprop_alpha");
  in(r.rmsprop_epsilon, 0, 1, "reinforce.rmsprop_epsilon", true);
  in(r.gamma, 0, 1, "reinforce.gamma");
  const auto& h = f.agent.her;
  at_most(h.num_envs, kMaxEnvs, "her.num_envs");
  at_most(h.buffer_size, kMaxReplay, "her.buffer_size");
  at_most(h.batch_size, kMaxBatch, "her.batch_size");
  at_most(h.update_every, kMaxGradientSteps, "her.update_every");
  at_most(h.gradient_steps, kMaxGradientSteps, "her.gradient_steps");
  at_most(h.target_update_every, kMaxGradientSteps, "her.target_update_every");
  at_most(h.policy_delay, kMaxGradientSteps, "her.policy_delay");
  at_most(h.replay_k, 1000, "her.replay_k");
  net(h.hidden, "her.hidden");
  in(h.actor_lr, 0, 1, "her.actor_lr", true);
  in(h.critic_lr, 0, 1, "her.critic_lr", true);
  in(h.gamma, 0, 1, "her.gamma");
  if (h.gamma >= 1)
    throw Error(name +
                ": her.gamma must be below 1 (the targets are clipped "
                "to r / (1 - gamma))");
  in(h.tau, 0, 1, "her.tau", true);
  in(h.noise_eps, 0, 100, "her.noise_eps");
  in(h.random_eps, 0, 1, "her.random_eps");
  in(h.action_l2, 0, 1e6, "her.action_l2");
  in(h.obs_clip, 0, 1e9, "her.obs_clip", true);
  in(h.norm_clip, 0, 1e9, "her.norm_clip", true);
  in(h.norm_eps, 0, 1e3, "her.norm_eps", true);
  in(h.target_noise, 0, 100, "her.target_noise");
  in(h.target_noise_clip, 0, 100, "her.target_noise_clip");
  in(h.init_alpha, 0, 1e3, "her.init_alpha", true);
  in(h.alpha_lr, 0, 1, "her.alpha_lr");
  in(h.target_entropy, -100, 100, "her.target_entropy");
  in(h.reward_scale, 0, 1e6, "her.reward_scale", true);
  in(h.held_start, 0, 1, "her.held_start");
  at_most(f.agent.threads, kMaxThreads, "threads");
  at_most(f.stop.min_episodes, kMaxWindow, "stop.min_episodes");
  if (f.stop.min_episodes < 0) throw Error(name + ": stop.min_episodes must be >= 0");
  at_most(static_cast<long long>(f.stop.windows.size()), 16, "stop.windows (count)");
  for (int w : f.stop.windows) at_most(w, kMaxWindow, "stop.windows");
  in(f.stop.threshold, 0, 1, "stop.threshold");
  at_most(f.stop.eval_every, kMaxCheckpointEvery, "stop.eval_every");
  at_most(f.stop.eval_episodes, kMaxWindow, "stop.eval_episodes");
  if (f.checkpoint_every) at_most(*f.checkpoint_every, kMaxCheckpointEvery, "checkpoint_every");
}

void validate(const AgentFile& f, const std::string& file) {
  const std::string name = escape(file);
  const auto& p = f.agent.ppo;
  check_positive(p.num_envs, name + ": ppo.num_envs");
  check_positive(p.rollout_steps, name + ": ppo.rollout_steps");
  check_positive(p.epochs, name + ": ppo.epochs");
  check_positive(p.minibatches, name + ": ppo.minibatches");
  const long long batch = static_cast<long long>(p.num_envs) * p.rollout_steps;
  if (batch < p.minibatches) {
    throw Error(name + ": ppo.minibatches must be at most num_envs * rollout_steps");
  }
  if (batch % p.minibatches != 0) {
    // Otherwise batch % minibatches samples would be left out of every epoch.
    throw Error(fmt::format(
        "{}: ppo.minibatches ({}) must divide the batch, num_envs * rollout_steps = {} * {} = {}",
        name, p.minibatches, p.num_envs, p.rollout_steps, batch));
  }
  for (int h : p.hidden) check_positive(h, name + ": ppo.hidden");
  const auto& r = f.agent.reinforce;
  check_positive(r.num_envs, name + ": reinforce.num_envs");
  check_positive(r.batch_episodes, name + ": reinforce.batch_episodes");
  for (int h : r.hidden) check_positive(h, name + ": reinforce.hidden");
  if (r.epsilon < 0 || r.epsilon > 1) throw Error(name + ": reinforce.epsilon must be in [0, 1]");
  const auto& h = f.agent.her;
  check_positive(h.num_envs, name + ": her.num_envs");
  check_positive(h.buffer_size, name + ": her.buffer_size");
  check_positive(h.batch_size, name + ": her.batch_size");
  check_positive(h.update_every, name + ": her.update_every");
  check_positive(h.gradient_steps, name + ": her.gradient_steps");
  check_positive(h.target_update_every, name + ": her.target_update_every");
  check_positive(h.policy_delay, name + ": her.policy_delay");
  if (h.replay_k < 0) throw Error(name + ": her.replay_k must be >= 0");
  for (int w : h.hidden) check_positive(w, name + ": her.hidden");
  check_positive(f.agent.threads, name + ": threads");
  if (f.stop.windows.empty()) throw Error(name + ": stop.windows must not be empty");
  for (int w : f.stop.windows) check_positive(w, name + ": stop.windows");
  check_positive(f.stop.eval_every, name + ": stop.eval_every");
  check_positive(f.stop.eval_episodes, name + ": stop.eval_episodes");
  if (f.checkpoint_every) check_positive(*f.checkpoint_every, name + ": checkpoint_every");
  check_limits(f, name);
}

void read_agent_yaml(const YAML::Node& root, AgentFile& base, const std::string& name) {
  std::set<std::string> seen;
  for (const auto& kv : root) {
    const auto key = key_of(kv.first, at(name, kv.first));
    if (!seen.insert(key).second) {
      throw Error(at(name, kv.first) + ": " + escape(key) + ": given twice; give it once");
    }
    const auto where = at(name, kv.second) + ": " + escape(key);
    if (key == "ppo") {
      fields_from_yaml(ppo_table, base.agent.ppo, kv.second, name, "ppo");
    } else if (key == "reinforce") {
      fields_from_yaml(reinforce_table, base.agent.reinforce, kv.second, name, "reinforce");
    } else if (key == "her") {
      fields_from_yaml(her_table, base.agent.her, kv.second, name, "her");
    } else if (key == "stop") {
      fields_from_yaml(stop_table, base.stop, kv.second, name, "stop");
    } else if (key == "threads") {
      yget(kv.second, base.agent.threads, where);
    } else if (key == "checkpoint_every") {
      long long v = 0;
      yget(kv.second, v, where);
      base.checkpoint_every = v;
    } else {
      throw Error(at(name, kv.first) + ": unknown key " + quote(key) +
                  "; valid keys: threads, ppo, reinforce, her, stop, checkpoint_every");
    }
  }
}

}  // namespace

AgentFile parse_agent_file(const std::string& yaml_text, AgentFile base, const std::string& name) {
  if (yaml_text.size() > oomdp::kMaxSpecBytes) {
    throw Error(fmt::format("{}: the agent config is {} bytes, more than the {} it may be",
                            escape(name), yaml_text.size(), oomdp::kMaxSpecBytes));
  }
  require_utf8(yaml_text, name);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw Error(fmt::format("{}:{}: bad YAML: {}", escape(name), e.mark.line + 1, escape(e.msg)));
  }
  if (root.IsNull()) return base;
  if (!root.IsMap()) throw Error(escape(name) + ": expected a mapping of agent settings");
  try {
    read_agent_yaml(root, base, name);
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

void to_json(Json& j, const PpoConfig& c) {
  j = fields_to_json(ppo_table, c);
}
void to_json(Json& j, const ReinforceConfig& c) {
  j = fields_to_json(reinforce_table, c);
}
void to_json(Json& j, const HerConfig& c) {
  j = fields_to_json(her_table, c);
  // Keys added after her runs existed appear only when set: those runs' config.json stays as it
  // was (config.h).
  if (c.reward_scale == HerConfig{}.reward_scale) j.erase("reward_scale");
  if (c.held_start == HerConfig{}.held_start) j.erase("held_start");
}
void to_json(Json& j, const StopCriterion& c) {
  j = fields_to_json(stop_table, c);
  if (!c.on_evaluation()) {
    for (const char* k : kEvaluationKeys) j.erase(k);
  }
}

void to_json(Json& j, const AgentConfig& c) {
  j = Json::object();
  j["algo"] = algo_name(c.algo);
  j["threads"] = c.threads;
  j["ppo"] = c.ppo;
  j["reinforce"] = c.reinforce;
  // For her runs, and wherever the her section is not the default: the config.json of earlier
  // ppo and reinforce runs stays as it was (a used run directory compares its config.json with
  // the run's), and every config still round-trips through JSON.
  if (c.algo == Algo::kHer || !(c.her == HerConfig{})) j["her"] = c.her;
}

AgentConfig agent_config_from_json(const Json& j) {
  AgentConfig c;
  if (!j.is_object()) throw Error("agent config: expected an object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key() == "algo") {
      if (!it.value().is_string()) throw Error("agent config: algo must be a string");
      c.algo = parse_algo(it.value().get<std::string>());
    } else if (it.key() == "threads") {
      if (!it.value().is_number_integer()) throw Error("agent config: threads must be an integer");
      c.threads = it.value().get<int>();
    } else if (it.key() == "ppo") {
      fields_from_json(ppo_table, c.ppo, it.value(), "agent config: ppo");
    } else if (it.key() == "reinforce") {
      fields_from_json(reinforce_table, c.reinforce, it.value(), "agent config: reinforce");
    } else if (it.key() == "her") {
      fields_from_json(her_table, c.her, it.value(), "agent config: her");
    } else {
      throw Error("agent config: unknown key " + quote(it.key()) +
                  "; valid keys: algo, threads, ppo, reinforce, her");
    }
  }
  return c;
}

StopCriterion stop_criterion_from_json(const Json& j) {
  StopCriterion s;
  fields_from_json(stop_table, s, j, "stop criterion");
  return s;
}

AgentFile agent_file_for(Algo algo, oomdp::Fidelity f, const std::string& path) {
  AgentFile file{AgentConfig::defaults(algo, f), StopCriterion::defaults(f), std::nullopt};
  if (!path.empty()) file = load_agent_file(path, file);
  file.agent.algo = algo;
  return file;
}

}  // namespace lfgen::rl
