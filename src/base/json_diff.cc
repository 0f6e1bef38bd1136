#include "base/json_diff.h"

#include <nlohmann/json.hpp>

#include "base/json_parse.h"

namespace lfgen {

namespace {

constexpr std::size_t kValueBytes = 60;

std::string value(const Json* j) {
  return j == nullptr ? "(none)" : json_excerpt(*j, kValueBytes);
}

void differences(const std::string& path, const Json* a, const Json* b,
                 std::vector<std::string>* out) {
  if (a != nullptr && b != nullptr) {
    if (*a == *b) return;
    if (a->is_object() && b->is_object()) {
      auto at = [&](const std::string& key) { return path.empty() ? key : path + "." + key; };
      for (const auto& [key, v] : a->items()) {
        const auto it = b->find(key);
        differences(at(key), &v, it == b->end() ? nullptr : &*it, out);
      }
      for (const auto& [key, v] : b->items()) {
        if (!a->contains(key)) differences(at(key), nullptr, &v, out);
      }
      return;
    }
    if (a->is_array() && b->is_array() && a->size() == b->size()) {
      for (std::size_t i = 0; i < a->size(); ++i) {
        differences(path + "[" + std::to_string(i) + "]", &(*a)[i], &(*b)[i], out);
      }
      return;
    }
  }
  out->push_back((path.empty() ? std::string("(the whole document)") : path) + " " + value(a) +
                 " -> " + value(b));
}

}  // namespace

std::vector<std::string> json_differences(const Json& before, const Json& after) {
  std::vector<std::string> out;
  differences("", &before, &after, &out);
  return out;
}

std::string describe_differences(const Json& before, const Json& after, std::size_t max_listed) {
  const auto all = json_differences(before, after);
  std::string text;
  for (std::size_t i = 0; i < all.size() && i < max_listed; ++i) {
    if (i > 0) text += ", ";
    text += all[i];
  }
  if (all.size() > max_listed) text += " and " + std::to_string(all.size() - max_listed) + " more";
  return text;
}

}  // namespace lfgen
