// The experiment config (YAML), `lfgen experiment CONFIG.yaml`. Every key is checked. Paths are
// relative to the config file.
//
//   spec: ../src/domains/crafter/crafter.yaml
//   seeds: 3                      # a count (seeds 0..N-1) or a list [0, 5, 9]
//   conditions: [scratch, lf_curriculum, lf_curriculum_noisy, handcrafted, random]
//                                 # (the default); also teacher_lf, teacher_uniform: one HF run
//                                 # whose episodes draw their task (the search's top sources
//                                 # and the target) by learning progress (rl/teacher.h)
//   lf_optimization: per_seed     # or once (one search, seed = the first seed, for all)
//   handcrafted: ../src/domains/crafter/handcrafted.json   # LF curriculum file
//   cost_model: ../results/fidelity/cost_model.json     # HF cost model (lfgen fidelity's
//                                 # cost_model.json, or a fidelity.json it is fitted from), for
//                                 # lf_priced: its own LF search, priced in predicted HF steps
//                                 # (curriculum/beam_search.h, "Priced search"), per seed as
//                                 # lf_optimization says; an empty result trains from scratch
//   noise_scale: 1.0              # multiplies the noisy mapping's sigma
//   lf:                           # the curriculum search in LF
//     algo: ppo                   # ppo | reinforce | her (her: Box actions and a goal env,
//                                 # e.g. pick-and-place's HF; its LF grid is Discrete: ppo)
//     agent: lf_agent.yaml        # optional agent file (rl/config.h); else the defaults
//     beam: {candidates: 15, width: 4, depth: 3}   # default: the spec's curriculum.beam
//     source_steps: 200000        # budget per source task; default: the spec's
//     target_steps: 1000000
//   race: {candidates: 3, rung_steps: 50000, eta: 2}   # lf_raced (experiment/race.h): the LF
//                                 # search's best `candidates` curricula and scratch raced in HF,
//                                 # rungs of rung_steps * eta^i HF steps (a multiple of the HF
//                                 # agent's batch), the best 1 / eta kept
//   hf:                           # the HF runs, one per (condition, seed)
//     algo: ppo
//     agent: hf_agent.yaml
//     source_steps: 2000000       # budget per HF source task (each stops at the threshold)
//     target_steps: 5000000       # HF steps every condition's run covers, source steps
//                                 # included: the target trains for this less its offset
//     stop_at_threshold: false    # true: the target stops when the criterion holds
//     eval: {every: 125000, episodes: 32}   # evaluations of the target's policy (default:
//                                 # 40 over target_steps, 32 episodes per mode)
//   teacher:                      # the teacher conditions (experiment/teacher_plan.h)
//     sources: 3                  # m: the LF search's top m source tasks, drawn with the target
//     window: 40                  # episodes per task in its learning-progress slope
//     epsilon: 0.2                # share of uniform draws (the exploration floor)
//     cap: 1000000                # most HF steps of any source task (0: none); default:
//                                 # hf.source_steps (2M when unset)
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "base/enum_table.h"
#include "base/json.h"
#include "experiment/race_config.h"
#include "experiment/stage_config.h"

namespace lfgen::experiment {

enum class Condition {
  kScratch,
  kLfCurriculum,
  kLfCurriculumNoisy,
  kHandcrafted,
  kRandom,
  kLfRaced,
  kLfPriced,
  kTeacherLf,
  kTeacherUniform,
};
// Every condition, in the order a config without `conditions` runs them (the paper's five).
inline constexpr EnumTable<Condition, 9> kConditions{
    "condition",
    {{{Condition::kScratch, "scratch"},
      {Condition::kLfCurriculum, "lf_curriculum"},
      {Condition::kLfCurriculumNoisy, "lf_curriculum_noisy"},
      {Condition::kHandcrafted, "handcrafted"},
      {Condition::kRandom, "random"},
      {Condition::kLfRaced, "lf_raced"},
      {Condition::kLfPriced, "lf_priced"},
      {Condition::kTeacherLf, "teacher_lf"},
      {Condition::kTeacherUniform, "teacher_uniform"}}}};
// The conditions a config without `conditions` runs.
inline constexpr int kPaperConditions = 5;
// Whether a condition is an HF teacher run (one run over the search's top sources and the target).
inline bool is_teacher(Condition c) {
  return c == Condition::kTeacherLf || c == Condition::kTeacherUniform;
}
constexpr const auto& table_of(Condition) {
  return kConditions;
}
inline const char* condition_name(Condition c) {
  return kConditions.name(c);
}
// Throws lfgen::Error naming the valid conditions.
inline Condition parse_condition(const std::string& s) {
  return kConditions.parse(s);
}

// The teacher conditions' keys (`teacher:`, see above).
struct TeacherKeys {
  int sources = 3;               // m
  int window = 40;               // episodes
  double epsilon = 0.2;          // share of uniform draws
  std::optional<long long> cap;  // HF steps per source task; unset: hf.source_steps or 2M

  Json to_json() const;
};

struct ExperimentConfig {
  std::string path;  // the config file
  std::string spec;  // resolved against the config's folder
  std::vector<std::uint64_t> seeds;
  std::vector<Condition> conditions;
  bool optimize_once = false;
  std::string handcrafted;
  std::string cost_model;  // the lf_priced condition's cost_model.json ("" when not given)
  double noise_scale = 1.0;
  StageConfig lf;   // algo, agent, beam, source_steps, target_steps (stage_config.h)
  StageConfig hf;   // algo, agent, source_steps, target_steps, stop_at_threshold, eval
  RaceConfig race;  // the lf_raced condition's race (experiment/race.h)
  // Set when the config lists a teacher condition or has a `teacher:` section (config.json
  // holds it only then).
  std::optional<TeacherKeys> teacher;

  bool has(Condition c) const;

  Json to_json() const;
};

// Most seeds an experiment runs (each one is a search and a run per condition).
inline constexpr int kMaxSeeds = 10000;

// Reads and checks an experiment config. Throws lfgen::Error (file:line: key: problem; what is
// valid): an unknown key, a value of the wrong type or out of its range (step budgets and the
// beam within the spec's limits, oomdp/spec.h), a seed or condition listed twice, lf_priced
// without a cost_model.
ExperimentConfig load_experiment_config(const std::string& path);
// The same from YAML text; `path` stands for the file in messages and is the folder relative
// paths are resolved against. The fuzz target fuzz/experiment_config_fuzz.cc calls this.
ExperimentConfig parse_experiment_config(const std::string& yaml_text, const std::string& path);

}  // namespace lfgen::experiment
