// What a refused declaration tells its author (issue 39's held-out domain): the file, the line
// and the key, list indices in keys, the author's own text (not lfgen's rewrite of it), the token
// that is wrong, events without reward, env options the declaration does not have, and
// counters' bounds against the observation's. On treasure.yaml, a declared domain with no C++.
#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "base/error.h"
#include "base/files.h"
#include "oomdp/spec.h"

namespace lfgen::oomdp {
namespace {

const std::string kTreasure =
    read_file(std::string(LFGEN_SOURCE_DIR) + "/src/domains/treasure/treasure.yaml");

// treasure.yaml with `from` replaced by `to` (which must be there once).
std::string treasure_with(const std::string& from, const std::string& to) {
  std::string s = kTreasure;
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  EXPECT_EQ(s.find(from, at + 1), std::string::npos) << "not unique: " << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

// The 1-based line of the first `snippet` in `text`.
int line_in(const std::string& text, const std::string& snippet) {
  const auto at = text.find(snippet);
  EXPECT_NE(at, std::string::npos) << snippet;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

// The refusal of `text`; it must begin "spec.yaml:LINE: KEY: ", LINE the line of `at`.
std::string refusal(const std::string& text, const std::string& at, const std::string& key) {
  try {
    parse_spec(text, "spec.yaml");
  } catch (const Error& e) {
    std::string msg = e.what();
    const std::string head = "spec.yaml:" + std::to_string(line_in(text, at)) + ": " + key + ": ";
    EXPECT_EQ(msg.rfind(head, 0), 0U) << "not at " << head << ": " << msg;
    return msg;
  }
  ADD_FAILURE() << "accepted: " << at;
  return "";
}

void expect_has(const std::string& msg, const std::vector<std::string>& parts) {
  for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << p << " not in " << msg;
}

TEST(LfDynamicsMessages, TreasureIsAccepted) {
  const Spec spec = parse_spec(kTreasure, "spec.yaml");
  ASSERT_TRUE(spec.lf_dynamics);
  EXPECT_EQ(spec.lf_dynamics->option_names(),
            (std::vector<std::string>{"max_steps", "step_reward", "goal_reward", "key_bonus"}));
}

TEST(LfDynamicsMessages, AnEventWithoutRewardNamesItsActionLineAndKey) {
  const std::string text = treasure_with("\"event first_key if keys_found == 1\"",
                                         "\"event first_key if keys_found == 1\", event poked");
  const std::string msg = refusal(text, "event poked", "lf_dynamics.actions.pick_up[0].do[4]");
  expect_has(msg, {"action 'pick_up' raises event 'poked', which has no reward",
                   "lf_dynamics.rewards.events", "declared: first_key"});
}

TEST(LfDynamicsMessages, AnUnknownEnvOptionIsRefusedWhenTheSpecIsLoaded) {
  const std::string text = kTreasure + "env: {lf: {max_steps: 50, key_bonsu: 5}}\n";
  const std::string msg = refusal(text, "key_bonsu", "env.lf.key_bonsu");
  expect_has(msg,
             {"declared_grid has no option 'key_bonsu'",
              "the declaration's options are: max_steps, step_reward, goal_reward, key_bonus"});
  // The declaration's own options are accepted.
  const std::string ok = kTreasure + "env: {lf: {max_steps: 50, key_bonus: 5}}\n";
  const Spec spec = parse_spec(ok, "spec.yaml");
  EXPECT_EQ(spec.env_options.at("lf").at("key_bonus"), 5.0);
  EXPECT_EQ(spec.env_option_lines.at("lf").at("key_bonus"), line_in(ok, "key_bonus: 5"));
}

TEST(LfDynamicsMessages, AnUnquotedCommaIsQuotedAsWrittenWithAHint) {
  // In a [...] list YAML cuts "keys -= min(keys, 1)" into "keys -= min(keys" and "1)".
  const std::string text = treasure_with("keys -= 1,", "keys -= min(keys, 1),");
  const std::string msg = refusal(text, "keys -= min(keys", "lf_dynamics.actions.open[0].do[1]");
  expect_has(msg, {"in 'keys -= min(keys'", "quote the whole text", "\"hp -= min(hp, 1)\""});
  EXPECT_EQ(msg.find("-(min"), std::string::npos) << "lfgen's rewrite quoted: " << msg;
  // Quoted, it is an effect.
  EXPECT_NO_THROW(parse_spec(treasure_with("keys -= 1,", "\"keys -= min(keys, 1)\","), "s.yaml"));
  // An error in a -= value quotes the effect as written.
  const std::string typo = refusal(treasure_with("keys -= 1,", "keys -= kyes,"), "keys -= kyes",
                                   "lf_dynamics.actions.open[0].do[1]");
  expect_has(typo, {"in 'keys -= kyes'", "'kyes' names no counter"});
}

TEST(LfDynamicsMessages, AWordWhereAValueBelongsIsPointedAt) {
  const std::string text = treasure_with("faced(chest) and keys", "faced(chest) and and keys");
  const std::string msg = refusal(text, "and and", "lf_dynamics.actions.open[0].when");
  expect_has(msg, {"a value is missing before 'and'", "(at 'and keys >= 1')"});
  EXPECT_EQ(msg.find("names no counter"), std::string::npos) << msg;
  const std::string no = refusal(treasure_with("faced(chest) and keys", "keys + not keys"),
                                 "keys + not", "lf_dynamics.actions.open[0].when");
  expect_has(no, {"'not' stands inside an operand", "'not n == 1' is 'not (n == 1)'"});
}

TEST(LfDynamicsMessages, KeysUnderListsCarryTheirIndex) {
  refusal(treasure_with("count: chest.count", "count: chest.size"), "chest.size",
          "lf_dynamics.entities[1].count");
  refusal(treasure_with("range: 23", "range: 0"), "range: 0", "lf_dynamics.observation[0].range");
  refusal(treasure_with("- when: faced(key)", "- when: faced(door)"), "faced(door)",
          "lf_dynamics.actions.pick_up[0].when");
  // An entity named by its class: the class's line and key.
  refusal(treasure_with("{class: chest, count: chest.count", "{class: agent, count: chest.count"),
          "{class: agent, count", "lf_dynamics.entities[1].class");
}

TEST(LfDynamicsMessages, AnObservedCounterWhoseMaxIsAboveHighIsRefused) {
  // Counters are held in [0, max]; the block's bounds [0, high] must hold every value.
  const std::string text = treasure_with("chests_opened: {max: 16}", "chests_opened: {}");
  const std::string msg = refusal(text, "], high: 16}", "lf_dynamics.observation[1].high");
  expect_has(msg, {"counter 'chests_opened' may reach its max 64, above high 16",
                   "give high: 64 or more, or chests_opened: {max: 16} or less"});
  // Without high, the default 64 holds the default max.
  EXPECT_NO_THROW(parse_spec(treasure_with("], high: 16}", "]}"), "s.yaml"));
}

}  // namespace
}  // namespace lfgen::oomdp
