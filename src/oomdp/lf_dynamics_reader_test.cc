// The lf_dynamics checker: crafter's shipped declaration is accepted, and each bad declaration is
// refused with the file, the line, the key and what would be valid.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/files.h"
#include "oomdp/spec.h"

namespace lfgen::oomdp {
namespace {

const std::string kCrafter = std::string(LFGEN_SOURCE_DIR) + "/src/domains/crafter/";

// crafter.yaml with its declaration (lf_dynamics.yaml) inlined under `lf_dynamics:`.
std::string inline_spec() {
  std::string text = read_file(kCrafter + "crafter.yaml") + "lf_dynamics:\n";
  std::istringstream decl(read_file(kCrafter + "declared/lf_dynamics.yaml"));
  for (std::string line; std::getline(decl, line);) text += "  " + line + "\n";
  return text;
}

const std::string kPickPlace = std::string(LFGEN_SOURCE_DIR) + "/src/domains/pick_place/";

// pick_place.yaml with its declaration inlined.
std::string inline_pick_place_spec() {
  std::string text = read_file(kPickPlace + "pick_place.yaml") + "lf_dynamics:\n";
  std::istringstream decl(read_file(kPickPlace + "declared/lf_dynamics.yaml"));
  for (std::string line; std::getline(decl, line);) text += "  " + line + "\n";
  return text;
}

int line_of(const std::string& text, const std::string& snippet) {
  const auto pos = text.find(snippet);
  EXPECT_NE(pos, std::string::npos) << snippet;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) s.replace(pos, from.size(), to);
  return s;
}

// Replaces `from` by `to` in the inlined spec and expects a refusal at the line of `to` whose
// message holds every one of `parts`.
void expect_refused_in(const std::string& spec, const std::string& from, const std::string& to,
                       const std::vector<std::string>& parts, bool at_line = true) {
  const std::string text = replace(spec, from, to);
  try {
    parse_spec(text, "spec.yaml");
    FAIL() << "accepted a bad declaration: " << to;
  } catch (const Error& e) {
    const std::string msg = e.what();
    if (at_line) {
      const std::string where = "spec.yaml:" + std::to_string(line_of(text, to)) + ":";
      EXPECT_EQ(msg.rfind(where, 0), 0U) << "not at " << where << ": " << msg;
    }
    for (const auto& p : parts) {
      EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
    }
  }
}

void expect_refused(const std::string& from, const std::string& to,
                    const std::vector<std::string>& parts, bool at_line = true) {
  expect_refused_in(inline_spec(), from, to, parts, at_line);
}

// The same, in pick-place's declaration (3D, tokens, goal vectors).
void expect_pick_place_refused(const std::string& from, const std::string& to,
                               const std::vector<std::string>& parts, bool at_line = true) {
  expect_refused_in(inline_pick_place_spec(), from, to, parts, at_line);
}

TEST(LfDynamics, AcceptsCraftersDeclarationInlineAndAsAFile) {
  const Spec inl = parse_spec(inline_spec(), "spec.yaml");
  ASSERT_TRUE(inl.lf_dynamics);
  const LfDynamics& d = *inl.lf_dynamics;
  EXPECT_EQ(d.actions.size(), 5U);
  EXPECT_EQ(d.entities.size(), 3U);
  EXPECT_EQ(d.counters.size(), 6U);
  EXPECT_EQ(d.beams, 8);
  EXPECT_EQ(d.goal_names, (std::vector<std::string>{"navigate", "break", "craft"}));
  const Spec file =
      parse_spec(read_file(kCrafter + "crafter.yaml") + "lf_dynamics: declared/lf_dynamics.yaml\n",
                 kCrafter + "crafter.yaml");
  ASSERT_TRUE(file.lf_dynamics);
  EXPECT_EQ(file.lf_dynamics->source, d.source);
  // The declaration is part of the spec's content (a resume with an edited one is refused);
  // a spec without one keeps its content as it was.
  EXPECT_EQ(spec_content_json(inl).at("lf_dynamics").at("max_steps"), "100");
  EXPECT_FALSE(spec_content_json(load_spec(kCrafter + "crafter.yaml")).contains("lf_dynamics"));
}

TEST(LfDynamics, RefusesUnknownKeys) {
  expect_refused("max_steps: 100", "max_step: 100",
                 {"lf_dynamics.max_step", "unknown key", "valid keys here: grid, entities"});
  expect_refused("layout: rocks,", "layuot: rocks,",
                 {"lf_dynamics.entities[1].layuot", "valid keys here: class, count, max, layout"});
  expect_refused("attempts: 64", "tries: 64", {"lf_dynamics.placement.tries", "attempts"});
  expect_refused("{option: break_bonus, value: 50, source_tasks_only: true}",
                 "{option: break_bonus, value: 50, source_only: true}",
                 {"source_only", "source_tasks_only"});
}

TEST(LfDynamics, RefusesClassesAndParametersThatDoNotExist) {
  expect_refused("- {class: rock,", "- {class: stone,",
                 {"lf_dynamics.entities[1].class", "'stone' names no class", "tree, rock"});
  expect_refused("count: rock.count", "count: rock.size",
                 {"lf_dynamics.entities[1].count", "'rock.size' names no parameter",
                  "the parameters of rock are: rock.count"});
  expect_refused("size: [wall.width, wall.height]", "size: [wall.width, wall.depth]",
                 {"lf_dynamics.grid.size", "'wall.depth' names no parameter", "wall.height"});
  expect_refused("wood: {init: agent.wood, max: 16}", "wood: {init: agent.logs, max: 16}",
                 {"lf_dynamics.agent.counters.wood.init", "agent.wood, agent.stone"});
  expect_refused(
      "faced(crafting_table) and wood >= 2", "faced(crafting_table) and wod >= 2",
      {"lf_dynamics.actions.craft[0].when", "'wod' names no counter", "wood, stone, stone_axe"});
  expect_refused("classes: [wall, tree, rock, crafting_table]",
                 "classes: [wall, tree, rock, table]",
                 {"lf_dynamics.observation[0].classes", "'table' names no class"});
  expect_refused("counters: [wood, stone, stone_axe]", "counters: [wood, stone, axe]",
                 {"lf_dynamics.observation[1].counters", "'axe' names no counter"});
}

TEST(LfDynamics, RefusesRulesThatCanNeverFire) {
  // A class that is never on the grid.
  expect_refused("- when: faced(rock)", "- when: faced(agent)",
                 {"lf_dynamics.actions.break[1].when", "class 'agent' is never on the grid",
                  "on the grid are: wall, tree, rock, crafting_table, any"});
  // A condition that is always false.
  expect_refused("- when: faced(rock)", "- when: 1 > 2",
                 {"lf_dynamics.actions.break[1].when", "always false", "can never fire"});
  // A rule after one that always fires.
  expect_refused("- when: faced(tree)", "- when: 1 < 2",
                 {"lf_dynamics.actions.break[1]", "can never fire", "the rule before it"}, false);
  // An event that no rule raises, and an event raised without a reward.
  expect_refused("\"event useful_break if rocks_broken <= min(1, rock.count)\"",
                 "\"event useless_break if rocks_broken <= min(1, rock.count)\"",
                 {"lf_dynamics.actions.break[1].do[3]",
                  "action 'break' raises event 'useless_break', which has no reward",
                  "declared: useful_break"});
}

TEST(LfDynamics, RefusesGoalsThatAreNotInGoals) {
  expect_refused(
      "  craft: crafted >= 1", "  fly: crafted >= 1",
      {"lf_dynamics.goals.fly", "'fly' is not in goals", "valid: navigate, break, craft"});
  expect_refused("  craft: crafted >= 1", "  craft: false",
                 {"lf_dynamics.goals.craft", "always false"});
  // A goal of the domain without a predicate.
  const std::string text = replace(inline_spec(), "    craft: crafted >= 1\n", "");
  EXPECT_THROW(
      {
        try {
          parse_spec(text, "spec.yaml");
        } catch (const Error& e) {
          EXPECT_NE(std::string(e.what()).find("lf_dynamics.goals.craft: missing"),
                    std::string::npos)
              << e.what();
          throw;
        }
      },
      Error);
}

TEST(LfDynamics, RefusesMalformedExpressionsAndEffects) {
  expect_refused("craft: crafted >= 1", "craft: crafted >= ",
                 {"lf_dynamics.goals.craft", "in 'crafted >='", "a value is expected"});
  expect_refused("craft: crafted >= 1", "craft: min(crafted) >= 1",
                 {"min takes two values: min(a, b)"});
  expect_refused("- do: [move forward]", "- do: [move backward]",
                 {"lf_dynamics.actions.forward[0].do[0]", "'move backward' is not an effect",
                  "move forward, turn left"});
  expect_refused(
      "count: tree.count", "count: tree.count + wood",
      {"lf_dynamics.entities[0].count", "'wood' is not class.parameter", "task parameters only"});
  expect_refused("{spacing: no_shared_edge, connected: true, attempts: 64, fallback: packing}",
                 "{spacing: no_shared_edge, connected: true, attempts: 64}",
                 {"lf_dynamics.placement.fallback", "fallback: packing"});
  expect_refused("beams: 8,", "beams: 6,", {"lf_dynamics.observation[0].beams", "must be 8"});
  expect_refused("craft: crafted >= 1", "craft: " + std::string(5000, '(') + "1",
                 {"lf_dynamics.goals.craft", "nests deeper than 64 levels"});
  expect_refused("craft: crafted >= 1",
                 "craft: crafted + (1 + (1 + (1 + (1 + (1 + (1 + (1 + (1 + (1 + (1 + (1 + (1 + "
                 "(1 + (1 + (1 + (1 + 1))))))))))))))))",
                 {"nests deeper than 16 values"});
}

TEST(LfDynamics, RefusesAMissingFile) {
  try {
    parse_spec(read_file(kCrafter + "crafter.yaml") + "lf_dynamics: nowhere.yaml\n",
               kCrafter + "crafter.yaml");
    FAIL();
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("crafter.yaml:32: lf_dynamics: the file"), std::string::npos) << msg;
    EXPECT_NE(msg.find("nowhere.yaml' does not exist"), std::string::npos) << msg;
  }
  // A mistake inside a named file is reported at its own file and line.
  const std::string dir = ::testing::TempDir() + "/lf_dynamics_file";
  std::filesystem::create_directories(dir);
  const std::string bad = replace(read_file(kCrafter + "declared/lf_dynamics.yaml"),
                                  "max_steps: 100", "max_stepz: 100");
  std::ofstream(dir + "/dyn.yaml") << bad;
  try {
    parse_spec(read_file(kCrafter + "crafter.yaml") + "lf_dynamics: dyn.yaml\n",
               dir + "/crafter.yaml");
    FAIL();
  } catch (const Error& e) {
    const std::string want =
        dir + "/dyn.yaml:" + std::to_string(line_of(bad, "max_stepz")) + ": lf_dynamics.max_stepz";
    EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << e.what();
  }
}

