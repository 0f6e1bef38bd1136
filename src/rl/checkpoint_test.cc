// checkpoint.bin's framing (rl/checkpoint.h): round trip, and a clear error naming the file
// for every way the bytes can be wrong; and train() refusing a checkpoint whose counters are
// out of range instead of indexing with them.
#include "rl/checkpoint.h"

#include <unistd.h>

#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/files.h"
#include "rl/ppo_config.h"
#include "rl/test_envs_test.h"
#include "rl/train.h"

namespace lfgen::rl {
namespace {

namespace fs = std::filesystem;

std::string refusal(const std::string& bytes) {
  try {
    decode_checkpoint(bytes, "run/checkpoint.bin");
  } catch (const Error& e) {
    return e.what();
  }
  return "(accepted)";
}

std::string u64(std::uint64_t v) {
  std::string s;
  for (int i = 0; i < 8; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  return s;
}

TEST(Checkpoint, RoundTrip) {
  const std::string bytes = encode_checkpoint(R"({"task":1})", std::string("\0\x01zip", 5));
  const CheckpointParts p = decode_checkpoint(bytes, "c.bin");
  EXPECT_EQ(p.state["task"], 1);
  EXPECT_EQ(p.agent, std::string("\0\x01zip", 5));
  EXPECT_EQ(bytes.substr(0, 8), "LFGCKPT1");
}

TEST(Checkpoint, EveryKindOfDamageIsNamed) {
  const std::string good = encode_checkpoint(R"({"task":1})", "agent");
  EXPECT_NE(refusal("").find("'run/checkpoint.bin' is empty"), std::string::npos);
  EXPECT_NE(refusal("{\"task\": 1}").find("'run/checkpoint.bin' is not an lfgen checkpoint"),
            std::string::npos);
  EXPECT_NE(refusal("XFGCKPT1" + good.substr(8)).find("not an lfgen checkpoint"),
            std::string::npos);
  for (std::size_t cut : {good.size() - 1, good.size() - 5, std::size_t{20}, std::size_t{5}}) {
    EXPECT_NE(refusal(good.substr(0, cut)).find("truncated"), std::string::npos) << cut;
  }
  EXPECT_NE(refusal(good + "x").find("extra bytes"), std::string::npos);
  // Lengths near 2^64: the sum with the header used to wrap around and pass the size check.
  EXPECT_NE(refusal("LFGCKPT1" + u64(~0ULL - 7) + "{}" + u64(0)).find("truncated"),
            std::string::npos);
  EXPECT_NE(refusal("LFGCKPT1" + u64(2) + "{}" + u64(~0ULL)).find("truncated"), std::string::npos);
  EXPECT_NE(refusal("LFGCKPT1" + u64(3) + "{x}" + u64(0)).find("is not valid JSON"),
            std::string::npos);
  EXPECT_NE(refusal("LFGCKPT1" + u64(2) + "[]" + u64(0)).find("not a JSON object"),
            std::string::npos);
}

TEST(Checkpoint, TrainRefusesCountersOutOfRange) {
  const fs::path dir =
      fs::temp_directory_path() / ("lfgen_ckpt_" + std::to_string(static_cast<long>(getpid())));
  fs::remove_all(dir);
  AgentConfig c;
  c.section<PpoConfig>().num_envs = 4;
  c.section<PpoConfig>().rollout_steps = 32;
  const auto task = testing::small_navigate_task();
  const std::vector<TrainTask> tasks = {train_task({"crafter_grid", task, {}})};
  auto make = [&] {
    auto e = env::make_env("crafter_grid", task);
    return make_agent(c, e->observation_space(), e->action_space(), 1);
  };
  RunOptions run;
  run.dir = dir.string();
  run.checkpoint_every = 128;
  run.stop_after_updates = 3;  // cut after a checkpoint was written
  auto a = make();
  ASSERT_FALSE(train(*a, tasks, StopCriterion{}, 100'000, run).finished);
  const fs::path ckpt = dir / "checkpoint.bin";
  CheckpointParts parts = decode_checkpoint(read_file(ckpt.string()), ckpt.string());
  parts.state["task"] = 7;  // past the one task
  write_file_atomic(ckpt.string(), encode_checkpoint(parts.state.dump(), parts.agent));
  auto b = make();
  try {
    train(*b, tasks, StopCriterion{}, 100'000, run);
    FAIL() << "a checkpoint pointing past the task list was used";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("checkpoint.bin"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lfgen::rl
