// Beam search on a synthetic problem: a fake trainer whose costs are a known function of the
// task sequence (no RL), so that the best curriculum can be found by brute force.
#include "curriculum/beam_search.h"

#include "base/error.h"

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <stdexcept>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace lfgen::curriculum {
namespace {

// Two goals (a, b) and a size in {1, 2, 3}: 6 possible source tasks.
const char* kSpec = R"(domain: synthetic
goals: [a, b]
classes:
  box: {size: {values: [1, 2, 3]}}
target:
  goal: b
  objects: {thing: {class: box, size: 3}}
lf_gen: {max_cardinality: 10}
)";

// The fake policy is the list of tasks trained on so far, one per line.
std::string key(const oomdp::Task& t) {
  return t.goal() + std::to_string(static_cast<int>(t.value("thing", "size")));
}

// Target cost: 5000, less 1500 if any "a" task came first, less 1000 more if an "a" task of size
// 2 was directly followed by a "b" task of size 3, less 200 per source task of size 1. Each
// source task costs 100 * size steps.
long long target_cost(const std::vector<std::string>& history) {
  long long cost = 5000;
  bool any_a = false;
  for (std::size_t i = 0; i < history.size(); ++i) {
    if (history[i][0] == 'a') any_a = true;
    if (i + 1 < history.size() && history[i] == "a2" && history[i + 1] == "b3") cost -= 1000;
    if (history[i][1] == '1') cost -= 200;
  }
  if (any_a) cost -= 1500;
  return cost;
}

std::vector<std::string> split(const std::string& blob) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : blob) {
    if (c == '\n') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  return out;
}

// The fake tells target training from source training by its budget (a source task may equal
// the target task).
struct Fake {
  oomdp::Task target;
  long long source_budget = 1000;
  std::mutex mu;
  int calls = 0;
  int fail_after = -1;  // >= 0: the call after this many throws (a run cut part-way)
  bool seeded = false;  // the costs also depend on the seed (the target's, a source task's)
  Trainer trainer() {
    return [this](const PolicyBlob& start, const oomdp::Task& task, long long budget,
                  std::uint64_t seed) {
      {
        std::lock_guard<std::mutex> lock(mu);
        if (fail_after >= 0 && calls >= fail_after) throw std::runtime_error("cut");
        ++calls;
      }
      TrainOutcome o;
      if (budget != source_budget) {
        o.steps = std::min(
            budget, target_cost(split(start)) + (seeded ? static_cast<long long>(seed % 997) : 0));
        o.reached = o.steps < budget;
        // Partial progress when the budget is too small: an a3 task in the history helps.
        o.success_rate = start.find("a3") != std::string::npos ? 0.5 : 0.1;
        o.policy = start;
      } else {
        o.steps = 100 * static_cast<long long>(task.value("thing", "size")) +
                  (seeded ? static_cast<long long>(seed % 7) : 0);
        o.reached = true;
        o.policy = start + key(task) + "\n";
      }
      return o;
    };
  }
};

BeamSearchConfig config(int candidates, int width, int depth) {
  BeamSearchConfig c;
  c.candidates = candidates;
  c.beam_width = width;
  c.depth = depth;
  c.source_budget = 1000;
  c.target_budget = 100000;
  c.seed = 11;
  return c;
}

long long cost_of(const std::vector<std::string>& seq) {
  long long s = target_cost(seq);
  for (const auto& k : seq) s += 100 * (k[1] - '0');
  return s;
}

// All sequences of up to `depth` source tasks (non_decreasing etc. do not apply here).
long long brute_force_best(int depth) {
  const std::vector<std::string> tasks = {"a1", "a2", "a3", "b1", "b2", "b3"};
  long long best = cost_of({});
  std::vector<std::vector<std::string>> frontier{{}};
  for (int d = 1; d <= depth; ++d) {
    std::vector<std::vector<std::string>> next;
    for (const auto& f : frontier) {
      for (const auto& t : tasks) {
        auto s = f;
        s.push_back(t);
        best = std::min(best, cost_of(s));
        next.push_back(s);
      }
    }
    frontier = next;
  }
  return best;
}

