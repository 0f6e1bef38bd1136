// Every refusal of the spec loader, one test each: the message must name the file, the line,
// the key, and what would be valid.
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "base/error.h"
#include "oomdp/spec.h"

namespace lfgen::oomdp {
namespace {

// Line numbers below refer to this text (line 1 is "domain: crafter").
const char* kSpec = R"(domain: crafter
envs: {hf: crafter_turtlebot, lf: crafter_grid}
goals: [navigate, break, craft]
classes:
  wall:
    width: {range: [1.0, 3.0], unit: m}
    height: {range: [1.0, 3.0], unit: m}
  tree: {count: {values: [0, 1, 2, 3, 4, 5]}}
  rock: {count: {range: [0, 3], integer: true}}
target:
  goal: craft
  objects:
    arena: {class: wall, width: 3.0, height: 3.0}
    trees: {class: tree, count: 4}
    rocks: {class: rock, count: 2}
lf_gen:
  max_cardinality: 10
  discretization: {wall.width: 0.25, wall.height: 0.25}
curriculum:
  requires:
    craft: {tree.count: 2, rock.count: 1}
    break: {any: [{tree.count: 1}, {rock.count: 1}]}
  non_decreasing: [wall.width]
  beam: {candidates: 5, width: 2, depth: 1}
env:
  lf: {max_steps: 50}
)";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) s.replace(pos, from.size(), to);
  return s;
}

// Parses `text` expecting a refusal whose message contains every one of `parts`.
void expect_refused(const std::string& text, const std::vector<std::string>& parts) {
  try {
    parse_spec(text, "spec.yaml");
    FAIL() << "accepted a bad spec; expected: " << parts.front();
  } catch (const Error& e) {
    const std::string msg = e.what();
    for (const auto& p : parts)
      EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
  }
}

TEST(SpecLoaderTest, ParsesAValidSpec) {
  const Spec s = parse_spec(kSpec, "spec.yaml");
  EXPECT_EQ(s.domain.name(), "crafter");
  EXPECT_EQ(s.domain.env_name(Fidelity::kLow), "crafter_grid");
  EXPECT_EQ(s.domain.goals().size(), 3U);
  ASSERT_EQ(s.domain.classes().size(), 3U);
  EXPECT_EQ(s.domain.get_parameter("wall", "width").range, Range::continuous(1, 3));
  EXPECT_EQ(s.domain.get_parameter("wall", "width").unit, "m");
  EXPECT_EQ(s.domain.get_parameter("rock", "count").range, Range::integer(0, 3));
  EXPECT_EQ(s.target.goal(), "craft");
  EXPECT_EQ(s.target.value("trees", "count"), 4.0);
  EXPECT_EQ(s.lf_gen.max_cardinality, 10);
  EXPECT_EQ(s.lf_gen.discretization.at({"wall", "width"}), 0.25);
  EXPECT_EQ(s.curriculum.candidates, 5);
  EXPECT_EQ(s.curriculum.beam_width, 2);
  EXPECT_EQ(s.curriculum.depth, 1);
  EXPECT_EQ(s.curriculum.non_decreasing, (std::vector<ParamRef>{{"wall", "width"}}));
  EXPECT_EQ(s.curriculum.requirements.at("break").any_of.size(), 2U);
  EXPECT_EQ(s.env_options.at("lf").at("max_steps"), 50.0);
}

TEST(SpecLoaderTest, GoalRequirementsAreChecked) {
  const Spec s = parse_spec(kSpec, "spec.yaml");
  EXPECT_TRUE(s.curriculum.meets_requirements(s.target));
  EXPECT_FALSE(s.curriculum.meets_requirements(s.target.with_value("trees", "count", 1)));
  const Task brk = s.target.with_goal("break").with_value("trees", "count", 0);
  EXPECT_TRUE(s.curriculum.meets_requirements(brk));
  EXPECT_FALSE(s.curriculum.meets_requirements(brk.with_value("rocks", "count", 0)));
  EXPECT_TRUE(s.curriculum.meets_requirements(s.target.with_goal("navigate")));  // none given
}

