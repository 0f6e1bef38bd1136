// DeclaredProgram's sharing: the envs the registry builds for one (declaration, task, options,
// layout, role) run one program, and any difference in these gives another.
#include "domains/declared/declared_program.h"

#include <gtest/gtest.h>

#include "base/files.h"
#include "domains/crafter/test_util.h"
#include "domains/declared/declared_env.h"
#include "env/registry.h"
#include "oomdp/spec.h"

namespace lfgen::domains::declared {
namespace {

oomdp::Spec crafter_spec() {
  const std::string path = std::string(LFGEN_SOURCE_DIR) + "/src/domains/crafter/crafter.yaml";
  return oomdp::parse_spec(read_file(path) + "\nlf_dynamics: declared/lf_dynamics.yaml\n", path);
}

const DeclaredProgram* program_of(const env::Env& e) {
  const auto* d = dynamic_cast<const DeclaredEnv*>(&e);
  return d == nullptr ? nullptr : d->program().get();
}

TEST(DeclaredProgram, OneBatchSharesOneProgram) {
  const oomdp::Spec spec = crafter_spec();
  const oomdp::Task task = crafter::testing::crafter_task("break", 6, 6, 2, 1, 0);
  const env::EnvOptions o = env::spec_env_options(spec, oomdp::Fidelity::kLow);
  const env::EnvRequest request{"declared_grid", task, o};
  std::vector<std::unique_ptr<env::Env>> batch;
  for (int i = 0; i < 4; ++i) batch.push_back(request.make());
  ASSERT_NE(program_of(*batch[0]), nullptr);
  for (const auto& e : batch) EXPECT_EQ(program_of(*e), program_of(*batch[0]));

  // Another task, role, option or layout: another program.
  const auto other_task =
      env::make_env("declared_grid", crafter::testing::crafter_task("break", 6, 6, 1, 1, 0), o);
  EXPECT_NE(program_of(*other_task), program_of(*batch[0]));
  env::EnvOptions source = o;
  source.role = env::TaskRole::kSource;
  EXPECT_NE(program_of(*env::make_env("declared_grid", task, source)), program_of(*batch[0]));
  env::EnvOptions longer = o;
  longer.values["max_steps"] = 7;
  const auto seven = env::make_env("declared_grid", task, longer);
  EXPECT_NE(program_of(*seven), program_of(*batch[0]));
  EXPECT_EQ(seven->max_episode_steps(), 7);
  std::vector<float> a(batch[0]->observation_space().flat_size()), b(a.size());
  batch[0]->reset(5, a);
  env::EnvOptions fixed = o;
  fixed.layout = batch[0]->layout_json();
  EXPECT_NE(program_of(*env::make_env("declared_grid", task, fixed)), program_of(*batch[0]));

  // A program outlives no env: once the batch is gone, a new env compiles afresh, and runs
  // the same episodes.
  const std::weak_ptr<const DeclaredProgram> was =
      dynamic_cast<const DeclaredEnv&>(*batch[0]).program();
  batch.clear();
  EXPECT_TRUE(was.expired());
  const auto again = request.make();
  again->reset(5, b);
  EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace lfgen::domains::declared
