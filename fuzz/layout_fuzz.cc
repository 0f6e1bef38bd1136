// Fuzz target `layout`: a fixed layout (`--layout L.json`) for the crafter envs. The layout is
// parsed as the CLI parses it, then tried with both envs (crafter_grid, crafter_turtlebot) on
// two tasks each (the fidelity's target and a one-tree source task): the env is built with it,
// reset and stepped.
#include <nlohmann/json.hpp>

#include "base/json_parse.h"
#include "env/registry.h"
#include "fuzz/fuzz_target.h"

namespace lfgen::fuzz {
namespace {

void with_layout(const Json& layout, oomdp::Fidelity fid, bool small) {
  const Crafter& c = crafter();
  const bool lf = fid == oomdp::Fidelity::kLow;
  oomdp::Task task = lf ? c.lf.lf_target : c.spec.target;
  if (small) {
    task = task.with_value("trees", "count", 1)
               .with_value("rocks", "count", 0)
               .with_value("table", "count", 0)
               .with_goal("navigate");
  }
  env::EnvOptions options = env::spec_env_options(c.spec, fid);
  options.layout = layout;
  auto env = env::make_env(c.spec.domain.env_name(fid), task, options);
  std::vector<float> obs(static_cast<std::size_t>(env->observation_space().flat_size()));
  env->reset(1, obs);
  (void)env->layout_json().dump();
  for (int t = 0; t < 40; ++t) {
    const float action[1] = {static_cast<float>(t % 5)};
    const auto r = env->step(action, obs);
    if (r.terminated || r.truncated) env->reset(static_cast<std::uint64_t>(t), obs);
  }
  (void)env->state_json().dump();
}

void layout_target(std::string_view input) {
  refusal_allowed([&] {
    const Json layout = parse_json(input, "layout file 'layout.json'");
    for (auto fid : {oomdp::Fidelity::kLow, oomdp::Fidelity::kHigh}) {
      for (bool small : {false, true}) refusal_allowed([&] { with_layout(layout, fid, small); });
    }
  });
}

}  // namespace
}  // namespace lfgen::fuzz

LFGEN_FUZZ_TARGET("layout", lfgen::fuzz::layout_target)
