#include "curriculum/beam_search.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <limits>
#include <optional>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/files.h"
#include "base/json_diff.h"
#include "base/json_parse.h"
#include "base/kill_point.h"
#include "base/parallel.h"
#include "base/quote.h"
#include "base/random.h"

namespace lfgen::curriculum {

namespace {

namespace fs = std::filesystem;

struct Evaluated {
  SearchNode node;
  PolicyBlob policy;            // after the last source task
  bool policy_missing = false;  // loaded from disk without its policy (deleted: not in the beam)
};

// The node's predicted HF cost under the priced search's model (beam_search.h, "Priced search").
double hf_cost(const TaskSpace& space, const BeamSearchConfig& cfg, const SearchNode& n) {
  const CostModel& model = *cfg.cost_model;
  const oomdp::Domain& lf = space.lf().lf_domain;
  double total = 0.0;
  for (std::size_t i = 0; i < n.sources.size(); ++i) {
    const CostInput in{n.source_steps[i], n.source_steps[i] >= cfg.source_budget, i > 0};
    double c = model.predict(n.sources[i], lf, in);
    if (cfg.hf_source_budget > 0) c = std::min(c, static_cast<double>(cfg.hf_source_budget));
    total += c;
  }
  return total +
         model.predict(space.lf_target(), lf, {n.target_steps, !n.reached, !n.sources.empty()});
}

// Trains `sources.back()` from `start`, then the target; fills steps, reached and score (and,
// priced, hf_cost).
Evaluated evaluate(const TaskSpace& space, const Trainer& train, const BeamSearchConfig& cfg,
                   const PolicyBlob& start, long long prefix_steps, SearchNode node,
                   std::uint64_t seed) {
  Evaluated e;
  e.policy = start;
  if (!node.sources.empty()) {
    TrainOutcome src = train(start, node.sources.back(), cfg.source_budget, derive_seed(seed, 0));
    e.policy = std::move(src.policy);
    node.source_steps.push_back(src.steps);
  }
  const TrainOutcome tgt =
      train(e.policy, space.lf_target(), cfg.target_budget, derive_seed(seed, 1));
  long long total = prefix_steps + tgt.steps;
  if (!node.source_steps.empty()) total += node.source_steps.back();
  node.target_steps = tgt.steps;
  node.reached = tgt.reached;
  node.target_success = tgt.success_rate;
  node.score = tgt.reached ? total : total + (cfg.target_budget - tgt.steps) + cfg.failure_penalty;
  if (cfg.cost_model) node.hf_cost = hf_cost(space, cfg, node);
  e.node = std::move(node);
  return e;
}

bool better(const SearchNode& a, const SearchNode& b) {
  if (a.reached != b.reached) return a.reached;
  if (!a.reached && a.target_success != b.target_success)
    return a.target_success > b.target_success;
  if (a.score != b.score) return a.score < b.score;
  return a.id < b.id;  // deterministic ties: the earlier node
}

// The priced order (beam_search.h): the root and the nodes that reached the LF target by
// predicted HF cost, then the others by target success and predicted HF cost.
bool priced_better(const SearchNode& a, const SearchNode& b) {
  const bool ca = a.reached || a.depth == 0, cb = b.reached || b.depth == 0;
  if (ca != cb) return ca;
  if (!ca && a.target_success != b.target_success) return a.target_success > b.target_success;
  const double inf = std::numeric_limits<double>::infinity();
  if (a.hf_cost.value_or(inf) != b.hf_cost.value_or(inf)) {
    return a.hf_cost.value_or(inf) < b.hf_cost.value_or(inf);
  }
  return a.id < b.id;
}

}  // namespace

bool ranks_before(const SearchNode& a, const SearchNode& b) {
  return a.hf_cost && b.hf_cost ? priced_better(a, b) : better(a, b);
}

namespace {

std::uint64_t node_seed(std::uint64_t seed, int id) {
  return derive_seed(seed, 1000003ULL * id + 17);
}

// The folder of finished nodes (BeamSearchConfig::dir); inactive when dir is empty.
class NodeStore {
 public:
  explicit NodeStore(const BeamSearchConfig& cfg) : dir_(cfg.dir) {
    if (dir_.empty()) return;
    std::error_code ec;
    fs::create_directories(dir_, ec);
    if (ec) throw Error("cannot create search folder '" + dir_.string() + "': " + ec.message());
    Json id = Json::object();
    id["candidates"] = cfg.candidates;
    id["beam_width"] = cfg.beam_width;
    id["depth"] = cfg.depth;
    id["source_budget"] = cfg.source_budget;
    id["target_budget"] = cfg.target_budget;
    id["failure_penalty"] = cfg.failure_penalty;
    id["seed"] = cfg.seed;
    id["fingerprint"] = cfg.fingerprint;
    if (cfg.cost_model) {  // only then: an unpriced search's search.json is as it was
      id["cost_model"] = cost_model_json(*cfg.cost_model);
      id["hf_source_budget"] = cfg.hf_source_budget;
    }
    const fs::path p = dir_ / "search.json";
    if (fs::exists(p)) {
      Json old;
      try {
        old = parse_json(read_file(p.string()), quote(p.string()));
      } catch (const Error&) {
        old = nullptr;
      }
      if (old != id) {
        throw Error("search folder '" + dir_.string() + "' holds a search made with other " +
                    "settings (" +
                    (old.is_null() ? std::string("its search.json is damaged")
                                   : describe_differences(old, id)) +
                    "): use another folder or delete it to start again");
      }
    } else {
      write_file_atomic(p.string(), id.dump(2) + "\n");
    }
  }