TEST(SpecLoaderTest, RefusesUnknownTopLevelKey) {
  expect_refused(std::string(kSpec) + "colour: red\n",
                 {"spec.yaml:27", "colour", "unknown key", "lf_gen"});
}

TEST(SpecLoaderTest, RefusesUnknownNestedKeys) {
  expect_refused(replace(kSpec, "unit: m}\n    height", "unti: m}\n    height"),
                 {"spec.yaml:6", "classes.wall.width.unti", "unknown key", "unit"});
  expect_refused(replace(kSpec, "count: 4}", "count: 4, colour: 2}"),
                 {"spec.yaml:14", "target.objects.trees.colour", "unknown key", "count"});
  expect_refused(replace(kSpec, "max_cardinality: 10", "max_cardinality: 10\n  maxcard: 3"),
                 {"spec.yaml:18", "lf_gen.maxcard", "max_cardinality"});
  expect_refused(replace(kSpec, "beam: {", "beam: {wdth: 3, "),
                 {"spec.yaml:24", "curriculum.beam.wdth", "width"});
  expect_refused(replace(kSpec, "envs: {hf:", "envs: {mf: x, hf:"), {"spec.yaml:2", "envs.mf"});
}

TEST(SpecLoaderTest, RefusesClassDefinedTwice) {
  expect_refused(
      replace(kSpec, "  rock: {count:", "  tree: {count: {values: [0]}}\n  rock: {count:"),
      {"spec.yaml:9", "classes.tree", "defined twice"});
}

TEST(SpecLoaderTest, RefusesParameterDefinedTwice) {
  expect_refused(
      replace(kSpec, "    height: {range: [1.0, 3.0], unit: m}",
              "    height: {range: [1.0, 3.0], unit: m}\n    width: {range: [1.0, 2.0]}"),
      {"spec.yaml:8", "classes.wall.width", "defined twice"});
}

TEST(SpecLoaderTest, RefusesLoAboveHi) {
  expect_refused(replace(kSpec, "width: {range: [1.0, 3.0]", "width: {range: [3.0, 1.0]"),
                 {"spec.yaml:6", "classes.wall.width.range", "lo 3 > hi 1"});
  expect_refused(replace(kSpec, "range: [0, 3], integer", "range: [3, 0], integer"),
                 {"spec.yaml:9", "classes.rock.count.range", "lo 3 > hi 0"});
}

TEST(SpecLoaderTest, RefusesNaNAndInfinity) {
  expect_refused(replace(kSpec, "width: {range: [1.0, 3.0]", "width: {range: [.nan, 3.0]"),
                 {"spec.yaml:6", "classes.wall.width.range", "not a finite number"});
  expect_refused(replace(kSpec, "width: 3.0, height", "width: .inf, height"),
                 {"spec.yaml:13", "target.objects.arena.width", "not a finite number"});
  expect_refused(replace(kSpec, "wall.width: 0.25,", "wall.width: .nan,"),
                 {"spec.yaml:18", "lf_gen.discretization.wall.width", "not a finite number"});
}

TEST(SpecLoaderTest, RefusesEmptyDiscreteSet) {
  expect_refused(replace(kSpec, "values: [0, 1, 2, 3, 4, 5]", "values: []"),
                 {"spec.yaml:8", "classes.tree.count.values", "empty"});
}

TEST(SpecLoaderTest, RefusesTargetObjectOfUnknownClass) {
  expect_refused(
      replace(kSpec, "{class: rock, count: 2}", "{class: stone, count: 2}"),
      {"spec.yaml:15", "target.objects.rocks.class", "unknown class 'stone'", "wall, tree, rock"});
}

TEST(SpecLoaderTest, RefusesTargetValueOutsideItsRange) {
  expect_refused(replace(kSpec, "width: 3.0, height", "width: 3.5, height"),
                 {"spec.yaml:13", "target.objects.arena.width", "outside its range", "[1, 3]"});
  expect_refused(replace(kSpec, "count: 4}", "count: 9}"),
                 {"spec.yaml:14", "target.objects.trees.count", "outside", "{0, 1, 2, 3, 4, 5}"});
}

