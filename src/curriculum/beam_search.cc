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

// The seed a node of seed `node` trains its last source task with (the target's: derive 1).
std::uint64_t source_seed(std::uint64_t node) {
  return derive_seed(node, 0);
}

// Trains `sources.back()` from `start`, then the target; fills steps, reached and score (and,
// priced, hf_cost).
Evaluated evaluate(const TaskSpace& space, const Trainer& train, const BeamSearchConfig& cfg,
                   const PolicyBlob& start, long long prefix_steps, SearchNode node,
                   std::uint64_t seed) {
  Evaluated e;
  e.policy = start;
  if (!node.sources.empty()) {
    TrainOutcome src = train(start, node.sources.back(), cfg.source_budget, source_seed(seed));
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

// What a search folder's nodes depend on (its search.json): the config's settings, and with
// `pricing` the cost model and the HF source budget of a priced search.
Json search_id(const BeamSearchConfig& cfg, bool pricing) {
  Json id = Json::object();
  id["candidates"] = cfg.candidates;
  id["beam_width"] = cfg.beam_width;
  id["depth"] = cfg.depth;
  id["source_budget"] = cfg.source_budget;
  id["target_budget"] = cfg.target_budget;
  id["failure_penalty"] = cfg.failure_penalty;
  id["seed"] = cfg.seed;
  id["fingerprint"] = cfg.fingerprint;
  if (pricing && cfg.cost_model) {  // only then: an unpriced search's search.json is as it was
    id["cost_model"] = cost_model_json(*cfg.cost_model);
    id["hf_source_budget"] = cfg.hf_source_budget;
  }
  return id;
}

fs::path node_json_path(const fs::path& dir, int id) {
  return dir / fmt::format("node_{:05d}.json", id);
}
fs::path node_policy_path(const fs::path& dir, int id) {
  return dir / fmt::format("node_{:05d}.policy", id);
}

// Node `id` of the folder `dir`, if it was stored there, with its policy when that is kept.
std::optional<Evaluated> read_node(const fs::path& dir, int id) {
  const fs::path j = node_json_path(dir, id);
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
    const fs::path p = node_policy_path(dir, id);
    e.policy_missing = !fs::exists(p);
    if (!e.policy_missing) {
      try {  // a policy may be deleted while it is read (another search's, still running)
        e.policy = read_file(p.string());
      } catch (const Error&) {
        e.policy_missing = true;
      }
    }
  }
  return e;
}

// The folder of finished nodes (BeamSearchConfig::dir); inactive when dir is empty.
class NodeStore {
 public:
  explicit NodeStore(const BeamSearchConfig& cfg) : dir_(cfg.dir) {
    if (dir_.empty()) return;
    std::error_code ec;
    fs::create_directories(dir_, ec);
    if (ec) throw Error("cannot create search folder '" + dir_.string() + "': " + ec.message());
    const Json id = search_id(cfg, true);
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
    return read_node(dir_, id);
  }

  // Stores a finished node: its policy first (when it has one: a node taken from a shared
  // search may not), then its JSON (which marks it finished).
  void store(const Evaluated& e) const {
    if (!active()) return;
    if (e.node.depth > 0 && !e.policy_missing) {
      write_file_atomic(node_policy_path(dir_, e.node.id).string(), e.policy);
    }
    write_file_atomic(node_json_path(dir_, e.node.id).string(), node_json(e.node).dump() + "\n");
    kill_point("search_node");
  }

  void drop_policy(int id) const {
    if (!active()) return;
    std::error_code ec;
    fs::remove(node_policy_path(dir_, id), ec);
  }

 private:
  fs::path dir_;
};

// The nodes of another search (BeamSearchConfig::shared_dir), read only. Active when that
// folder's search.json equals this search's but for the pricing: then a node of the same id,
// parent and sources, whose parent equals the other search's too, was trained exactly as this
// search would train it (the same seeds, from the same policy), and is taken instead.
class SharedNodes {
 public:
  explicit SharedNodes(const BeamSearchConfig& cfg)
      : dir_(cfg.shared_dir), active_(!dir_.empty() && !why_not_shared(cfg)) {}

  // The other search's node that `pending` would be (its policy may be missing).
  std::optional<Evaluated> take(const SearchNode& pending) const {
    if (!active_) return std::nullopt;
    auto e = read_node(dir_, pending.id);
    if (!e || e->node.parent != pending.parent || e->node.sources != pending.sources) {
      return std::nullopt;
    }
    e->node.in_beam = false;
    e->node.hf_cost.reset();
    return e;
  }

  // Whether `n` (a node of this search) is the other search's node of the same id.
  bool same(const SearchNode& n) const {
    const auto e = take(n);
    return e && e->node.source_steps == n.source_steps && e->node.target_steps == n.target_steps &&
           e->node.reached == n.reached && e->node.target_success == n.target_success &&
           e->node.score == n.score;
  }

 private:
  fs::path dir_;
  bool active_ = false;
};

}  // namespace

