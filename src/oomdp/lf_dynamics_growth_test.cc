// The declared format's endings and map features (fails:, {if, do, else}, remove TOKEN, on(E),
// triggers:, entities[].at, agent.start.at) and curriculum.requires relations: the dungeon
// test spec is accepted as compiled, and each bad use is refused with the file, the line, the
// key and what would be valid.
#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/files.h"
#include "oomdp/spec.h"

namespace lfgen::oomdp {
namespace {

const std::string kDungeon =
    std::string(LFGEN_SOURCE_DIR) + "/src/domains/declared/testdata/dungeon.yaml";

std::string dungeon_text() {
  return read_file(kDungeon);
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) s.replace(pos, from.size(), to);
  return s;
}

int line_of(const std::string& text, const std::string& snippet) {
  const auto pos = text.find(snippet);
  EXPECT_NE(pos, std::string::npos) << snippet;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
}

// Replaces `from` by `to` in the dungeon spec and expects a refusal at the line of `at` (default:
// the first line of `to`) whose message holds each of `parts`.
void expect_refused(const std::string& from, const std::string& to,
                    const std::vector<std::string>& parts, const std::string& at = "") {
  const std::string text = replaced(dungeon_text(), from, to);
  try {
    parse_spec(text, "dungeon.yaml");
    FAIL() << "accepted: " << to;
  } catch (const Error& e) {
    const std::string msg = e.what();
    const std::string where = at.empty() ? to.substr(0, to.find('\n')) : at;
    const std::string prefix = "dungeon.yaml:" + std::to_string(line_of(text, where)) + ":";
    EXPECT_EQ(msg.rfind(prefix, 0), 0U) << "not at " << prefix << ": " << msg;
    for (const auto& p : parts) {
      EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
    }
  }
}

TEST(LfDynamicsGrowth, AcceptsTheDungeon) {
  const Spec spec = parse_spec(dungeon_text(), kDungeon);
  ASSERT_TRUE(spec.lf_dynamics);
  const LfDynamics& d = *spec.lf_dynamics;
  ASSERT_EQ(d.fails.size(), 1U);
  EXPECT_EQ(d.fails[0].name, "burned");
  EXPECT_EQ(d.fails[0].option, "burn_reward");
  EXPECT_EQ(d.fails[0].reward, -10.0);
  ASSERT_EQ(d.triggers.size(), 1U);
  ASSERT_EQ(d.triggers[0].effects.size(), 4U);
  EXPECT_EQ(d.triggers[0].effects[0].kind, EffectKind::kRemoveToken);
  EXPECT_EQ(d.triggers[0].effects[0].index, d.entity_named("key"));
  // key_found is the first rewarded event: the trigger's effect names it, not `opened`.
  EXPECT_EQ(d.events[d.triggers[0].effects[3].index].name, "key_found");
  // open: [kIf(keys >= 1, 4), remove faced, keys -= 1, event opened, kJump(1), bumps += 1].
  const auto& open = d.actions[3].rules[0].effects;
  ASSERT_EQ(open.size(), 6U);
  EXPECT_EQ(open[0].kind, EffectKind::kIf);
  EXPECT_EQ(open[0].amount, 4);
  EXPECT_EQ(open[4].kind, EffectKind::kJump);
  EXPECT_EQ(open[4].amount, 1);
  EXPECT_EQ(d.events[open[3].index].name, "opened");
  EXPECT_EQ(d.entities[d.entity_named("lava")].at.size(), 2U);
  EXPECT_EQ(d.agent_at.size(), 2U);
  EXPECT_EQ(d.agent_heading, 0);
  // The relation: escape needs key.count >= door.count.
  const auto& escape = spec.curriculum.requirements.at("escape").any_of.at(0).at(0);
  EXPECT_EQ(escape.ref.str(), "key.count");
  EXPECT_EQ(escape.of.str(), "door.count");
  EXPECT_EQ(escape.min, 0.0);
  const Json j = spec_content_json(spec);
  EXPECT_EQ(j["curriculum"]["requirements"]["escape"][0][0]["of"], "door.count");
  EXPECT_FALSE(j["curriculum"]["requirements"]["collect"][0][0].contains("of"));
}

TEST(LfDynamicsGrowth, RelationsDecideWhetherATaskMeetsItsGoal) {
  const Spec spec = parse_spec(dungeon_text(), kDungeon);
  const Task t = spec.target;  // 1 key, 1 door
  EXPECT_TRUE(spec.curriculum.meets_requirements(t));
  EXPECT_FALSE(spec.curriculum.meets_requirements(t.with_value("keys", "count", 0)));
  EXPECT_TRUE(spec.curriculum.meets_requirements(
      t.with_value("keys", "count", 0).with_value("doors", "count", 0)));
  // door.count + 1 (the target given 2 keys to keep it).
  const Spec plus = parse_spec(
      replaced(replaced(dungeon_text(), "{key.count: door.count}", "{key.count: door.count + 1}"),
               "keys: {class: key, count: 1}", "keys: {class: key, count: 2}"),
      kDungeon);
  EXPECT_TRUE(plus.curriculum.meets_requirements(t.with_value("keys", "count", 2)));
  EXPECT_FALSE(plus.curriculum.meets_requirements(t.with_value("keys", "count", 1)));
  // Another goal's tasks are not bound by it.
  EXPECT_TRUE(plus.curriculum.meets_requirements(t.with_goal("collect")));
  const Spec minus = parse_spec(
      replaced(dungeon_text(), "{key.count: door.count}", "{key.count: \"door.count - 1\"}"),
      kDungeon);
  EXPECT_TRUE(minus.curriculum.meets_requirements(t.with_value("keys", "count", 0)));
}

TEST(LfDynamicsGrowth, RefusesBadRelations) {
  expect_refused(
      "{key.count: door.count}", "{key.count: door.cnt}",
      {"curriculum.requires.escape.key.count", "'door.cnt' names no parameter", "door.count"});
  expect_refused("{key.count: door.count}", "{key.count: key.count}",
                 {"curriculum.requires.escape.key.count", "compares key.count with itself"});
  expect_refused("{key.count: door.count}", "{key.count: \"door.count * 2\"}",
                 {"curriculum.requires.escape.key.count", "'door.count * 2' is not a relation",
                  "door.count + 1"});
  expect_refused("{key.count: door.count}", "{key.count: room}",
                 {"curriculum.requires.escape.key.count", "class.parameter"});
  // The target itself must keep it.
  expect_refused("{key.count: door.count}", "{key.count: door.count + 1}",
                 {"the target task does not meet its goal's requirements"}, "  goal: escape");
}

TEST(LfDynamicsGrowth, RefusesBadFailures) {
  const std::string f = "burned: {when: on(lava), option: burn_reward, value: -10}";
  expect_refused(f, "burned: {when: on(lava), option: burn_reward}",
                 {"lf_dynamics.fails.burned.value", "missing", "value: -10"});
  expect_refused(f, "burned: {when: true, value: -10}",
                 {"lf_dynamics.fails.burned.when", "'true' is always true"});
  expect_refused(f, "burned: {when: 1 > 2, value: -10}",
                 {"lf_dynamics.fails.burned.when", "always false"});
  expect_refused(f, "burned: {when: on(lava), option: step_reward, value: -10}",
                 {"lf_dynamics.fails.burned.option", "'step_reward' is already the option"});
  expect_refused(f, "burned: {when: on(lava), option: key_found, value: -10}",
                 {"lf_dynamics.fails.burned.option", "'key_found' is already the option"});
  expect_refused(f, "burned: {when: on(lava), value: -10, reward: 3}",
                 {"lf_dynamics.fails.burned.reward", "unknown key", "when, option, value"});
  expect_refused(f, "burned: {when: on(magma), value: -10}",
                 {"lf_dynamics.fails.burned.when", "'magma' names no entity", "exit, lava, key"});
  expect_refused(f, "burned: [on(lava)]", {"lf_dynamics.fails.burned", "must be a mapping"});
}

TEST(LfDynamicsGrowth, RefusesFailuresInAGoalConditionedDeclaration) {
  const std::string pp = std::string(LFGEN_SOURCE_DIR) + "/src/domains/pick_place/";
  std::string text = read_file(pp + "pick_place.yaml") + "lf_dynamics:\n";
  std::istringstream decl(read_file(pp + "declared/lf_dynamics.yaml"));
  for (std::string line; std::getline(decl, line);) text += "  " + line + "\n";
  text += "  fails:\n    dropped: {when: z(cube) > 3, value: -1}\n";
  try {
    parse_spec(text, "pp.yaml");
    FAIL() << "accepted fails in a goal-conditioned declaration";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("pp.yaml:" + std::to_string(line_of(text, "dropped:")) + ":", 0), 0U)
        << msg;
    EXPECT_NE(msg.find("lf_dynamics.fails.dropped: a goal-conditioned declaration"),
              std::string::npos)
        << msg;
  }
}

