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
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>  // BeamSearchConfig holds a Json

#include "base/json.h"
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
};

struct SearchResult {
  SearchNode best;
  std::vector<SearchNode> history;  // every evaluated node, in evaluation order (root first)
  long long total_steps = 0;        // LF steps the whole search used
  double wall_seconds = 0.0;
};

SearchResult beam_search(const TaskSpace& space, const Trainer& train,
                         const BeamSearchConfig& config);

// Scores a fixed curriculum (`sources`, then the target) the way beam_search scores a node: its
// i-th source task and then the target are trained with the seeds beam_search gives a chain of
// nodes, so the empty curriculum scores exactly as the search's root for the same seed.
SearchNode score_curriculum(const TaskSpace& space, const Trainer& train,
                            const std::vector<oomdp::Task>& sources, const BeamSearchConfig& config,
                            std::uint64_t seed);

// Whether node `a` ranks before `b` in the search (reached first; among the unreached the higher
// target success; then the lower score; then the earlier node): the order that picks the beam
// and the result, and the HF race's order of LF candidates (experiment/race.h).
bool ranks_before(const SearchNode& a, const SearchNode& b);

Json node_json(const SearchNode& n);
SearchNode node_from_json(const Json& j);  // throws lfgen::Error on a malformed node
Json search_json(const SearchResult& r, const oomdp::Task& lf_target);

}  // namespace lfgen::curriculum