TEST(LfDynamics, AcceptsPickPlacesDeclaration) {
  const Spec spec = parse_spec(inline_pick_place_spec(), "spec.yaml");
  ASSERT_TRUE(spec.lf_dynamics);
  const LfDynamics& d = *spec.lf_dynamics;
  EXPECT_EQ(d.dims, 3);
  EXPECT_TRUE(d.border.empty());
  EXPECT_EQ(d.cell_size, 0.05);
  EXPECT_EQ(d.headings, 0);
  EXPECT_EQ(d.actions.size(), 7U);
  ASSERT_EQ(d.entities.size(), 3U);
  EXPECT_TRUE(d.entities[0].occupies && d.entities[0].keeps_connected && d.entities[0].optional);
  EXPECT_FALSE(d.entities[1].occupies);
  EXPECT_TRUE(d.entities[1].falls);
  EXPECT_EQ(d.entities[2].region, Region::kFloorOrLayer);
  EXPECT_EQ(d.entities[2].floor_probability, 0.3);
  EXPECT_EQ(d.entities[2].otherwise, 1);
  EXPECT_EQ(d.agent_apart_from, std::vector<int>{1});
  EXPECT_TRUE(d.goal_conditioned);
  ASSERT_EQ(d.goal_vectors.size(), 3U);
  EXPECT_EQ(d.goal_vectors[1].match[2], GoalMatch::kAtLeast);
}

