// EnumTable: an enum's names, written once. Every reader and writer of an enum (YAML configs,
// config.json, help texts, messages) goes through its table, so a name cannot be known to one
// and not to another:
//
//   inline constexpr EnumTable<Activation, 2> kActivations{
//       "activation", {{{Activation::kRelu, "relu"}, {Activation::kTanh, "tanh"}}}};
//   kActivations.name(Activation::kTanh)   // "tanh"
//   kActivations.parse("relu")             // Activation::kRelu; else lfgen::Error
//                                          // "unknown activation 'x': valid ones are relu, tanh"
//   kActivations.alternatives()            // "relu or tanh"
//
// An enum whose table is found by argument lookup (`constexpr const auto& table_of(E)` beside
// the enum) has name_of(e) and parse_enum<E>(s) too, and the field tables read and write it.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>

#include "base/error.h"
#include "base/quote.h"

namespace lfgen {

template <class E, std::size_t N>
struct EnumTable {
  const char* what;  // what the enum is, in messages: "activation"
  std::array<std::pair<E, const char*>, N> entries;
  // The "valid ones are ..." text of parse()'s refusal; nullptr: the names, comma-separated.
  const char* valid = nullptr;

  const char* name(E e) const {
    for (const auto& [v, n] : entries) {
      if (v == e) return n;
    }
    return "?";
  }

  E parse(std::string_view s) const {
    for (const auto& [v, n] : entries) {
      if (s == n) return v;
    }
    throw Error("unknown " + std::string(what) + " " + quote(s) + ": valid ones are " +
                (valid != nullptr ? std::string(valid) : names(", ")));
  }

  // "a, b, c" with `separator` between the names.
  std::string names(std::string_view separator) const {
    std::string s;
    for (const auto& [v, n] : entries) s += (s.empty() ? "" : std::string(separator)) + n;
    return s;
  }

  // "a, b or c".
  std::string alternatives() const {
    std::string s;
    for (std::size_t i = 0; i < N; ++i) {
      s += (i == 0 ? "" : i + 1 == N ? " or " : ", ") + std::string(entries[i].second);
    }
    return s;
  }
};

// The name of `e` in its table (table_of(E), found by argument lookup).
template <class E>
const char* name_of(E e) {
  return table_of(e).name(e);
}

// The value named `s` in E's table; throws lfgen::Error naming the valid ones.
template <class E>
E parse_enum(std::string_view s) {
  return table_of(E{}).parse(s);
}

}  // namespace lfgen