std::optional<std::string> why_not_shared(const BeamSearchConfig& cfg) {
  const fs::path p = fs::path(cfg.shared_dir) / "search.json";
  if (!fs::exists(p)) return "holds no search (no " + quote(p.string()) + ")";
  Json other;
  try {
    other = parse_json(read_file(p.string()), quote(p.string()));
  } catch (const Error& e) {
    return std::string("holds a damaged search.json (") + e.what() + ")";
  }
  if (!other.is_object()) return std::string("holds a damaged search.json (not an object)");
  const Json mine = search_id(cfg, false);
  other.erase("cost_model");  // the pricing aside
  other.erase("hf_source_budget");
  if (other != mine) {
    return "holds a search made with other settings (" + describe_differences(other, mine) + ")";
  }
  return std::nullopt;
}

SearchResult beam_search(const TaskSpace& space, const Trainer& train,
                         const BeamSearchConfig& cfg) {
  if (cfg.candidates < 1 || cfg.beam_width < 1 || cfg.depth < 0) {
    throw Error("beam search needs candidates >= 1, width >= 1 and depth >= 0");
  }
  if (cfg.cost_model) check_cost_model_covers(*cfg.cost_model, space);
  const auto t0 = std::chrono::steady_clock::now();
  SearchResult result;
  const NodeStore store(cfg);
  const SharedNodes shared(cfg);
  auto log = [&](const SearchNode& n, bool from_shared) {
    if (!cfg.log) return;
    std::string tasks;
    for (const auto& t : n.sources) tasks += " | " + t.describe();
    const std::string hf = n.hf_cost ? fmt::format(" hf {:>10.0f}", *n.hf_cost) : std::string();
    cfg.log(fmt::format("node {:3d} depth {} parent {:3d} score {:>10d}{} {}{}{}", n.id, n.depth,
                        n.parent, n.score, hf, n.reached ? "reached" : "NOT reached", tasks,
                        from_shared ? " (shared)" : ""));
  };
  // A node of the shared search's, counted.
  auto count_shared = [&](const SearchNode& n) {
    ++result.shared_nodes;
    result.shared_steps += n.target_steps + (n.source_steps.empty() ? 0 : n.source_steps.back());
  };

  // The shared search's node that `pending` would be, priced as this search prices its own.
  auto take = [&](const SearchNode& pending) {
    auto e = shared.take(pending);
    if (e && cfg.cost_model) e->node.hf_cost = hf_cost(space, cfg, e->node);
    return e;
  };

  // Depth 0: the target alone, from a fresh policy.
  SearchNode root;
  root.id = 0;
  Evaluated root_eval;
  if (auto loaded = store.load(0)) {
    root_eval = std::move(*loaded);
  } else if (auto taken = take(root)) {
    root_eval = std::move(*taken);
    store.store(root_eval);
  } else {
    root_eval = evaluate(space, train, cfg, {}, 0, root, node_seed(cfg.seed, 0));
    store.store(root_eval);
  }
  const bool root_shared = shared.same(root_eval.node);
  if (root_shared) count_shared(root_eval.node);
  result.history.push_back(root_eval.node);
  log(root_eval.node, root_shared);

  struct BeamEntry {
    SearchNode node;
    PolicyBlob policy;
    long long prefix_steps = 0;
    bool policy_missing = false;
    bool shared = false;  // the shared search's node of the same id (SharedNodes)
  };
  std::vector<BeamEntry> beam{{root_eval.node, {}, 0, false, root_shared}};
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
    std::vector<char> from_shared(pending.size(), 0);  // equals the shared search's node
    std::vector<char> taken(pending.size(), 0);        // taken from it now, not yet stored
    std::vector<int> to_train;
    for (std::size_t i = 0; i < pending.size(); ++i) {
      const BeamEntry& parent = beam[parent_index[i]];
      if (auto loaded = store.load(pending[i].id)) {
        done[i] = std::move(*loaded);
        from_shared[i] = parent.shared && shared.same(done[i].node);
      } else if (auto t = parent.shared ? take(pending[i]) : std::nullopt) {
        done[i] = std::move(*t);
        from_shared[i] = taken[i] = 1;
      } else {
        if (parent.policy_missing) {
          throw Error(
              fmt::format("search folder '{}': node {} must be trained but the policy of "
                          "its parent, node {}, is gone: delete the folder to start again",
                          cfg.dir, pending[i].id, parent.node.id));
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
    const int kept = std::min(static_cast<int>(order.size()), cfg.beam_width);
    for (int r = 0; r < kept; ++r) done[order[r]].node.in_beam = true;
    // A taken node that enters the beam without its policy (the shared search deleted it) and
    // has children to come: its last source task is trained again, from its parent's policy
    // with its own seed, which gives the same policy (checked by its steps).
    std::vector<int> retrain;
    for (int r = 0; r < kept; ++r) {
      const int i = order[r];
      if (taken[i] && done[i].policy_missing && d < cfg.depth) retrain.push_back(i);
    }
    parallel_for(static_cast<int>(retrain.size()), cfg.jobs, [&](int k) {
      Evaluated& e = done[retrain[k]];
      const BeamEntry& parent = beam[parent_index[retrain[k]]];
      TrainOutcome src = train(parent.policy, e.node.sources.back(), cfg.source_budget,
                               source_seed(node_seed(cfg.seed, e.node.id)));
      if (src.steps != e.node.source_steps.back()) {
        throw Error(fmt::format(
            "shared search folder '{}': node {}'s source task took {} steps again where it "
            "took {} there: the two searches do not train alike (another build or agent?); "
            "search without it",
            cfg.shared_dir, e.node.id, src.steps, e.node.source_steps.back()));
      }
      e.policy = std::move(src.policy);
      e.policy_missing = false;
    });
    std::vector<BeamEntry> next;
    for (int r = 0; r < kept; ++r) {
      const int i = order[r];
      Evaluated& e = done[i];
      long long prefix = 0;
      for (long long st : e.node.source_steps) prefix += st;
      next.push_back({e.node, e.policy, prefix, e.policy_missing, from_shared[i] != 0});
    }
    for (std::size_t i = 0; i < done.size(); ++i) {
      Evaluated& e = done[i];
      if (taken[i]) {
        SearchNode stored = e.node;  // as a trained node is stored: before the beam was chosen
        stored.in_beam = false;
        store.store({stored, e.policy, e.policy_missing});
      }
      if (!e.node.in_beam) store.drop_policy(e.node.id);
      if (from_shared[i]) count_shared(e.node);
      result.history.push_back(e.node);
      log(e.node, from_shared[i] != 0);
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
        train(policy, sources[i], cfg.source_budget, source_seed(node_seed(seed, i + 1)));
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
