#include "curriculum/beam_search.h"

#include <algorithm>
#include <chrono>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/parallel.h"
#include "base/random.h"

namespace lfgen::curriculum {

namespace {

struct Evaluated {
  SearchNode node;
  PolicyBlob policy;  // after the last source task
};

// Trains `sources.back()` from `start`, then the target; fills steps, reached and score.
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

std::uint64_t node_seed(std::uint64_t seed, int id) {
  return derive_seed(seed, 1000003ULL * id + 17);
}

}  // namespace

SearchResult beam_search(const TaskSpace& space, const Trainer& train,
                         const BeamSearchConfig& cfg) {
  if (cfg.candidates < 1 || cfg.beam_width < 1 || cfg.depth < 0) {
    throw Error("beam search needs candidates >= 1, width >= 1 and depth >= 0");
  }
  const auto t0 = std::chrono::steady_clock::now();
  SearchResult result;
  auto log = [&](const SearchNode& n) {
    if (!cfg.log) return;
    std::string tasks;
    for (const auto& t : n.sources) tasks += " | " + t.describe();
    cfg.log(fmt::format("node {:3d} depth {} parent {:3d} score {:>10d} {}{}", n.id, n.depth,
                        n.parent, n.score, n.reached ? "reached" : "NOT reached", tasks));
  };

  // Depth 0: the target alone, from a fresh policy.
  SearchNode root;
  root.id = 0;
  Evaluated root_eval = evaluate(space, train, cfg, {}, 0, root, node_seed(cfg.seed, 0));
  result.history.push_back(root_eval.node);
  log(root_eval.node);

  struct BeamEntry {
    SearchNode node;
    PolicyBlob policy;
    long long prefix_steps = 0;
  };
  std::vector<BeamEntry> beam{{root_eval.node, {}, 0}};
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
    parallel_for(static_cast<int>(pending.size()), cfg.jobs, [&](int i) {
      const BeamEntry& parent = beam[parent_index[i]];
      done[i] = evaluate(space, train, cfg, parent.policy, parent.prefix_steps, pending[i],
                         node_seed(cfg.seed, pending[i].id));
    });
    std::vector<int> order(done.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::sort(order.begin(), order.end(),
              [&](int a, int b) { return better(done[a].node, done[b].node); });
    std::vector<BeamEntry> next;
    for (int i = 0;
         i < static_cast<int>(order.size()) && static_cast<int>(next.size()) < cfg.beam_width;
         ++i) {
      Evaluated& e = done[order[i]];
      e.node.in_beam = true;
      long long prefix = 0;
      for (long long s : e.node.source_steps) prefix += s;
      next.push_back({e.node, e.policy, prefix});
    }
    for (auto& e : done) {
      result.history.push_back(e.node);
      log(e.node);
    }
    beam = std::move(next);
  }

  result.best = result.history.front();
  for (const auto& n : result.history) {
    if (better(n, result.best)) result.best = n;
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
  PolicyBlob policy;
  SearchNode node;
  long long prefix = 0;
  for (std::size_t i = 0; i < sources.size(); ++i) {
    TrainOutcome o = train(policy, sources[i], cfg.source_budget, derive_seed(seed, 2 * i + 10));
    policy = std::move(o.policy);
    node.sources.push_back(sources[i]);
    node.source_steps.push_back(o.steps);
    prefix += o.steps;
  }
  node.depth = static_cast<int>(sources.size());
  const TrainOutcome tgt =
      train(policy, space.lf_target(), cfg.target_budget, derive_seed(seed, 1));
  node.target_steps = tgt.steps;
  node.reached = tgt.reached;
  node.target_success = tgt.success_rate;
  node.score = prefix + tgt.steps +
               (tgt.reached ? 0 : (cfg.target_budget - tgt.steps) + cfg.failure_penalty);
  return node;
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
  return j;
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
  j["search"] = Json::object();
  j["search"]["total_steps"] = r.total_steps;
  j["search"]["nodes"] = Json::array();
  for (const auto& n : r.history) j["search"]["nodes"].push_back(node_json(n));
  return j;
}

}  // namespace lfgen::curriculum
