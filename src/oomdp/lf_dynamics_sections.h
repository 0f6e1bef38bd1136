// The lf_dynamics reader, section by section (internal to lfgen::core: it exposes yaml-cpp).
// One DynamicsReader reads one declaration into an LfDynamics, in the order the sections depend
// on each other: the grid, the entities, the placement and the agent (lf_dynamics_reader.cc),
// then the actions (lf_dynamics_rules.cc), the observation and the goals
// (lf_dynamics_observation.cc), the rewards (lf_dynamics_rules.cc); last, the events raised
// against those rewarded. Every refusal is "FILE:LINE: lf_dynamics.KEY: problem; what is valid"
// (base/yaml_reader.h).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "base/yaml_reader.h"
#include "oomdp/domain.h"
#include "oomdp/lf_dynamics.h"

namespace lfgen::oomdp {

using yaml::Reader;

class DynamicsReader {
 public:
  DynamicsReader(const Reader& r, const Domain& domain) : r_(r), domain_(domain) {}

  // The declaration `root` (a mapping), every key checked.
  std::shared_ptr<const LfDynamics> read(const YAML::Node& root);

 private:
  // Shared by the sections (lf_dynamics_reader.cc): an expression, a class of the domain, an
  // integer in [lo, hi].
  Expr compile(const YAML::Node& n, const std::string& key, bool counters_allowed);
  const ObjectClass& known_class(const YAML::Node& n, const std::string& key);
  int small_int(const YAML::Node& n, const std::string& key, int lo, int hi);
  // A token named by `n` (its index), placed before the entity being read or (self_ok) that
  // entity itself, which is at index d_.entities.size().
  int earlier_token(const YAML::Node& n, const std::string& key, const DeclaredEntity* self);
  int counter_named(const std::string& name, const YAML::Node& n, const std::string& key);

  // lf_dynamics_reader.cc: the grid and what is placed on it.
  void read_grid(const YAML::Node& g);
  void read_entities(const YAML::Node& list);
  // An entity's placement keys: occupies, on, keeps_connected, optional, apart_from, otherwise,
  // falls.
  void read_entity_placement(const YAML::Node& e, const std::string& k, DeclaredEntity& ent);
  void read_placement(const YAML::Node& p);
  void read_agent(const YAML::Node& a);

  // lf_dynamics_rules.cc: actions, their rules and effects; rewards.
  void read_actions(const YAML::Node& acts);
  Effect read_effect(const YAML::Node& n, const std::string& key);
  int event_index(const std::string& name);
  void read_rewards(const YAML::Node& rw);
  // Every raised event has a reward and every rewarded event is raised; the effects' event
  // indices are renumbered into d_.events.
  void check_events();

  // lf_dynamics_observation.cc: the observation's blocks and the goals.
  void read_observation(const YAML::Node& obs);
  void read_goals(const YAML::Node& g);
  // {achieved: V, desired: V, match: [...], tolerance: T}; V is an entity (agent or a token: its
  // position) or a list of expressions in cells.
  GoalVectors read_goal_vectors(const YAML::Node& n, const std::string& k);

  const Reader& r_;
  const Domain& domain_;
  LfDynamics d_;
  std::vector<std::string> raised_;  // events named by effects, in order of first mention
  // Where each event of raised_ is first raised: the effect's node and key, and its action.
  struct RaisedAt {
    YAML::Node node;
    std::string key, action;
  };
  std::vector<RaisedAt> raised_at_;
  std::string action_;  // the action read_actions is reading
  std::vector<YAML::Node> event_nodes_;
  std::vector<std::string> options_;
  YAML::Node rewards_node_;
};

}  // namespace lfgen::oomdp