TEST(LfDynamics, RefusesBad3DGridsTokensAndPlacements) {
  expect_pick_place_refused("size: [wall.length, wall.width, wall.height]",
                            "size: [wall.length, wall.width, wall.height, wall.length]",
                            {"lf_dynamics.grid.size", "two parameters", "or three"});
  expect_pick_place_refused("cell_size: 0.05", "cell_size: -1",
                            {"lf_dynamics.grid.cell_size", "(0, 1000]"});
  expect_pick_place_refused("cell_size: 0.05", "cel_size: 0.05",
                            {"lf_dynamics.grid.cel_size", "unknown key", "cell_size"});
  expect_pick_place_refused("headings: 0", "headings: 4",
                            {"lf_dynamics.agent.headings", "3D grid has no heading"});
  expect_pick_place_refused("max: 1, on: floor,\n", "max: 1, on: ceiling,\n",
                            {"lf_dynamics.entities[0].on", "'ceiling' is not a region",
                             "any, floor, {floor_probability: P}"});
  expect_pick_place_refused("on: {floor_probability: 0.3}", "on: {floor_probability: 1.3}",
                            {"lf_dynamics.entities[2].on.floor_probability", "[0, 1]"});
  expect_pick_place_refused("on: {floor_probability: 0.3}", "on: {floor_chance: 0.3}",
                            {"lf_dynamics.entities[2].on.floor_chance", "floor_probability"});
  expect_pick_place_refused("keeps_connected: true, optional: true",
                            "keeps_connected: true, optional: false",
                            {"lf_dynamics.entities[0].keeps_connected", "optional: true"}, false);
  expect_pick_place_refused("occupies: false, on: floor, falls: true",
                            "occupies: false, on: floor, falls: true, optional: true",
                            {"lf_dynamics.entities[1].optional", "only an entity that occupies"},
                            false);
  expect_pick_place_refused("apart_from: [cube], otherwise: cube, shape",
                            "apart_from: [cub], otherwise: cube, shape",
                            {"lf_dynamics.entities[2].apart_from", "'cub' names no entity",
                             "occupies: false listed before: cube"});
  expect_pick_place_refused(
      "apart_from: [cube], otherwise: cube, shape",
      "apart_from: [distractor], otherwise: cube, shape",
      {"lf_dynamics.entities[2].apart_from", "'distractor' occupies its cell"});
  expect_pick_place_refused("start: {apart_from: [cube], otherwise: cube}",
                            "start: {apart_from: [cube], otherwise: target, near: cube}",
                            {"lf_dynamics.agent.start.near", "apart_from, otherwise"});
  expect_pick_place_refused("name: cube, class: object, count: 1",
                            "name: distractor, class: object, count: 1",
                            {"lf_dynamics.entities[1].name", "'distractor' is already an entity"});
  expect_pick_place_refused("name: target, count: 1", "nam: target, count: 1",
                            {"lf_dynamics.entities[2].nam", "unknown key"});
  expect_pick_place_refused("name: target, count: 1", "count: 1",
                            {"lf_dynamics.entities[2].class", "missing", "name: target"}, false);
  // An occupying entity after a token.
  expect_pick_place_refused("name: target, count: 1, max: 1, occupies: false",
                            "name: target, count: 1, max: 1, occupies: true",
                            {"lf_dynamics.entities[2].occupies", "list the entities that occupy"},
                            false);
  // Spacing and connectivity redraws are 2D.
  expect_pick_place_refused("agent:\n    headings: 0",
                            "placement: {connected: true, fallback: packing}\n  agent:\n    "
                            "headings: 0",
                            {"lf_dynamics.placement", "for 2D grids"}, false);
  // 2D grids have no floor, no z and no falling.
  expect_refused("- {class: rock, count: rock.count,",
                 "- {class: rock, on: floor, count: rock.count,",
                 {"lf_dynamics.entities[1].on", "z = 0 layer of a 3D grid"});
}