TEST(LfDynamicsGrowth, RefusesBadConditionalEffects) {
  const std::string c = "          - if: keys >= 1\n";
  expect_refused(c, "          - if: true\n",
                 {"lf_dynamics.actions.open[0].do[0].if", "always true", "without the if"});
  expect_refused(c, "          - if: 2 < 1\n",
                 {"lf_dynamics.actions.open[0].do[0].if", "always false"});
  expect_refused(c, "          - if: keys >=\n",
                 {"lf_dynamics.actions.open[0].do[0].if", "it ends where a value is expected"});
  expect_refused(c, "          - when: keys >= 1\n",
                 {"lf_dynamics.actions.open[0].do[0].when", "unknown key", "if, do, else"});
  expect_refused("            else: [bumps += 1]", "            else: []",
                 {"lf_dynamics.actions.open[0].do[0].else", "list at least one effect"});
  expect_refused("            do: [remove faced, keys -= 1, event opened]", "            do: []",
                 {"lf_dynamics.actions.open[0].do[0].do", "list at least one effect"});
  expect_refused(
      "            else: [bumps += 1]", "            else: [bumps += ]",
      {"lf_dynamics.actions.open[0].do[0].else", "in 'bumps +=': the expression is empty"});
  // Nested deeper than 8.
  std::string deep = "[move forward]";
  for (int i = 0; i < 9; ++i) deep = "[{if: keys >= 1, do: " + deep + "}]";
  expect_refused("      - do: [move forward]", "      - do: " + deep,
                 {"lf_dynamics.actions.forward[0].do[0]", "nest at most 8 deep"});
}

