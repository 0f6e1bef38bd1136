// checkpoint.bin, the file train() writes at each segment's end (train.h): its framing, apart
// from the trainer's state and the agent's bytes it carries, so that reading it can be tested
// and fuzzed without libtorch (fuzz/checkpoint_fuzz.cc).
//
// Layout (integers little-endian):
//   bytes 0..7    magic "LFGCKPT1"
//   bytes 8..15   J, the length of the state
//   J bytes       the trainer's state, JSON text
//   8 bytes       A, the length of the agent's state
//   A bytes       the agent's state (Agent::save_state)
// and nothing after. No libtorch here.
#pragma once

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>  // CheckpointParts holds a Json by value

#include "base/json.h"

namespace lfgen::rl {

struct CheckpointParts {
  Json state;         // the trainer's state, parsed (its fields are train.cc's business)
  std::string agent;  // the agent's bytes, as saved
};

std::string encode_checkpoint(const std::string& state_json, const std::string& agent_bytes);
// Throws lfgen::Error naming `path` when `bytes` are not a checkpoint: no magic, lengths that
// do not add up to the file's size (truncated, or extra bytes), a state that is not valid JSON
// or not an object.
CheckpointParts decode_checkpoint(std::string_view bytes, const std::string& path);

}  // namespace lfgen::rl