TEST(LfDynamics, RefusesBadAxisMovesGraspsPositionsAndFlags) {
  expect_pick_place_refused("plus_x: [{do: [move +x]}]", "plus_x: [{do: [move +w]}]",
                            {"lf_dynamics.actions.plus_x[0].do[0]", "'move +w' is not an effect",
                             "move +x (-x, +y, -y, +z, -z), grasp ENTITY, release"});
  expect_pick_place_refused("do: [closed = 1, grasp cube]", "do: [closed = 1, grasp distractor]",
                            {"lf_dynamics.actions.toggle[0].do[1]", "grasp distractor",
                             "it occupies its cell", "cube, target"});
  expect_pick_place_refused("do: [closed = 1, grasp cube]", "do: [closed = 1, grasp cubes]",
                            {"grasp cubes: no such entity"});
  expect_pick_place_refused("positions: [agent, cube, target]", "positions: [agent, cube, targets]",
                            {"lf_dynamics.observation[0].positions", "'targets' names no entity"});
  expect_pick_place_refused("flags: [closed, \"held(cube)\"]", "flags: [closed, \"held(cub)\"]",
                            {"lf_dynamics.observation[1].flags", "'cub' names no entity",
                             "held(...) names cube, target"});
  expect_pick_place_refused("flags: [closed, \"held(cube)\"]",
                            "flags: [closed, \"held(distractor)\"]",
                            {"'distractor' occupies its cell"});
  expect_pick_place_refused("flags: [closed, \"held(cube)\"]", "flags: [closed, \"x(cube\"]",
                            {"a ')' is missing after x(..."});
  expect_pick_place_refused(
      "flags: [closed, \"held(cube)\"]", "flagz: [closed]",
      {"lf_dynamics.observation", "unknown block", "beams, counters, positions, flags"});
  // positions and goal vectors are in metres.
  expect_pick_place_refused("cell_size: 0.05", "border: wall",
                            {"lf_dynamics.observation[0].positions", "grid.cell_size"}, false);
  // A position along z in a 2D grid; a counter named like a function.
  expect_refused("craft: crafted >= 1", "craft: z(agent) >= 1",
                 {"lf_dynamics.goals.craft", "z(...) needs a 3D grid"});
  expect_refused("craft: crafted >= 1", "craft: x(tree) >= 1",
                 {"'tree' occupies its cell (only tokens move)"});
  expect_refused("stone_axe: {}", "held: {}", {"'held' is a word of the expressions"});
}

