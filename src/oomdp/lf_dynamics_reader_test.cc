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
void expect_refused(const std::string& from, const std::string& to,
                    const std::vector<std::string>& parts, bool at_line = true) {
  const std::string text = replace(inline_spec(), from, to);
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
                 {"lf_dynamics.entities.layuot", "valid keys here: class, count, max, layout"});
  expect_refused("attempts: 64", "tries: 64", {"lf_dynamics.placement.tries", "attempts"});
  expect_refused("{option: break_bonus, value: 50, source_tasks_only: true}",
                 "{option: break_bonus, value: 50, source_only: true}",
                 {"source_only", "source_tasks_only"});
}

TEST(LfDynamics, RefusesClassesAndParametersThatDoNotExist) {
  expect_refused("- {class: rock,", "- {class: stone,",
                 {"lf_dynamics.entities.class", "'stone' names no class", "tree, rock"});
  expect_refused("count: rock.count", "count: rock.size",
                 {"lf_dynamics.entities.count", "'rock.size' names no parameter",
                  "the parameters of rock are: rock.count"});
  expect_refused("size: [wall.width, wall.height]", "size: [wall.width, wall.depth]",
                 {"lf_dynamics.grid.size", "'wall.depth' names no parameter", "wall.height"});
  expect_refused("wood: {init: agent.wood, max: 16}", "wood: {init: agent.logs, max: 16}",
                 {"lf_dynamics.agent.counters.wood.init", "agent.wood, agent.stone"});
  expect_refused(
      "faced(crafting_table) and wood >= 2", "faced(crafting_table) and wod >= 2",
      {"lf_dynamics.actions.craft.when", "'wod' names no counter", "wood, stone, stone_axe"});
  expect_refused("classes: [wall, tree, rock, crafting_table]",
                 "classes: [wall, tree, rock, table]",
                 {"lf_dynamics.observation.classes", "'table' names no class"});
  expect_refused("counters: [wood, stone, stone_axe]", "counters: [wood, stone, axe]",
                 {"lf_dynamics.observation.counters", "'axe' names no counter"});
}

TEST(LfDynamics, RefusesRulesThatCanNeverFire) {
  // A class that is never on the grid.
  expect_refused("- when: faced(rock)", "- when: faced(agent)",
                 {"lf_dynamics.actions.break.when", "class 'agent' is never on the grid",
                  "on the grid are: wall, tree, rock, crafting_table, any"});
  // A condition that is always false.
  expect_refused("- when: faced(rock)", "- when: 1 > 2",
                 {"lf_dynamics.actions.break.when", "always false", "can never fire"});
  // A rule after one that always fires.
  expect_refused("- when: faced(tree)", "- when: 1 < 2",
                 {"lf_dynamics.actions.break", "can never fire", "the rule before it"}, false);
  // An event that no rule raises, and an event raised without a reward.
  expect_refused("\"event useful_break if rocks_broken <= min(1, rock.count)\"",
                 "\"event useless_break if rocks_broken <= min(1, rock.count)\"",
                 {"event 'useless_break' is raised but has no reward", "declared: useful_break"},
                 false);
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
                 {"lf_dynamics.actions.forward.do", "'move backward' is not an effect",
                  "move forward, turn left"});
  expect_refused(
      "count: tree.count", "count: tree.count + wood",
      {"lf_dynamics.entities.count", "'wood' is not class.parameter", "task parameters only"});
  expect_refused("{spacing: no_shared_edge, connected: true, attempts: 64, fallback: packing}",
                 "{spacing: no_shared_edge, connected: true, attempts: 64}",
                 {"lf_dynamics.placement.fallback", "fallback: packing"});
  expect_refused("beams: 8,", "beams: 6,", {"lf_dynamics.observation.beams", "must be 8"});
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

}  // namespace
}  // namespace lfgen::oomdp