  bool active() const { return !dir_.empty(); }

  // The node with this id, if it was stored.
  std::optional<Evaluated> load(int id) const {
    if (!active()) return std::nullopt;
    const fs::path j = json_path(id);
    if (!fs::exists(j)) return std::nullopt;
    Evaluated e;
    try {
      e.node = node_from_json(parse_json(read_file(j.string()), quote(j.string())));
    } catch (const std::exception& ex) {  // not JSON (lfgen::Error), or not a node's (nlohmann's)
      throw Error("search node file '" + j.string() + "' is damaged (" + ex.what() +
                  "): delete it and run again to redo that node");
    }
    if (e.node.id != id) {
      throw Error("search node file '" + j.string() + "' holds node " + std::to_string(e.node.id) +
                  ": delete it and run again to redo that node");
    }
    if (e.node.depth > 0) {
      const fs::path p = policy_path(id);
      if (fs::exists(p)) {
        e.policy = read_file(p.string());
      } else {
        e.policy_missing = true;
      }
    }
    return e;
  }

  // Stores a finished node: its policy first, then its JSON (which marks it finished).
  void store(const Evaluated& e) const {
    if (!active()) return;
    if (e.node.depth > 0) write_file_atomic(policy_path(e.node.id).string(), e.policy);
    write_file_atomic(json_path(e.node.id).string(), node_json(e.node).dump() + "\n");
    kill_point("search_node");
  }

  void drop_policy(int id) const {
    if (!active()) return;
    std::error_code ec;
    fs::remove(policy_path(id), ec);
  }

