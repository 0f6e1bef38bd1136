#include "curriculum/schema_transfer.h"

#include <cmath>

#include <fmt/format.h>

#include "base/error.h"
#include "base/quote.h"
#include "env/registry.h"

namespace lfgen::curriculum {

oomdp::Task noisy_task(const oomdp::Task& exact_hf, const oomdp::Spec& spec, double scale, Rng& rng,
                       const HfBuildable& buildable, int max_tries) {
  for (int attempt = 0; attempt < max_tries; ++attempt) {
    std::vector<oomdp::Object> objects = exact_hf.objects();
    for (auto& o : objects) {
      const auto& cls = spec.domain.get_class(o.cls);
      for (auto& [param, v] : o.values) {
        const auto& range = cls.find(param)->range;
        const double sigma = scale * (range.hi() - range.lo()) / 6.0;
        // clamp() clips into the range and, for integer and discrete ranges, rounds to a member.
        v = range.clamp(v + sigma * rng.normal());
      }
    }
    oomdp::Task t(exact_hf.goal(), std::move(objects));
    if (spec.curriculum.meets_requirements(t) && (!buildable || buildable(t))) return t;
  }
  throw Error(
      fmt::format("no noisy version of task '{}' meets its goal's requirements in {} draws; "
                  "lower --noise-scale",
                  exact_hf.describe(), max_tries));
}

Curriculum transfer(const Curriculum& lf, const oomdp::Spec& spec, const LfGenResult& lf_gen,
                    const NoiseConfig& noise, const HfBuildable& buildable) {
  if (lf.tasks.empty()) throw Error("the curriculum is empty: it needs at least the target task");
  if (const std::string why = fidelity_problem(lf, oomdp::Fidelity::kLow); !why.empty()) {
    throw Error("the curriculum cannot be transferred: " + why +
                "; transfer maps an LF curriculum (lfgen optimize's curriculum.json) to HF");
  }
  // The last task becomes the HF target whatever it is: it must be the LF target, which the
  // mapping takes there, not a task the HF curriculum would silently drop.
  const std::size_t last = lf.tasks.size();
  lf.tasks.back().validate(lf_gen.lf_domain, fmt::format("LF curriculum task {} (the last)", last));
  if (!(lf.tasks.back() == lf_gen.lf_target)) {
    throw Error(fmt::format(
        "LF curriculum task {} (the last) is {}, not the LF target task {}: a curriculum ends on "
        "the target (lfgen generate prints it), which transfer maps to the HF target",
        last, escape(lf.tasks.back().describe(), 300), escape(lf_gen.lf_target.describe(), 300)));
  }
  Curriculum hf;
  hf.fidelity = "hf";
  Rng rng(noise.seed);
  for (std::size_t i = 0; i + 1 < lf.tasks.size(); ++i) {
    lf.tasks[i].validate(lf_gen.lf_domain, fmt::format("LF curriculum task {}", i + 1));
    const oomdp::Task exact = lf_gen.to_hf(lf.tasks[i]);
    hf.tasks.push_back(noise.enabled
                           ? noisy_task(exact, spec, noise.scale, rng, buildable, noise.max_tries)
                           : exact);
  }
  hf.tasks.push_back(spec.target);
  return hf;
}

HfBuildable hf_buildable(const oomdp::Spec& spec) {
  // A domain without an HF env (envs: {lf: ...} only) has nothing to check its HF tasks with.
  const auto it = spec.domain.envs().find("hf");
  if (it == spec.domain.envs().end() || !env::Registry::global().contains(it->second)) return {};
  const std::string hf_env = it->second;
  const env::EnvOptions opts = env::spec_env_options(spec, oomdp::Fidelity::kHigh);
  return [hf_env, opts](const oomdp::Task& t) { return env::can_build(hf_env, t, opts); };
}

Json transfer_document(const Curriculum& lf, const oomdp::Spec& spec, const LfGenResult& lf_gen,
                       const NoiseConfig& noise) {
  Json doc = curriculum_json(transfer(lf, spec, lf_gen, noise, hf_buildable(spec)));
  doc["noise"] = noise.enabled ? Json{{"scale", noise.scale}, {"seed", noise.seed}} : Json(nullptr);
  return doc;
}

}  // namespace lfgen::curriculum