TEST(BeamSearchTest, WideSearchFindsTheKnownBestCurriculum) {
  const auto spec = oomdp::parse_spec(kSpec);
  const TaskSpace space(spec, lf_gen(spec));
  Fake fake{space.lf_target()};
  // 60 candidates per node draw all 6 tasks; width 36 keeps every depth-2 prefix.
  const auto r = beam_search(space, fake.trainer(), config(60, 36, 2));
  EXPECT_EQ(r.best.score, brute_force_best(2));
  // The best: a2 then b3 (-1000 - 1500, cost 200 + 300) beats a1 b1 etc.
  ASSERT_EQ(r.best.sources.size(), 2U);
  EXPECT_EQ(key(r.best.sources[0]), "a2");
  EXPECT_EQ(key(r.best.sources[1]), "b3");
  EXPECT_EQ(r.best.score, 5000 - 2500 + 500);
  EXPECT_TRUE(r.best.reached);
}

TEST(BeamSearchTest, DepthZeroIsTheTargetAlone) {
  const auto spec = oomdp::parse_spec(kSpec);
  const TaskSpace space(spec, lf_gen(spec));
  Fake fake{space.lf_target()};
  const auto r = beam_search(space, fake.trainer(), config(15, 4, 0));
  EXPECT_TRUE(r.best.sources.empty());
  EXPECT_EQ(r.best.score, 5000);
  EXPECT_EQ(r.history.size(), 1U);
  EXPECT_EQ(fake.calls, 1);
}

TEST(BeamSearchTest, WidthOneIsGreedy) {
  const auto spec = oomdp::parse_spec(kSpec);
  const TaskSpace space(spec, lf_gen(spec));
  Fake fake{space.lf_target()};
  const auto r = beam_search(space, fake.trainer(), config(60, 1, 2));
  // Depth 1's best single task is a1 (5000 - 1500 - 200 + 100 = 3400); greedy keeps only it,
  // so a2 -> b3 is never reached. Its best extension: a1 then a1 / b1 (3400 - 200 + 100 = 3300).
  int beam_at_depth1 = 0;
  for (const auto& n : r.history) {
    if (n.depth == 1 && n.in_beam) {
      ++beam_at_depth1;
      EXPECT_EQ(key(n.sources[0]), "a1");
    }
    if (n.depth == 2) EXPECT_EQ(key(n.sources[0]), "a1");
  }
  EXPECT_EQ(beam_at_depth1, 1);
  EXPECT_EQ(r.best.score, 3300);
  EXPECT_GT(r.best.score, brute_force_best(2));
}

TEST(BeamSearchTest, ChildrenStartFromTheirParentsPolicy) {
  const auto spec = oomdp::parse_spec(kSpec);
  const TaskSpace space(spec, lf_gen(spec));
  Fake fake{space.lf_target()};
  Trainer inner = fake.trainer();
  const auto r = beam_search(
      space,
      [&](const PolicyBlob& start, const oomdp::Task& task, long long budget, std::uint64_t seed) {
        return inner(start, task, budget, seed);
      },
      config(10, 3, 3));
  // Every node's score is consistent with training its whole prefix in order: this only holds
  // if each child started from exactly the policy its parent ended with.
  for (const auto& n : r.history) {
    std::vector<std::string> seq;
    for (const auto& t : n.sources) seq.push_back(key(t));
    EXPECT_EQ(n.score, cost_of(seq)) << n.id;
    if (n.parent > 0) {
      const auto& p = r.history[n.parent];
      EXPECT_TRUE(p.in_beam);
      ASSERT_EQ(p.sources.size() + 1, n.sources.size());
      for (std::size_t i = 0; i < p.sources.size(); ++i) EXPECT_EQ(p.sources[i], n.sources[i]);
    }
  }
}

TEST(BeamSearchTest, SameResultWithOneOrTwoJobs) {
  const auto spec = oomdp::parse_spec(kSpec);
  const TaskSpace space(spec, lf_gen(spec));
  Fake f1{space.lf_target()}, f2{space.lf_target()};
  auto c = config(8, 3, 3);
  const auto r1 = beam_search(space, f1.trainer(), c);
  c.jobs = 2;
  const auto r2 = beam_search(space, f2.trainer(), c);
  EXPECT_EQ(search_json(r1, space.lf_target()).dump(), search_json(r2, space.lf_target()).dump());
}

