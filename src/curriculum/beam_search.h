// ACuTE's beam search over LF curricula (Shukla et al., 2022; DOMAINS.md, "Curriculum facts").
//
// The root is the empty curriculum. At each depth, every beam node draws `candidates` random
// source tasks that may follow its prefix; each candidate is trained from the node's policy
// until its stop criterion or its budget, and from there the target task is trained on until
// the stop criterion. A candidate's score is the total LF steps: the prefix's source steps, its
// own, and the target's (fewest wins); a candidate whose target training never reaches the
// threshold scores the whole budget plus a penalty and ranks last; among such candidates, the
// one whose target success rate got highest ranks first (it guides the search when the target
// is out of reach from most prefixes, as crafter's LF target is from scratch). The best
// `beam_width` children form the next beam and keep their policies (after the source task, before
// the target), which their own children start from. Depth 0 — the target alone — is scored too; the
// result is the best node found at any depth.
//
// The search is independent of RL: it calls a Trainer, which a test can fake. Candidates are
// trained in parallel on `jobs` threads; every candidate's seed is derived from (seed, node id),
// and a child trained from its parent's policy samples from its own seed (the trainer reseeds
// the policy's random stream), so the result for a seed is the same whatever the number of jobs.
//
// Resume: with `dir` set, each node's result (node_ID.json, and the policy it hands to its
// children, node_ID.policy) is written there as soon as it is trained; a search run again on the
// same folder loads the nodes it finds instead of training them and ends as an uninterrupted
// search would have. Policies of nodes that did not enter the beam are deleted once their depth
// is done, and every policy once the search has finished.
//
// Priced search (issue 38; BeamSearchConfig::cost_model set): every node is scored by its
// predicted HF cost (SearchNode::hf_cost, curriculum/cost_model.h): the sum over its source tasks
// of each one's predicted HF steps (from its LF steps, censored when it used its whole LF
// budget, after the sources before it; capped at hf_source_budget, which the HF run stops each
// source at) plus the target's predicted HF steps after them (from its LF steps after them,
// censored when it never reached the LF threshold). The priced order:
//   1. the root (the target from scratch) and every node whose target reached the LF threshold,
//      by predicted HF cost, fewest first. The root is always a candidate, so the result can be
//      the empty curriculum ("no curriculum pays here"): HF can always train the target from
//      scratch. Where LF never reached the target from scratch, its prediction starts from the
//      LF budget, a lower bound (the model's lf_censored term prices that), so a curriculum must
//      beat scratch's priced cost, not its cost in LF;
//   2. then the other nodes, as the unpriced order ranks nodes that did not reach the target:
//      highest target success first, then predicted HF cost.
// Ties go to the earlier node. The beam at each depth keeps the best children in this order. An
// unpriced search (no cost model) is exactly the search described above: its nodes, its node
// files and its result do not change. A priced search's folder records the cost model (a folder
// made with another model, or with none, is refused).
//
// Shared nodes (BeamSearchConfig::shared_dir): a priced search and an unpriced one of the same
// seed and settings draw the same root and depth-1 nodes, and the same deeper ones wherever
// their beams agree. Given the other search's folder, a search takes each node found there with
// the same id, parent and sources, under a parent that is itself the other search's, instead of
// training it (and prices it with its own model). Such a node that enters the beam without its
// policy (deleted there once its depth was done) has its last source task trained again from
// its parent's policy with its own seed, which must take the same steps. The result is the one
// the search would reach alone, bit for bit; only the training is saved. The other folder is
// used only when its search.json equals this search's but for the pricing, and is never written.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>  // BeamSearchConfig holds a Json

#include "base/json.h"
#include "curriculum/cost_model.h"
#include "curriculum/task_space.h"
#include "oomdp/task.h"