TEST(LfDynamics, RefusesBadGoalVectors) {
  expect_pick_place_refused(
      "match: [any, any, at_least]", "match: [any, any, above]",
      {"lf_dynamics.goals.pick.match", "'above' is not a test", "equal, at_least, at_most, any"});
  expect_pick_place_refused("match: [any, any, at_least]", "match: [any, at_least]",
                            {"lf_dynamics.goals.pick.match", "must list 3 tests"});
  expect_pick_place_refused("match: [any, any, at_least]", "match: [any, any, any]",
                            {"every component is 'any'"});
  expect_pick_place_refused(
      "desired: [x0(cube), y0(cube), z0(cube) + 1]", "desired: [x0(cube), y0(cube)]",
      {"lf_dynamics.goals.pick", "achieved has 3 components and desired 2"}, false);
  expect_pick_place_refused("pick_and_place: {achieved: cube, desired: target}",
                            "pick_and_place: {achieved: cube, desired: target, tolerance: 0}",
                            {"lf_dynamics.goals.pick_and_place.tolerance", "(0, 1e6]"});
  expect_pick_place_refused("pick_and_place: {achieved: cube, desired: target}",
                            "pick_and_place: {achieved: cube, desired: goal}",
                            {"lf_dynamics.goals.pick_and_place.desired", "'goal' names no entity"});
  expect_pick_place_refused("pick_and_place: {achieved: cube, desired: target}",
                            "pick_and_place: {achieved: cube, wanted: target}",
                            {"lf_dynamics.goals.pick_and_place.wanted", "unknown key"});
  // All goals are goal vectors or all predicates.
  expect_pick_place_refused("pick_and_place: {achieved: cube, desired: target}",
                            "pick_and_place: held(cube)",
                            {"lf_dynamics.goals.pick_and_place", "all predicates or all goal"});
  expect_pick_place_refused("terminates_on_goal: true", "terminates_on_goal: maybe",
                            {"lf_dynamics.terminates_on_goal"});
  // Rewards of a goal-conditioned declaration are functions of the goals: no events.
  const std::string text =
      replace(replace(inline_pick_place_spec(), "do: [closed = 0, release]",
                      "do: [closed = 0, release, event bump]"),
              "goal: {option: goal_reward, value: 1000}",
              "goal: {option: goal_reward, value: 1000}\n    events: {bump: {option: bump, value: "
              "1}}");
  try {
    parse_spec(text, "spec.yaml");
    FAIL() << "accepted an event in a goal-conditioned declaration";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("spec.yaml:" + std::to_string(line_of(text, "events: {bump")) + ":", 0), 0U)
        << msg;
    EXPECT_NE(msg.find("lf_dynamics.rewards.events.bump: a goal-conditioned declaration"),
              std::string::npos)
        << msg;
  }
}

}  // namespace
}  // namespace lfgen::oomdp