TEST(BeamSearchTest, UnreachedTargetScoresBudgetPlusPenaltyAndRanksLast) {
  const auto spec = oomdp::parse_spec(kSpec);
  const TaskSpace space(spec, lf_gen(spec));
  Fake fake{space.lf_target()};
  auto c = config(30, 2, 1);
  c.target_budget = 3400;  // only a1 (target 3300 steps) reaches the threshold at depth 1
  c.failure_penalty = 777;
  const auto r = beam_search(space, fake.trainer(), c);
  EXPECT_FALSE(r.history.front().reached);
  EXPECT_EQ(r.history.front().score, 3400 + 777);
  for (const auto& n : r.history) {
    if (!n.reached) {
      EXPECT_EQ(n.score, (n.source_steps.empty() ? 0 : n.source_steps.back()) + 3400 + 777);
      EXPECT_FALSE(n.in_beam);
    }
  }
  EXPECT_TRUE(r.best.reached);
  EXPECT_EQ(key(r.best.sources.at(0)), "a1");
}

TEST(BeamSearchTest, UnreachedNodesRankByTheTargetsSuccessRate) {
  const auto spec = oomdp::parse_spec(kSpec);
  const TaskSpace space(spec, lf_gen(spec));
  Fake fake{space.lf_target()};
  auto c = config(30, 1, 1);
  c.target_budget = 100;  // nothing reaches the threshold
  const auto r = beam_search(space, fake.trainer(), c);
  EXPECT_FALSE(r.best.reached);
  ASSERT_EQ(r.best.sources.size(), 1U);
  EXPECT_EQ(key(r.best.sources[0]), "a3");
  EXPECT_DOUBLE_EQ(r.best.target_success, 0.5);
}

TEST(BeamSearchTest, ScoringTheEmptyCurriculumIsTheSearchsRoot) {
  const auto spec = oomdp::parse_spec(kSpec);
  const TaskSpace space(spec, lf_gen(spec));
  Fake f{space.lf_target()};
  f.seeded = true;
  const auto c = config(3, 2, 1);
  const auto r = beam_search(space, f.trainer(), c);
  const SearchNode none = score_curriculum(space, f.trainer(), {}, c, c.seed);
  EXPECT_EQ(none.score, r.history.front().score);
  EXPECT_EQ(none.target_steps, r.history.front().target_steps);
  // And a one-task curriculum scores as the search's first node does when it drew that task.
  const SearchNode& first = r.history[1];
  const SearchNode one = score_curriculum(space, f.trainer(), first.sources, c, c.seed);
  EXPECT_EQ(one.score, first.score);
}

std::filesystem::path fresh_dir(const std::string& name) {
  const auto p = std::filesystem::temp_directory_path() /
                 ("lfgen_beam_" + name + "_" + std::to_string(static_cast<long>(getpid())));
  std::filesystem::remove_all(p);
  return p;
}

TEST(BeamSearchTest, ACutSearchResumesFromItsStoredNodes) {
  namespace fs = std::filesystem;
  const auto spec = oomdp::parse_spec(kSpec);
  const TaskSpace space(spec, lf_gen(spec));
  auto c = config(4, 2, 3);
  Fake whole{space.lf_target()};
  const std::string expected =
      search_json(beam_search(space, whole.trainer(), c), space.lf_target()).dump();
  const auto dir = fresh_dir("resume");
  c.dir = dir.string();
  for (int cut_at : {1, 7, 12}) {  // trainer calls (two per node) before the cut
    fs::remove_all(dir);
    Fake cut{space.lf_target()};
    cut.fail_after = cut_at;
    EXPECT_THROW(beam_search(space, cut.trainer(), c), std::runtime_error);
    Fake rest{space.lf_target()};
    const auto r = beam_search(space, rest.trainer(), c);
    EXPECT_EQ(search_json(r, space.lf_target()).dump(), expected) << cut_at;
    // Finished nodes were not trained again (the root is one call, the target; every other
    // node two, its source and the target).
    EXPECT_EQ(rest.calls, whole.calls - (1 + 2 * ((cut_at - 1) / 2))) << cut_at;
  }
  // A finished search trains nothing; its policies are gone, its nodes stay.
  Fake again{space.lf_target()};
  EXPECT_EQ(search_json(beam_search(space, again.trainer(), c), space.lf_target()).dump(),
            expected);
  EXPECT_EQ(again.calls, 0);
  int policies = 0, nodes = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    policies += e.path().extension() == ".policy";
    nodes += e.path().extension() == ".json" && e.path().filename() != "search.json";
  }
  EXPECT_EQ(policies, 0);
  EXPECT_EQ(nodes, 1 + 4 + 2 * 4 + 2 * 4);
  // Other settings in the same folder are refused.
  auto other = c;
  other.candidates = 5;
  EXPECT_THROW(beam_search(space, again.trainer(), other), Error);
  fs::remove_all(dir);
}