TEST(LfDynamicsGrowth, RefusesBadRemovalsTriggersAndOn) {
  const std::string t = "      do: [remove key, keys += 1, found += 1, event key_found]";
  expect_refused(
      t, "      do: [remove pillar, keys += 1, found += 1, event key_found]",
      {"lf_dynamics.triggers[0].do[0]", "remove 'pillar': it occupies its cell", "remove faced"});
  expect_refused(
      t, "      do: [remove ghost, keys += 1, found += 1, event key_found]",
      {"lf_dynamics.triggers[0].do[0]", "remove 'ghost': no such entity", "exit, lava, key"});
  expect_refused("    - when: on(key)", "    - when: on(pillar)",
                 {"lf_dynamics.triggers[0].when", "'pillar' occupies its cell", "on(...)"});
  expect_refused("    - when: on(key)", "    - when: 1 == 2",
                 {"lf_dynamics.triggers[0].when", "always false: it can never fire"});
  expect_refused("    - when: on(key)", "    - if: on(key)",
                 {"lf_dynamics.triggers[0].if", "unknown key", "when, do"});
  expect_refused(t, "      do: [remove key, keys += 1, found += 1, event key_lost]",
                 {"lf_dynamics.triggers[0].do[3]", "'key_lost', which has no reward"});
  expect_refused(t, "      do: []", {"lf_dynamics.triggers[0].do", "list at least one effect"});
  expect_refused("  triggers:\n    - when: on(key)\n" + t + "\n", "  triggers: {when: on(key)}\n",
                 {"lf_dynamics.triggers", "must be a list of rules"});
  expect_refused("      bumps: {max: 100}", "      bumps: {max: 100}\n      on: {}",
                 {"lf_dynamics.agent.counters.on", "is a word of the expressions"}, "      on: {}");
  // on() reads the state: not in an entity's count.
  expect_refused("count: key.count, max: 2", "count: on(key), max: 2",
                 {"lf_dynamics.entities[4].count", "on(...) reads the episode's state"});
}

TEST(LfDynamicsGrowth, RefusesBadFixedCells) {
  expect_refused("at: [1, i]}", "at: [1]}",
                 {"lf_dynamics.entities[3].at", "must be a cell [X, Y]", "i (the instance's index"},
                 "- {class: lava");
  expect_refused("at: [1, i]}", "at: [keys, i]}",
                 {"lf_dynamics.entities[3].at", "'keys' is not class.parameter"}, "- {class: lava");
  expect_refused("at: [1, i]}", "at: [x(agent), i]}",
                 {"lf_dynamics.entities[3].at", "x(...) reads the episode's state"},
                 "- {class: lava");
  expect_refused("apart_from: [exit, lava, key]}", "apart_from: [exit, lava, key], at: [0, 1]}",
                 {"lf_dynamics.entities[4].at", "apart_from has no meaning"}, "- {class: key");
  expect_refused("start: {at: [0, 0], heading: 0}", "start: {at: [i, 0], heading: 0}",
                 {"lf_dynamics.agent.start.at", "'i' is not class.parameter"});
  expect_refused("start: {at: [0, 0], heading: 0}", "start: {at: [0, 0], heading: 4}",
                 {"lf_dynamics.agent.start.heading", "0..3"});
  expect_refused("start: {at: [0, 0], heading: 0}", "start: {at: [0, 0], apart_from: [exit]}",
                 {"lf_dynamics.agent.start.at", "apart_from and otherwise have no meaning"});
  expect_refused("grid: {size: [room.width, room.height], limits: [3, 6], border: room}",
                 "grid: {size: [room.width, room.height], limits: [3, 6], border: room}\n"
                 "  placement: {spacing: no_shared_edge, fallback: packing}",
                 {"lf_dynamics.entities[0].at", "not kept by placement's spacing"},
                 "- {name: pillar");
  expect_refused("    headings: 4", "    headings: 0",
                 {"lf_dynamics.agent.start.heading", "no heading"}, "start: {at:");
}

}  // namespace
}  // namespace lfgen::oomdp
