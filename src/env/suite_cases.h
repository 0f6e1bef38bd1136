// Test helper: the cases the shared env suite runs. Every spec shipped under src/domains/ names
// an env per fidelity; each such env is run on its fidelity's target task (LF: LF_Gen's) and on
// a few random tasks drawn from that fidelity's ranges which meet their goal's requirements
// and which the env can build. A registered env
// that no shipped spec names has no case (the suite fails on it). A domain that ships its LF
// env as a declaration too (DOMAIN/declared/lf_dynamics.yaml, docs/lf_dynamics.md) also has
// declared_grid cases: its spec with that declaration named, on the same kind of tasks.
#pragma once

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "base/random.h"
#include "env/registry.h"
#include "lfgen/lf_gen.h"
#include "oomdp/spec.h"

namespace lfgen::env::testing {

struct SuiteCase {
  std::string spec;  // file name, for messages
  std::string env;
  std::string fidelity;
  oomdp::Task task;
  EnvOptions options;  // the spec's env options for that fidelity
  std::string label() const { return env + " (" + spec + ") on " + task.describe(); }
  // How many steps a test loop of `n` steps takes on this env (fewer for expensive steps).
  int steps(int n) const { return Registry::global().get(env).expensive_steps ? n / 10 : n; }
};

// An action drawn uniformly from `s`: an index of a Discrete space, a point of a Box.
inline std::vector<float> random_action(const Space& s, Rng& rng) {
  if (s.is_discrete()) return {static_cast<float>(rng.below(s.n()))};
  std::vector<float> a(s.flat_size());
  for (int i = 0; i < s.flat_size(); ++i) a[i] = float(rng.uniform(s.low()[i], s.high()[i]));
  return a;
}

inline oomdp::Task random_task(const oomdp::Domain& domain, const oomdp::Task& like, Rng& rng) {
  std::vector<oomdp::Object> objects = like.objects();
  for (auto& o : objects) {
    const oomdp::ObjectClass& cls = domain.get_class(o.cls);
    for (auto& [name, value] : o.values) {
      const oomdp::Range& r = cls.find(name)->range;
      value = r.kind() == oomdp::Range::Kind::kContinuous
                  ? rng.uniform(r.lo(), r.hi())
                  : r.at(rng.below(static_cast<std::uint64_t>(r.cardinality())));
    }
  }
  const auto& goals = domain.goals();
  return oomdp::Task(goals[rng.below(goals.size())], std::move(objects));
}

inline std::vector<SuiteCase> suite_cases(int random_tasks = 3) {
  namespace fs = std::filesystem;
  std::vector<SuiteCase> cases;
  std::vector<fs::path> specs;
  for (const auto& dir : fs::directory_iterator(fs::path(LFGEN_SOURCE_DIR) / "src/domains")) {
    if (!dir.is_directory()) continue;
    for (const auto& f : fs::directory_iterator(dir.path())) {
      if (f.path().extension() == ".yaml") specs.push_back(f.path());
    }
  }
  std::sort(specs.begin(), specs.end());
  // The target task and `random_tasks` random ones of one spec's fidelity on env `name`.
  auto add = [&](const oomdp::Spec& spec, const LfGenResult& gen, const std::string& label,
                 const std::string& name, const char* fid) {
    const bool lf = std::string(fid) == "lf";
    const oomdp::Domain& domain = lf ? gen.lf_domain : spec.domain;
    const oomdp::Task& target = lf ? gen.lf_target : spec.target;
    const EnvOptions options = spec_env_options(spec, oomdp::parse_fidelity(fid));
    cases.push_back({label, name, fid, target, options});
    Rng rng(derive_seed(42, cases.size()));
    for (int i = 0, tries = 0; i < random_tasks && tries < 200; ++tries) {
      oomdp::Task t = random_task(domain, target, rng);
      // Only tasks a curriculum could draw: the goal's requirements hold (in HF units).
      if (!spec.curriculum.meets_requirements(lf ? gen.to_hf(t) : t)) continue;
      if (!can_build(name, t, options)) continue;
      // Nor a task whose goal holds before any action (the task space leaves it out).
      if (goal_holds_at_reset(name, t, options)) continue;
      cases.push_back({label, name, fid, std::move(t), options});
      ++i;
    }
  };
  for (const auto& path : specs) {
    const oomdp::Spec spec = oomdp::load_spec(path.string());
    const LfGenResult gen = lf_gen(spec);
    for (const char* fid : {"lf", "hf"}) {
      auto it = spec.domain.envs().find(fid);
      if (it == spec.domain.envs().end() || !Registry::global().contains(it->second)) continue;
      add(spec, gen, path.filename().string(), it->second, fid);
    }
    const fs::path declared = path.parent_path() / "declared" / "lf_dynamics.yaml";
    if (!spec.lf_dynamics && fs::is_regular_file(declared)) {
      std::ifstream in(path);
      const std::string text((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
      const oomdp::Spec with =
          oomdp::parse_spec(text + "\nlf_dynamics: declared/lf_dynamics.yaml\n", path.string());
      add(with, lf_gen(with), path.filename().string() + " + declared/lf_dynamics.yaml",
          "declared_grid", "lf");
    }
  }
  return cases;
}

}  // namespace lfgen::env::testing