// A hand-made cost model: log HF steps = a[goal] + log LF steps + after * log(after_factor).
std::shared_ptr<const CostModel> cost_model(double a, double b, double after_factor) {
  auto m = std::make_shared<CostModel>();
  m->goals = {"a", "b"};
  m->intercepts = {std::log(a), std::log(b)};
  m->features = {"after_curriculum", "log_lf_steps"};
  m->slopes = {std::log(after_factor), 1.0};
  return m;
}

TEST(BeamSearchTest, PricedSearchReturnsTheEmptyCurriculumWhenScratchIsCheapest) {
  const auto spec = oomdp::parse_spec(kSpec);
  const TaskSpace space(spec, lf_gen(spec));
  Fake fake{space.lf_target()};
  auto c = config(60, 36, 2);
  // Sources of goal a cost 1000 HF steps per LF step, and the target after any curriculum costs
  // twice its LF steps: no curriculum beats the target from scratch (5000).
  c.cost_model = cost_model(1000.0, 1.0, 2.0);
  const auto r = beam_search(space, fake.trainer(), c);
  EXPECT_TRUE(r.best.sources.empty());
  EXPECT_EQ(r.best.id, 0);
  ASSERT_TRUE(r.best.hf_cost.has_value());
  EXPECT_NEAR(*r.best.hf_cost, 5000.0, 1e-6);
  const Json doc = search_json(r, space.lf_target());
  EXPECT_TRUE(doc.at("no_curriculum").get<bool>());
  EXPECT_EQ(doc.at("tasks").size(), 1U);  // the target alone
  for (const auto& n : r.history) {
    ASSERT_TRUE(n.hf_cost.has_value()) << n.id;
    EXPECT_TRUE(node_json(n).contains("hf_cost"));
    if (n.id > 0) EXPECT_GT(*n.hf_cost, 5000.0) << n.id;
  }
  // The unpriced search of the same config finds a curriculum (a2 then b3), and its nodes
  // carry no price.
  Fake plain{space.lf_target()};
  c.cost_model = nullptr;
  const auto u = beam_search(space, plain.trainer(), c);
  EXPECT_EQ(u.best.sources.size(), 2U);
  EXPECT_FALSE(u.best.hf_cost.has_value());
  EXPECT_FALSE(node_json(u.best).contains("hf_cost"));
  EXPECT_FALSE(search_json(u, space.lf_target()).contains("no_curriculum"));
}

TEST(BeamSearchTest, PricedSearchReturnsTheSourceThatIsCheapestInHf) {
  const auto spec = oomdp::parse_spec(kSpec);
  const TaskSpace space(spec, lf_gen(spec));
  Fake fake{space.lf_target()};
  auto c = config(60, 36, 1);
  // Goal a's sources cost 100 HF steps per LF step: a1 (the LF search's best, 3400 LF steps)
  // costs 10000 + 3300 in HF; b1 costs 100 + 4800 = 4900, less than scratch's 5000.
  c.cost_model = cost_model(100.0, 1.0, 1.0);
  const auto r = beam_search(space, fake.trainer(), c);
  ASSERT_EQ(r.best.sources.size(), 1U);
  EXPECT_EQ(key(r.best.sources[0]), "b1");
  EXPECT_NEAR(*r.best.hf_cost, 4900.0, 1e-6);
  EXPECT_FALSE(search_json(r, space.lf_target()).at("no_curriculum").get<bool>());
  // The HF source budget caps a source's price: at 50 steps a1 costs 50 + 3300 and wins.
  Fake capped{space.lf_target()};
  c.hf_source_budget = 50;
  const auto rc = beam_search(space, capped.trainer(), c);
  ASSERT_EQ(rc.best.sources.size(), 1U);
  EXPECT_EQ(key(rc.best.sources[0]), "a1");
  EXPECT_NEAR(*rc.best.hf_cost, 3350.0, 1e-6);
  // Unpriced, a1 wins in LF steps.
  Fake plain{space.lf_target()};
  c.cost_model = nullptr;
  EXPECT_EQ(key(beam_search(space, plain.trainer(), c).best.sources.at(0)), "a1");
}

