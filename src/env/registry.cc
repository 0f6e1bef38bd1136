#include "env/registry.h"

#include <mutex>
#include <shared_mutex>
#include <utility>

#include "base/error.h"
#include "base/quote.h"

namespace lfgen::env {
namespace {

// Guards every registry's map: entries are added while other threads may read (a Python env
// registered while a run trains). One for all registries, so that the header stays as it was.
std::shared_mutex& registry_mutex() {
  static std::shared_mutex mu;
  return mu;
}

}  // namespace

Registry& Registry::global() {
  // Built on first use (thread-safe static initialisation), never torn down before its users.
  // Domains add their envs from their own static initialisers (src/domains/CMakeLists.txt).
  static auto* registry = new Registry;
  return *registry;
}

void Registry::add(EnvInfo info) {
  LFGEN_CHECK(info.make);
  if (!info.can_build) {
    info.can_build = [make = info.make](const oomdp::Task& task, const EnvOptions& options,
                                        std::string* why) {
      try {
        make(task, options);
        return true;
      } catch (const Error& e) {
        if (why) *why = e.what();
        return false;
      }
    };
  }
  std::string name = info.name;
  std::unique_lock lock(registry_mutex());
  if (envs_.count(name)) throw Error("an env named '" + name + "' is already registered");
  envs_.emplace(std::move(name), std::move(info));
}

const EnvInfo& Registry::get(const std::string& name) const {
  std::shared_lock lock(registry_mutex());
  auto it = envs_.find(name);
  if (it == envs_.end()) {
    lock.unlock();
    throw Error("unknown env " + quote(name) +
                "; registered envs: " + join(names(), JoinNames::kRaw, "(none)"));
  }
  return it->second;
}

bool Registry::contains(const std::string& name) const {
  std::shared_lock lock(registry_mutex());
  return envs_.count(name) > 0;
}

std::vector<std::string> Registry::names() const {
  std::vector<std::string> out;
  std::shared_lock lock(registry_mutex());
  for (const auto& kv : envs_) out.push_back(kv.first);
  return out;
}

bool goal_holds_at_reset(const std::string& name, const oomdp::Task& task,
                         const EnvOptions& options) {
  const EnvInfo& info = Registry::global().get(name);
  return info.goal_holds_at_reset && info.goal_holds_at_reset(task, options);
}

std::unique_ptr<Env> make_env(const std::string& name, const oomdp::Task& task,
                              const EnvOptions& options) {
  return Registry::global().get(name).make(task, options);
}

bool can_build(const std::string& name, const oomdp::Task& task, const EnvOptions& options,
               std::string* why) {
  return Registry::global().get(name).can_build(task, options, why);
}

std::map<std::string, double> resolve_options(const EnvInfo& info, const EnvOptions& options) {
  std::map<std::string, double> out;
  for (const auto& o : info.options) out[o.name] = o.default_value;
  for (const auto& [name, value] : options.values) {
    if (!out.count(name)) {
      std::vector<std::string> valid;
      for (const auto& o : info.options) valid.push_back(o.name);
      throw Error("env '" + info.name + "' has no option " + quote(name) +
                  "; valid options: " + join(valid, JoinNames::kRaw, "(none)"));
    }
    out[name] = value;
  }
  return out;
}

Json options_json(const EnvInfo& info, const EnvOptions& options) {
  Json out = Json::object();
  for (const auto& [k, v] : options.values) out[k] = v;
  if (info.role_shapes_rewards) out["source_task"] = options.role == TaskRole::kSource ? 1.0 : 0.0;
  return out;
}

std::vector<EnvRequest> curriculum_requests(const std::string& env,
                                            const std::vector<oomdp::Task>& tasks,
                                            const EnvOptions& options) {
  std::vector<EnvRequest> out;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    out.push_back({env, tasks[i], options});
    out.back().options.role = i + 1 < tasks.size() ? TaskRole::kSource : TaskRole::kTarget;
  }
  return out;
}

std::unique_ptr<Env> EnvRequest::make() const {
  return make_env(env, task, options);
}

Json EnvRequest::to_json() const {
  return Json{{"env", env},
              {"task", task},
              {"options", options_json(Registry::global().get(env), options)},
              {"layout", options.layout}};
}

EnvOptions spec_env_options(const oomdp::Spec& spec, oomdp::Fidelity f) {
  EnvOptions o;
  if (auto it = spec.env_options.find(oomdp::fidelity_name(f)); it != spec.env_options.end()) {
    o.values = it->second;
  }
  if (f == oomdp::Fidelity::kLow) o.dynamics = spec.lf_dynamics;
  return o;
}

}  // namespace lfgen::env
