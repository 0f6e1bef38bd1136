// The teacher conditions' plan: the search's top source tasks in its own order, the priors.
#include "experiment/teacher_plan.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "curriculum/beam_search.h"

namespace lfgen::experiment {
namespace {

oomdp::Task task(double trees) {
  return oomdp::Task("navigate", {{"trees", "tree", {{"count", trees}}}});
}

curriculum::SearchNode node(int id, std::vector<double> sources, bool reached, long long score) {
  curriculum::SearchNode n;
  n.id = id;
  n.depth = static_cast<int>(sources.size());
  for (double s : sources) {
    n.sources.push_back(task(s));
    n.source_steps.push_back(10);
  }
  n.reached = reached;
  n.score = score;
  return n;
}

TEST(TeacherPlan, TopSourcesFollowTheSearchsOrderOnceEach) {
  Json search = Json::object();
  search["search"]["nodes"] = Json::array();
  for (const auto& n :
       {node(0, {}, true, 1), node(1, {1}, false, 900), node(2, {2}, true, 500),
        node(3, {3}, true, 300), node(4, {3, 2}, true, 200), node(5, {1, 4}, false, 800)}) {
    search["search"]["nodes"].push_back(curriculum::node_json(n));
  }
  // Reached first, fewest steps: node 4 (its last source: 2), node 3 (3), node 2 (2 again), then
  // the unreached ones: node 5 (4), node 1 (1). The root has no source.
  const auto top = top_source_tasks(search, 3);
  ASSERT_EQ(top.size(), 3U);
  EXPECT_EQ(top[0], task(2));
  EXPECT_EQ(top[1], task(3));
  EXPECT_EQ(top[2], task(4));
  EXPECT_EQ(top_source_tasks(search, 10).size(), 4U);
  EXPECT_THROW(top_source_tasks(Json::object(), 3), Error);
}

TEST(TeacherPlan, PriorsAreTheLfRankingOrUniform) {
  TeacherKeys keys;
  const auto lf = teacher_config(keys, Condition::kTeacherLf, 3, 5000);
  EXPECT_EQ(lf.prior, (std::vector<double>{3, 2, 1, 1}));
  EXPECT_EQ(lf.cap, 5000);
  keys.cap = 0;
  const auto uniform = teacher_config(keys, Condition::kTeacherUniform, 2, 5000);
  EXPECT_EQ(uniform.prior, (std::vector<double>{1, 1, 1}));
  EXPECT_EQ(uniform.cap, 0);
}

}  // namespace
}  // namespace lfgen::experiment