TEST(SpecLoaderTest, RefusesTargetValueOfTheWrongType) {
  expect_refused(replace(kSpec, "{class: rock, count: 2}", "{class: rock, count: 2.5}"),
                 {"spec.yaml:15", "target.objects.rocks.count", "not an integer", "integers 0..3"});
  expect_refused(replace(kSpec, "count: 4}", "count: many}"),
                 {"spec.yaml:14", "target.objects.trees.count", "not a number"});
}

TEST(SpecLoaderTest, RefusesParameterMissingFromTargetObject) {
  expect_refused(
      replace(kSpec, "{class: wall, width: 3.0, height: 3.0}", "{class: wall, width: 3.0}"),
      {"spec.yaml:13", "target.objects.arena.height", "missing", "[1, 3]"});
}

TEST(SpecLoaderTest, RefusesGoalNotInGoals) {
  expect_refused(
      replace(kSpec, "goal: craft", "goal: fly"),
      {"spec.yaml:11", "target.goal", "'fly' is not in goals", "navigate, break, craft"});
  expect_refused(replace(kSpec, "    craft: {tree.count: 2", "    fly: {tree.count: 2"),
                 {"spec.yaml:21", "curriculum.requires.fly", "not in goals"});
}

TEST(SpecLoaderTest, RefusesMissingMaxCardinality) {
  expect_refused(replace(kSpec, "  max_cardinality: 10\n", ""),
                 {"spec.yaml:17", "lf_gen.max_cardinality", "missing"});
}

TEST(SpecLoaderTest, RefusesMaxCardinalityNotAPositiveInteger) {
  for (const char* bad : {"0", "-3", "2.5", "ten"}) {
    expect_refused(replace(kSpec, "max_cardinality: 10", std::string("max_cardinality: ") + bad),
                   {"spec.yaml:17", "lf_gen.max_cardinality"});
  }
}

TEST(SpecLoaderTest, RefusesDiscretizationKeyNamingNoParameter) {
  expect_refused(replace(kSpec, "wall.height: 0.25}", "wall.height: 0.25, wall.depth: 0.1}"),
                 {"spec.yaml:18", "lf_gen.discretization.wall.depth", "names no parameter",
                  "wall.width, wall.height"});
  expect_refused(replace(kSpec, "wall.height: 0.25}", "wall.height: 0.25, door.width: 0.1}"),
                 {"spec.yaml:18", "lf_gen.discretization.door.width", "names no class"});
}

TEST(SpecLoaderTest, RefusesParameterThatNeedsDiscretizationWithoutX) {
  expect_refused(replace(kSpec, "{wall.width: 0.25, wall.height: 0.25}", "{wall.width: 0.25}"),
                 {"spec.yaml:18", "lf_gen.discretization", "wall.height", "infinite",
                  "needs a discretization constant"});
  // A discrete parameter larger than n needs X too.
  expect_refused(replace(kSpec, "max_cardinality: 10", "max_cardinality: 5"),
                 {"lf_gen.discretization", "tree.count has cardinality 6 > max_cardinality 5"});
}

TEST(SpecLoaderTest, RefusesNonPositiveX) {
  expect_refused(replace(kSpec, "wall.width: 0.25,", "wall.width: 0,"),
                 {"spec.yaml:18", "lf_gen.discretization.wall.width", "must be > 0"});
  expect_refused(replace(kSpec, "wall.width: 0.25,", "wall.width: -0.25,"),
                 {"spec.yaml:18", "lf_gen.discretization.wall.width", "must be > 0"});
}