TEST(BeamSearchTest, PricedSearchRefusesAModelWithoutATermForAGoalOfTheSpace) {
  const auto spec = oomdp::parse_spec(kSpec);
  const TaskSpace space(spec, lf_gen(spec));
  Fake fake{space.lf_target()};
  auto c = config(4, 2, 1);
  auto m = std::make_shared<CostModel>(*cost_model(1.0, 1.0, 1.0));
  m->goals = {"b"};
  m->intercepts = {0.0};
  c.cost_model = m;
  try {
    beam_search(space, fake.trainer(), c);
    FAIL() << "not refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("also draws a"), std::string::npos) << e.what();
  }
  EXPECT_EQ(fake.calls, 0);
}

TEST(BeamSearchTest, APricedSearchFolderIsNotAnUnpricedOnes) {
  const auto spec = oomdp::parse_spec(kSpec);
  const TaskSpace space(spec, lf_gen(spec));
  const auto dir = fresh_dir("priced");
  auto c = config(4, 2, 1);
  c.dir = dir.string();
  Fake a{space.lf_target()};
  beam_search(space, a.trainer(), c);
  Fake b{space.lf_target()};
  c.cost_model = cost_model(1.0, 1.0, 1.0);
  EXPECT_THROW(beam_search(space, b.trainer(), c), Error);
  std::filesystem::remove_all(dir);
  // A priced search resumes from its own folder: nodes read back with their price.
  Fake whole{space.lf_target()};
  const auto first = beam_search(space, whole.trainer(), c);
  Fake again{space.lf_target()};
  const auto second = beam_search(space, again.trainer(), c);
  EXPECT_EQ(again.calls, 0);
  EXPECT_EQ(search_json(first, space.lf_target()).dump(),
            search_json(second, space.lf_target()).dump());
  std::filesystem::remove_all(dir);
}