 private:
  fs::path json_path(int id) const { return dir_ / fmt::format("node_{:05d}.json", id); }
  fs::path policy_path(int id) const { return dir_ / fmt::format("node_{:05d}.policy", id); }
  fs::path dir_;
};

}  // namespace

SearchResult beam_search(const TaskSpace& space, const Trainer& train,
                         const BeamSearchConfig& cfg) {
  if (cfg.candidates < 1 || cfg.beam_width < 1 || cfg.depth < 0) {
    throw Error("beam search needs candidates >= 1, width >= 1 and depth >= 0");
  }
  if (cfg.cost_model) check_cost_model_covers(*cfg.cost_model, space);
  const auto t0 = std::chrono::steady_clock::now();
  SearchResult result;
  auto log = [&](const SearchNode& n) {
    if (!cfg.log) return;
    std::string tasks;
    for (const auto& t : n.sources) tasks += " | " + t.describe();
    const std::string hf = n.hf_cost ? fmt::format(" hf {:>10.0f}", *n.hf_cost) : std::string();
    cfg.log(fmt::format("node {:3d} depth {} parent {:3d} score {:>10d}{} {}{}", n.id, n.depth,
                        n.parent, n.score, hf, n.reached ? "reached" : "NOT reached", tasks));
  };

  const NodeStore store(cfg);

  // Depth 0: the target alone, from a fresh policy.
  SearchNode root;
  root.id = 0;
  Evaluated root_eval;
  if (auto loaded = store.load(0)) {
    root_eval = std::move(*loaded);
  } else {
    root_eval = evaluate(space, train, cfg, {}, 0, root, node_seed(cfg.seed, 0));
    store.store(root_eval);
  }
  result.history.push_back(root_eval.node);
  log(root_eval.node);

  struct BeamEntry {
    SearchNode node;
    PolicyBlob policy;
    long long prefix_steps = 0;
    bool policy_missing = false;
  };
  std::vector<BeamEntry> beam{{root_eval.node, {}, 0, false}};
  beam.front().node.source_steps.clear();
  int next_id = 1;

  for (int d = 1; d <= cfg.depth; ++d) {
    // Draw every candidate first (sequentially, from seeded streams), then train them in parallel.
    std::vector<SearchNode> pending;
    std::vector<int> parent_index;
    for (std::size_t b = 0; b < beam.size(); ++b) {
      const BeamEntry& parent = beam[b];
      Rng rng(derive_seed(cfg.seed, 7919ULL * static_cast<std::uint64_t>(parent.node.id) + d));
      for (int c = 0; c < cfg.candidates; ++c) {
        auto task = space.sample(rng, parent.node.sources);
        if (!task) break;
        SearchNode n;
        n.id = next_id++;
        n.parent = parent.node.id;
        n.depth = d;
        n.sources = parent.node.sources;
        n.sources.push_back(*task);
        n.source_steps = parent.node.source_steps;
        pending.push_back(std::move(n));
        parent_index.push_back(static_cast<int>(b));
      }
    }
    if (pending.empty()) break;
    std::vector<Evaluated> done(pending.size());
    std::vector<int> to_train;
    for (std::size_t i = 0; i < pending.size(); ++i) {
      if (auto loaded = store.load(pending[i].id)) {
        done[i] = std::move(*loaded);
      } else {
        if (beam[parent_index[i]].policy_missing) {
          throw Error(
              fmt::format("search folder '{}': node {} must be trained but the policy of "
                          "its parent, node {}, is gone: delete the folder to start again",
                          cfg.dir, pending[i].id, beam[parent_index[i]].node.id));
        }
        to_train.push_back(static_cast<int>(i));
      }
    }
    parallel_for(static_cast<int>(to_train.size()), cfg.jobs, [&](int k) {
      const int i = to_train[k];
      const BeamEntry& parent = beam[parent_index[i]];
      done[i] = evaluate(space, train, cfg, parent.policy, parent.prefix_steps, pending[i],
                         node_seed(cfg.seed, pending[i].id));
      store.store(done[i]);
    });
    std::vector<int> order(done.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::sort(order.begin(), order.end(),
              [&](int a, int b) { return ranks_before(done[a].node, done[b].node); });
    std::vector<BeamEntry> next;
    for (int i = 0;
         i < static_cast<int>(order.size()) && static_cast<int>(next.size()) < cfg.beam_width;
         ++i) {
      Evaluated& e = done[order[i]];
      e.node.in_beam = true;
      long long prefix = 0;
      for (long long s : e.node.source_steps) prefix += s;
      next.push_back({e.node, e.policy, prefix, e.policy_missing});
    }
    for (auto& e : done) {
      if (!e.node.in_beam) store.drop_policy(e.node.id);
      result.history.push_back(e.node);
      log(e.node);
    }
    for (const auto& parent : beam) store.drop_policy(parent.node.id);  // its children are done
    beam = std::move(next);
  }
  for (const auto& b : beam) store.drop_policy(b.node.id);

  result.best = result.history.front();
  for (const auto& n : result.history) {
    if (ranks_before(n, result.best)) result.best = n;
  }
  for (const auto& n : result.history) {
    result.total_steps += n.target_steps;
    if (!n.source_steps.empty()) result.total_steps += n.source_steps.back();
  }
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

SearchNode score_curriculum(const TaskSpace& space, const Trainer& train,
                            const std::vector<oomdp::Task>& sources, const BeamSearchConfig& cfg,
                            std::uint64_t seed) {
  // The seeds of a chain of nodes 0, 1, ..., n: source i is trained as node i + 1 trains its
  // last source, the target as node n trains it (node 0, the root, when there are no sources).
  PolicyBlob policy;
  SearchNode node;
  long long prefix = 0;
  const auto n = static_cast<int>(sources.size());
  for (int i = 0; i + 1 < n; ++i) {
    TrainOutcome o =
        train(policy, sources[i], cfg.source_budget, derive_seed(node_seed(seed, i + 1), 0));
    policy = std::move(o.policy);
    node.sources.push_back(sources[i]);
    node.source_steps.push_back(o.steps);
    prefix += o.steps;
  }
  if (n > 0) node.sources.push_back(sources.back());
  node.depth = n;
  node.id = n;
  return evaluate(space, train, cfg, policy, prefix, node, node_seed(seed, n)).node;
}

void check_cost_model_covers(const CostModel& model, const TaskSpace& space) {
  std::vector<std::string> missing;
  for (const auto& goal : space.lf().lf_domain.goals()) {
    if (!model.has_goal(goal)) missing.push_back(goal);
  }
  if (!missing.empty()) {
    throw Error(fmt::format(
        "the cost model prices goals {} but the task space also draws {}: fit it on fidelity "
        "evidence that covers every goal (the fidelity config's goals: leave it out for all)",
        fmt::join(model.goals, ", "), fmt::join(missing, ", ")));
  }
}

Json node_json(const SearchNode& n) {
  Json j = Json::object();
  j["id"] = n.id;
  j["parent"] = n.parent;
  j["depth"] = n.depth;
  j["score"] = n.score;
  j["reached"] = n.reached;
  j["target_success"] = n.target_success;
  j["in_beam"] = n.in_beam;
  j["target_steps"] = n.target_steps;
  j["source_steps"] = n.source_steps;
  j["sources"] = Json::array();
  for (const auto& t : n.sources) j["sources"].push_back(t);
  if (n.hf_cost) j["hf_cost"] = *n.hf_cost;  // priced only: an unpriced node's file is as it was
  return j;
}

SearchNode node_from_json(const Json& j) {
  SearchNode n;
  n.id = j.at("id").get<int>();
  n.parent = j.at("parent").get<int>();
  n.depth = j.at("depth").get<int>();
  n.score = j.at("score").get<long long>();
  n.reached = j.at("reached").get<bool>();
  n.target_success = j.at("target_success").get<double>();
  n.in_beam = j.at("in_beam").get<bool>();
  n.target_steps = j.at("target_steps").get<long long>();
  n.source_steps = j.at("source_steps").get<std::vector<long long>>();
  for (const auto& t : j.at("sources")) n.sources.push_back(oomdp::task_from_json(t));
  if (j.contains("hf_cost")) n.hf_cost = j.at("hf_cost").get<double>();
  if (n.sources.size() != n.source_steps.size() || static_cast<int>(n.sources.size()) != n.depth) {
    throw Error("search node " + std::to_string(n.id) + ": sources, source_steps and depth differ");
  }
  return n;
}

Json search_json(const SearchResult& r, const oomdp::Task& lf_target) {
  Json j = Json::object();
  j["fidelity"] = "lf";
  j["tasks"] = Json::array();
  Json steps = Json::array();
  for (std::size_t i = 0; i < r.best.sources.size(); ++i) {
    j["tasks"].push_back(r.best.sources[i]);
    steps.push_back(r.best.source_steps[i]);
  }
  j["tasks"].push_back(lf_target);
  steps.push_back(r.best.target_steps);
  j["steps"] = steps;
  j["score"] = r.best.score;
  j["reached"] = r.best.reached;
  if (r.best.hf_cost) {  // priced: the predicted HF steps, and whether it is the empty curriculum
    j["hf_cost"] = *r.best.hf_cost;
    j["no_curriculum"] = r.best.sources.empty();
  }
  j["search"] = Json::object();
  j["search"]["total_steps"] = r.total_steps;
  j["search"]["nodes"] = Json::array();
  for (const auto& n : r.history) j["search"]["nodes"].push_back(node_json(n));
  return j;
}

}  // namespace lfgen::curriculum