// "Far beyond the range" is what LF_Gen cannot use (discretization_problem, oomdp/spec.h): an
// X that leaves the parameter fewer than two LF cells, so that all of its HF values would be one
// LF value. wall.width is [1, 3] m: X = 1.5 leaves cells 1..2, X = 2.5 one cell, X = 1e9 none.
TEST(SpecLoaderTest, RefusesAnXFarBeyondTheRange) {
  EXPECT_NO_THROW(parse_spec(replace(kSpec, "wall.width: 0.25,", "wall.width: 1.5,"), "s.yaml"));
  expect_refused(replace(kSpec, "wall.width: 0.25,", "wall.width: 2.5,"),
                 {"spec.yaml:18", "lf_gen.discretization.wall.width",
                  "X = 2.5 is far beyond the range [1, 3]: it leaves a single LF cell (1, HF 2.5)",
                  "choose an X of at most (hi - lo) / 2 = 1"});
  expect_refused(replace(kSpec, "wall.width: 0.25,", "wall.width: 1e9,"),
                 {"spec.yaml:18", "lf_gen.discretization.wall.width", "it leaves no LF cell"});
  // A range holding 0 keeps the cell 0 for any X: once accepted with X = 1e300.
  expect_refused(replace(replace(kSpec, "width: {range: [1.0, 3.0]", "width: {range: [0.0, 3.0]"),
                         "wall.width: 0.25,", "wall.width: 1e300,"),
                 {"spec.yaml:18", "a single LF cell (0, HF 0)"});
  // An X for a parameter that keeps its range (cardinality <= n) is not used: not checked.
  EXPECT_NO_THROW(parse_spec(
      replace(kSpec, "wall.height: 0.25}", "wall.height: 0.25, rock.count: 1e9}"), "s.yaml"));
}

TEST(SpecLoaderTest, RefusesAMissingFile) {
  try {
    load_spec("/nonexistent/spec.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/spec.yaml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos);
  }
}

TEST(SpecLoaderTest, RefusesAFileThatIsNotYaml) {
  const std::string path = testing::TempDir() + "/not_yaml.yaml";
  std::ofstream(path) << "domain: [crafter\n  goals: {\n";
  try {
    load_spec(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("not valid YAML"), std::string::npos);
  }
  expect_refused("just a sentence", {"spec.yaml", "must be a YAML mapping"});
}

TEST(SpecLoaderTest, RefusesTargetThatBreaksItsGoalsRequirements) {
  expect_refused(replace(kSpec, "count: 2}\nlf_gen", "count: 0}\nlf_gen"),
                 {"spec.yaml:11", "target", "requirements"});
}

// Whether `msg` is safe to print: printable ASCII only (the specs below write no other bytes
// except the ones the message must escape).
bool printable(const std::string& msg) {
  for (const char c : msg) {
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7F) return false;
  }
  return true;
}