// A priced search given the unpriced search's folder (BeamSearchConfig::shared_dir) takes the
// nodes both draw instead of training them, and ends as it would alone, resumed or not; a
// folder of other settings is not used, and one whose nodes this trainer would not reproduce is
// refused.
TEST(BeamSearchTest, APricedSearchTakesTheUnpricedSearchsNodesAndEndsAsAlone) {
  namespace fs = std::filesystem;
  const auto spec = oomdp::parse_spec(kSpec);
  const TaskSpace space(spec, lf_gen(spec));
  auto c = config(4, 2, 3);
  const auto unpriced_dir = fresh_dir("shared_u");
  const auto priced_dir = fresh_dir("shared_p");
  c.dir = unpriced_dir.string();
  Fake u{space.lf_target()};
  u.seeded = true;  // a node trained with another node's seed would differ
  beam_search(space, u.trainer(), c);
  std::map<std::string, fs::file_time_type> before;
  for (const auto& e : fs::directory_iterator(unpriced_dir)) {
    before[e.path().filename().string()] = fs::last_write_time(e.path());
  }

  c.dir.clear();
  c.cost_model = cost_model(100.0, 1.0, 1.0);  // goal a's sources are dear in HF
  Fake alone{space.lf_target()};
  alone.seeded = true;
  const auto solo = beam_search(space, alone.trainer(), c);
  const std::string expected = search_json(solo, space.lf_target()).dump();
  EXPECT_EQ(solo.shared_nodes, 0);

  c.dir = priced_dir.string();
  c.shared_dir = unpriced_dir.string();
  std::vector<std::string> lines;
  c.log = [&](const std::string& l) { lines.push_back(l); };
  Fake with{space.lf_target()};
  with.seeded = true;
  const auto r = beam_search(space, with.trainer(), c);
  EXPECT_EQ(search_json(r, space.lf_target()).dump(), expected);
  EXPECT_GE(r.shared_nodes, 1 + 4);  // the root and depth 1 at least
  EXPECT_LT(with.calls, alone.calls);
  EXPECT_GT(r.shared_steps, 0);
  int shared_lines = 0;
  for (const auto& l : lines) shared_lines += l.find("(shared)") != std::string::npos;
  EXPECT_EQ(shared_lines, r.shared_nodes);
  c.log = nullptr;
  // Every node is kept as its own; the shared folder was not written.
  std::map<std::string, fs::file_time_type> after;
  for (const auto& e : fs::directory_iterator(unpriced_dir)) {
    after[e.path().filename().string()] = fs::last_write_time(e.path());
  }
  EXPECT_EQ(before, after);
  Fake again{space.lf_target()};
  again.seeded = true;
  c.shared_dir.clear();
  const auto reread = beam_search(space, again.trainer(), c);
  EXPECT_EQ(again.calls, 0);
  EXPECT_EQ(search_json(reread, space.lf_target()).dump(), expected);
  c.shared_dir = unpriced_dir.string();

  // Cut part-way, it resumes to the same result.
  for (int cut_at : {1, 3, 6}) {
    fs::remove_all(priced_dir);
    Fake cut{space.lf_target()};
    cut.seeded = true;
    cut.fail_after = cut_at;
    EXPECT_THROW(beam_search(space, cut.trainer(), c), std::runtime_error);
    Fake rest{space.lf_target()};
    rest.seeded = true;
    EXPECT_EQ(search_json(beam_search(space, rest.trainer(), c), space.lf_target()).dump(),
              expected)
        << cut_at;
  }

  // A shared folder of other settings gives nothing.
  fs::remove_all(priced_dir);
  auto other = c;
  other.target_budget = 90000;
  Fake o1{space.lf_target()}, o2{space.lf_target()};
  o1.seeded = o2.seeded = true;
  const auto o_alone = beam_search(space, o1.trainer(), [&] {
    auto a = other;
    a.dir.clear();
    a.shared_dir.clear();
    return a;
  }());
  const auto o_with = beam_search(space, o2.trainer(), other);
  EXPECT_EQ(o_with.shared_nodes, 0);
  ASSERT_TRUE(why_not_shared(other).has_value());
  EXPECT_NE(why_not_shared(other)->find("target_budget"), std::string::npos)
      << *why_not_shared(other);
  EXPECT_FALSE(why_not_shared(c).has_value());
  const auto junk = fresh_dir("shared_junk");
  fs::create_directories(junk);
  std::ofstream(junk / "search.json") << "[1]\n";
  auto j = c;
  j.shared_dir = junk.string();
  ASSERT_TRUE(why_not_shared(j).has_value());
  EXPECT_NE(why_not_shared(j)->find("damaged"), std::string::npos) << *why_not_shared(j);
  j.shared_dir = (junk / "none").string();
  EXPECT_NE(why_not_shared(j).value_or("").find("holds no search"), std::string::npos);
  fs::remove_all(junk);
  EXPECT_EQ(o2.calls, o1.calls);
  EXPECT_EQ(search_json(o_with, space.lf_target()).dump(),
            search_json(o_alone, space.lf_target()).dump());

  // A trainer that would not train the shared nodes alike is refused when it must retrain one.
  fs::remove_all(priced_dir);
  struct Shifted : Fake {
    Trainer shifted() {
      Trainer base = trainer();
      return [this, base](const PolicyBlob& start, const oomdp::Task& task, long long budget,
                          std::uint64_t seed) {
        TrainOutcome o = base(start, task, budget, seed);
        if (budget == source_budget) ++o.steps;
        return o;
      };
    }
  } shifted{{space.lf_target()}};
  shifted.seeded = true;
  try {
    beam_search(space, shifted.shifted(), c);
    ADD_FAILURE() << "not refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("do not train alike"), std::string::npos) << e.what();
  }
  fs::remove_all(priced_dir);
  fs::remove_all(unpriced_dir);
}

}  // namespace
}  // namespace lfgen::curriculum
