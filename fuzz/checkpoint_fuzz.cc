// Fuzz target `checkpoint`: a run directory's checkpoint.bin, read by rl::decode_checkpoint
// (magic, lengths, the trainer's state as JSON). What it accepts must encode back to the same
// parts. The agent's bytes go to libtorch's archive reader, which this target leaves out: it
// is not lfgen's code, and linking libtorch into a libFuzzer binary would make every target
// slow to build (see fuzz/README.md).
#include <nlohmann/json.hpp>

#include "fuzz/fuzz_target.h"
#include "rl/checkpoint.h"

namespace lfgen::fuzz {
namespace {

void checkpoint_target(std::string_view input) {
  refusal_allowed([&] {
    const rl::CheckpointParts parts = rl::decode_checkpoint(input, "run/checkpoint.bin");
    const std::string again = rl::encode_checkpoint(parts.state.dump(), parts.agent);
    const rl::CheckpointParts back = rl::decode_checkpoint(again, "run/checkpoint.bin");
    LFGEN_CHECK(back.state == parts.state && back.agent == parts.agent);
  });
}

}  // namespace
}  // namespace lfgen::fuzz

LFGEN_FUZZ_TARGET("checkpoint", lfgen::fuzz::checkpoint_target)