std::string refusal(const std::string& text) {
  try {
    parse_spec(text, "spec.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(SpecLoaderTest, MessagesEscapeBytesThatAreNotPrintable) {
  // A control byte in a key (yaml-cpp takes it as part of the name).
  std::string m = refusal(std::string(kSpec) + "colour\x01: red\n");
  EXPECT_NE(m.find("colour\\x01: unknown key"), std::string::npos) << m;
  EXPECT_TRUE(printable(m)) << m;
  // A terminal escape sequence in a class name, echoed where the class is named.
  m = refusal(replace(kSpec, "{class: tree, count: 4}", "{class: \"tr\x1b[31mee\", count: 4}"));
  EXPECT_NE(m.find("'tr\\x1b[31mee'"), std::string::npos) << m;
  EXPECT_TRUE(printable(m)) << m;
  // A value that is not a number.
  m = refusal(replace(kSpec, "count: 4}", "count: \"4\x7f\"}"));
  EXPECT_NE(m.find("'4\\x7f' is not a number"), std::string::npos) << m;
  EXPECT_TRUE(printable(m)) << m;
  // A byte that is not UTF-8: refused where it is, before YAML parsing.
  m = refusal(replace(kSpec, "goals: [navigate,",
                      "goals: [nav\xff"
                      "igate,"));
  EXPECT_NE(m.find("spec.yaml: line 3, column 12: byte 0xff is not UTF-8 text"), std::string::npos)
      << m;
  EXPECT_TRUE(printable(m)) << m;
  // The file name too.
  try {
    parse_spec("just text",
               "sp\x01"
               "ec.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("sp\\x01ec.yaml"), std::string::npos) << e.what();
  }
}

TEST(SpecLoaderTest, RefusesSpecsPastItsLimits) {
  // A million objects: the text alone is past the size limit.
  std::string huge = kSpec;
  std::string objects;
  for (int i = 0; i < 1000000; ++i)
    objects += "    t" + std::to_string(i) + ": {class: tree, count: 0}\n";
  huge = replace(huge, "    rocks: {class: rock", objects + "    rocks: {class: rock");
  EXPECT_NE(refusal(huge).find("more than the 1048576 a spec may be"), std::string::npos);
  // 1001 objects fit the size, not the object limit.
  objects.clear();
  for (int i = 0; i < 1001; ++i)
    objects += "    t" + std::to_string(i) + ": {class: tree, count: 0}\n";
  std::string m =
      refusal(replace(kSpec, "    rocks: {class: rock", objects + "    rocks: {class: rock"));
  EXPECT_NE(m.find("target.objects: 1004 objects, more than the 1000 a task may hold"),
            std::string::npos)
      << m;
  // A discrete set of 100001 values (a long run of integers belongs in range: [lo, hi]).
  std::string values = "0";
  for (int i = 1; i <= 100000; ++i) values += ", " + std::to_string(i);
  m = refusal(replace(kSpec, "values: [0, 1, 2, 3, 4, 5]", "values: [" + values + "]"));
  EXPECT_NE(m.find("lists 100001 values, more than the 100000"), std::string::npos) << m;
  // A beam of a million candidates, a wide beam, too many policies at once, too deep.
  expect_refused(replace(kSpec, "candidates: 5", "candidates: 1000000"),
                 {"spec.yaml:24", "curriculum.beam", "candidates = 1000000", "at most 1000"});
  expect_refused(replace(kSpec, "width: 2, depth", "width: 101, depth"),
                 {"curriculum.beam", "width = 101", "at most 100"});
  expect_refused(replace(kSpec, "candidates: 5, width: 2", "candidates: 200, width: 60"),
                 {"curriculum.beam", "200 x 60", "10000 policies"});
  expect_refused(replace(kSpec, "depth: 1", "depth: 21"), {"depth = 21", "at most 20"});
  // An absurd budget, and one that is not even an exact integer.
  expect_refused(replace(kSpec, "  beam:", "  budget: {source_steps: 5000000000000000}\n  beam:"),
                 {"curriculum.budget.source_steps", "at most 1e15"});
  expect_refused(replace(kSpec, "  beam:", "  budget: {source_steps: 10000000000000000}\n  beam:"),
                 {"curriculum.budget.source_steps", "not an integer (of at most 9e15"});
  expect_refused(replace(kSpec, "  beam:", "  budget: {target_steps: 1e300}\n  beam:"),
                 {"curriculum.budget.target_steps", "not an integer"});
  expect_refused(replace(kSpec, "candidates: 5", "candidates: 1e300"),
                 {"curriculum.beam.candidates", "not an integer"});
}

TEST(SpecLoaderTest, ARangeOfABillionValuesIsNotEnumerated) {
  // Loading, LF_Gen's cardinality test and describing the range cost the same for any size.
  const std::string billion = replace(kSpec, "rock: {count: {range: [0, 3], integer: true}}",
                                      "rock: {count: {range: [0, 1000000000], integer: true}}");
  // More values than n = 10 and no X: refused naming the cardinality.
  expect_refused(billion, {"rock.count has cardinality 1000000001 > max_cardinality 10"});
  const Spec s = parse_spec(
      replace(billion, "wall.height: 0.25}", "wall.height: 0.25, rock.count: 1}"), "spec.yaml");
  const Range& r = s.domain.get_parameter("rock", "count").range;
  EXPECT_EQ(r.cardinality(), 1e9 + 1);
  EXPECT_EQ(r.describe(), "integers 0..1000000000");
  EXPECT_EQ(r.at(999999999), 999999999.0);
}

TEST(SpecLoaderTest, ShippedSpecsLoad) {
  const std::string dir = LFGEN_SOURCE_DIR;
  EXPECT_NO_THROW(load_spec(dir + "/src/domains/crafter/crafter.yaml"));
  EXPECT_NO_THROW(load_spec(dir + "/src/domains/pick_place/pick_place.yaml"));
}

}  // namespace
}  // namespace lfgen::oomdp
