// The env registry: envs register by name ("crafter_grid", "crafter_turtlebot", ...) and are
// built from (task, options). A spec's `envs:` names which env serves each fidelity. The env
// layer knows no domain: each domain adds its envs to Registry::global() itself, at static
// initialisation, when the domains layer (lfgen::domains) is linked; adding a domain is one
// folder and one line in src/domains/CMakeLists.txt (see src/domains/template/).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>  // EnvOptions holds a Json by value

#include "base/json.h"
#include "env/env.h"
#include "oomdp/spec.h"
#include "oomdp/task.h"

namespace lfgen::env {

// What a task is to the run that trains on it. Some envs shape rewards only in a curriculum's
// source tasks (the crafter envs give a break bonus there, none in the target); an env built for
// one task alone is the target (the paper's rewards).
enum class TaskRole { kTarget, kSource };

// Options for building an env: numeric options by name (the spec's `env: {lf: {...}}` section,
// e.g. max_steps), an optional fixed layout (JSON, the form of Env::layout_json()) that
// replaces random placement in every episode, and the task's role.
struct EnvOptions {
  std::map<std::string, double> values;
  Json layout;  // null: random placement
  TaskRole role = TaskRole::kTarget;
  // The spec's declarative LF dynamics (oomdp/lf_dynamics.h), which the declared_grid env runs;
  // spec_env_options sets it for the LF env. Null: none (other envs ignore it).
  std::shared_ptr<const oomdp::LfDynamics> dynamics;
};

struct OptionInfo {
  std::string name;
  double default_value;
  std::string doc;
};

struct EnvInfo {
  std::string name;
  std::string doc;
  std::vector<OptionInfo> options;  // every option the env accepts, with its default
  // Builds an env for `task`; throws lfgen::Error when the task cannot be built (unknown goal,
  // value out of range, items that cannot be placed) or an option is unknown.
  std::function<std::unique_ptr<Env>(const oomdp::Task&, const EnvOptions&)> make;
  // Whether `task` can be built with these options; on false, `why` says why. Left empty,
  // Registry::add fills it in by trying `make` (an lfgen::Error means "cannot").
  std::function<bool(const oomdp::Task&, const EnvOptions&, std::string* why)> can_build;
  // Whether `task`'s goal holds before any action, whatever the layout (crafter: a break task
  // whose starting inventory already holds what it asks). Such a task ends at the first step
  // with success and teaches nothing, so the curriculum's task space leaves it out. Left empty:
  // never.
  std::function<bool(const oomdp::Task&, const EnvOptions&)> goal_holds_at_reset;
  // A step costs a physics engine's time (about 1e-4 s or more, not 1e-7): the shared env tests
  // take 10x fewer steps of such an env, to stay fast.
  bool expensive_steps = false;
  // The env's rewards depend on EnvOptions::role. Such an env's options are recorded (by
  // options_json) with the role as a 0/1 entry "source_task", the form run directories have
  // held since lfgen 0.1.
  bool role_shapes_rewards = false;
};

class Registry {
 public:
  // The process-wide registry, holding every built-in env.
  static Registry& global();

  // Throws lfgen::Error when the name is taken. Safe while other threads read the registry (a
  // Python env, lfgen.register_env, may be added while a run trains); an entry, once added, stays
  // where it is.
  void add(EnvInfo info);
  // Throws lfgen::Error naming the registered envs when `name` is unknown.
  const EnvInfo& get(const std::string& name) const;
  bool contains(const std::string& name) const;
  std::vector<std::string> names() const;

 private:
  std::map<std::string, EnvInfo> envs_;
};

// Builds env `name` for `task`. Throws lfgen::Error (unknown env, unknown option, bad task).
std::unique_ptr<Env> make_env(const std::string& name, const oomdp::Task& task,
                              const EnvOptions& options = {});
bool can_build(const std::string& name, const oomdp::Task& task, const EnvOptions& options = {},
               std::string* why = nullptr);
bool goal_holds_at_reset(const std::string& name, const oomdp::Task& task,
                         const EnvOptions& options = {});
// Checks option names against an env's declared options; throws lfgen::Error listing the valid
// ones. Fills in defaults: the result has a value for every declared option.
std::map<std::string, double> resolve_options(const EnvInfo& info, const EnvOptions& options);

// The spec's options (its `env:` section) for the env of fidelity f.
EnvOptions spec_env_options(const oomdp::Spec& spec, oomdp::Fidelity f);
// `options.values` as a JSON object, with "source_task" (the role, 0/1) for an env whose rewards
// depend on it: what run directories record.
Json options_json(const EnvInfo& info, const EnvOptions& options);

// One env build request: which registered env, for which task, with which options. What the
// experiment layers hand the trainer (as a factory of envs, rl::TrainTask) and record.
struct EnvRequest {
  std::string env;
  oomdp::Task task;
  EnvOptions options;

  // Builds the env (see make_env).
  std::unique_ptr<Env> make() const;
  // {"env", "task", "options" (options_json), "layout"}.
  Json to_json() const;
};

// A curriculum's build requests on one env: every task but the last is a source task, the last
// the target (what lfgen train --curriculum and the experiment's HF runs both train along).
std::vector<EnvRequest> curriculum_requests(const std::string& env,
                                            const std::vector<oomdp::Task>& tasks,
                                            const EnvOptions& options);

}  // namespace lfgen::env
