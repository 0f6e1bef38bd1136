#include "rl/checkpoint.h"

#include <algorithm>
#include <cstdint>

#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/json_parse.h"
#include "base/quote.h"

namespace lfgen::rl {
namespace {

constexpr char kMagic[8] = {'L', 'F', 'G', 'C', 'K', 'P', 'T', '1'};
constexpr std::size_t kLengthBytes = 8;

void put_u64(std::string& s, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}

std::uint64_t get_u64(std::string_view s, std::size_t at) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < kLengthBytes; ++i) {
    v |= static_cast<std::uint64_t>(static_cast<unsigned char>(s[at + i])) << (8 * i);
  }
  return v;
}

}  // namespace

std::string encode_checkpoint(const std::string& state_json, const std::string& agent_bytes) {
  std::string bytes(kMagic, sizeof kMagic);
  put_u64(bytes, state_json.size());
  bytes += state_json;
  put_u64(bytes, agent_bytes.size());
  bytes += agent_bytes;
  return bytes;
}

CheckpointParts decode_checkpoint(std::string_view bytes, const std::string& path) {
  const std::string file = quote(path);
  const std::string remedy = "; delete it (and its run directory's result.json) to start over";
  const std::string_view magic(kMagic, sizeof kMagic);
  if (bytes.empty()) throw Error(file + " is empty (truncated)" + remedy);
  if (bytes.substr(0, std::min(bytes.size(), magic.size())) != magic.substr(0, bytes.size())) {
    throw Error(file + " is not an lfgen checkpoint" + remedy);
  }
  if (bytes.size() < magic.size() + 2 * kLengthBytes) {
    throw Error(file + " is truncated (" + std::to_string(bytes.size()) + " bytes)" + remedy);
  }
  // Every length is checked against what is left, so that no sum can overflow.
  std::size_t at = sizeof kMagic;
  const std::uint64_t state_len = get_u64(bytes, at);
  at += kLengthBytes;
  if (state_len > bytes.size() - at - kLengthBytes) {
    throw Error(file + " is truncated (its state runs past the end)" + remedy);
  }
  const std::string_view state = bytes.substr(at, state_len);
  at += state_len;
  const std::uint64_t agent_len = get_u64(bytes, at);
  at += kLengthBytes;
  if (agent_len != bytes.size() - at) {
    throw Error(file + (agent_len > bytes.size() - at ? " is truncated" : " has extra bytes") +
                " (its agent state is " + std::to_string(agent_len) + " bytes, " +
                std::to_string(bytes.size() - at) + " are there)" + remedy);
  }
  CheckpointParts parts;
  parts.state = parse_json(state, "the state in checkpoint " + file);
  if (!parts.state.is_object()) {
    throw Error("the state in checkpoint " + file + " is not a JSON object" + remedy);
  }
  parts.agent = std::string(bytes.substr(at));
  return parts;
}

}  // namespace lfgen::rl