namespace lfgen::curriculum {

// A policy as the trainer serialises it (the agent's state as a finished run keeps it,
// rl::Agent::save_final_state: weights, reward statistics and the optimiser's moments, which
// the next task's begin_task resets; no off-policy replay, which it clears); empty means a
// fresh policy.
using PolicyBlob = std::string;

struct TrainOutcome {
  PolicyBlob policy;          // the policy after training
  long long steps = 0;        // env steps used
  bool reached = false;       // the stop criterion held before the budget ran out
  double success_rate = 0.0;  // success rate over the last episodes when training stopped
};

// Trains `start` (empty: a fresh network) on `task` for at most `budget` env steps. Must be
// safe to call from several threads at once and deterministic in `seed`.
using Trainer = std::function<TrainOutcome(const PolicyBlob& start, const oomdp::Task& task,
                                           long long budget, std::uint64_t seed)>;

struct BeamSearchConfig {
  int candidates = 15;
  int beam_width = 4;
  int depth = 3;
  long long source_budget = 200'000;
  long long target_budget = 1'000'000;
  // Added to the score of a candidate whose target training never reached the threshold.
  long long failure_penalty = 1'000'000;
  int jobs = 1;
  std::uint64_t seed = 0;
  std::string dir;  // where finished nodes are kept (see Resume above); empty: nowhere
  // What else the nodes depend on (the trainer's agent and criterion, the spec): stored in
  // dir/search.json with the fields above; a folder made with other values is refused.
  Json fingerprint = Json::object();
  // Called after each evaluated node (from the searching thread), for logs.
  std::function<void(const std::string& line)> log;
  // The priced search (above): the HF cost model, and the HF budget of each source task (0: its
  // predicted HF steps uncapped). Null: the unpriced search.
  std::shared_ptr<const CostModel> cost_model;
  long long hf_source_budget = 0;
  // Another search's folder (its `dir`) whose nodes this one takes (Shared nodes, above); empty:
  // none. Not part of search.json: the nodes are the same with it or without.
  std::string shared_dir;
};

// One evaluated node of the search.
struct SearchNode {
  int id = 0;
  int parent = -1;                      // id of the parent node (the root, id 0, has -1)
  int depth = 0;                        // number of source tasks
  std::vector<oomdp::Task> sources;     // the curriculum's source tasks, in order
  std::vector<long long> source_steps;  // steps spent on each source task
  long long target_steps = 0;
  bool reached = false;         // the target reached the threshold
  double target_success = 0.0;  // the target's final success rate (ranks unreached nodes)
  long long score = 0;          // total LF steps (+ penalty when not reached)
  bool in_beam = false;         // kept in the beam for the next depth
  // Predicted HF steps of the curriculum (sources + target; priced search only, else nullopt).
  std::optional<double> hf_cost;
};

struct SearchResult {
  SearchNode best;
  std::vector<SearchNode> history;  // every evaluated node, in evaluation order (root first)
  long long total_steps = 0;        // LF steps the whole search used
  double wall_seconds = 0.0;
  // Nodes of history that are the shared search's (shared_dir), and their LF steps (source and
  // target; counted in total_steps, as a search alone would train them): what sharing saved,
  // but for the beam's source tasks trained again.
  int shared_nodes = 0;
  long long shared_steps = 0;
};

// Throws lfgen::Error, before any training, when a priced search's cost model has no term for
// a goal of the task space (the spec's LF goals).
SearchResult beam_search(const TaskSpace& space, const Trainer& train,
                         const BeamSearchConfig& config);

// Throws lfgen::Error naming the goals of `space` that `model` cannot price, and the way out.
void check_cost_model_covers(const CostModel& model, const TaskSpace& space);

// Scores a fixed curriculum (`sources`, then the target) the way beam_search scores a node: its
// i-th source task and then the target are trained with the seeds beam_search gives a chain of
// nodes, so the empty curriculum scores exactly as the search's root for the same seed.
SearchNode score_curriculum(const TaskSpace& space, const Trainer& train,
                            const std::vector<oomdp::Task>& sources, const BeamSearchConfig& config,
                            std::uint64_t seed);

// Whether the nodes of config.shared_dir can be taken by a search of `config` (Shared nodes,
// above): nullopt if so, else why not (no search there, a damaged one, or other settings, each
// difference named). beam_search itself takes none from such a folder.
std::optional<std::string> why_not_shared(const BeamSearchConfig& config);

// Whether node `a` ranks before `b` in the search (reached first; among the unreached the higher
// target success; then the lower score; then the earlier node): the order that picks the beam
// and the result, and the HF race's order of LF candidates (experiment/race.h). Two nodes of a
// priced search (both with hf_cost) are ranked in the priced order instead (above).
bool ranks_before(const SearchNode& a, const SearchNode& b);

Json node_json(const SearchNode& n);
SearchNode node_from_json(const Json& j);  // throws lfgen::Error on a malformed node
Json search_json(const SearchResult& r, const oomdp::Task& lf_target);

}  // namespace lfgen::curriculum
