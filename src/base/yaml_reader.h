// lfgen's one YAML reading kit (internal to lfgen's libraries: it exposes yaml-cpp). Every YAML
// input (the spec, its lf_dynamics declaration, agent files, experiment and fidelity configs) is
// loaded by yaml::load and read through a yaml::Reader, so that every refusal has one form:
//
//   FILE:LINE: KEY: problem; what is valid
//
// the file and the key escaped (base/quote.h), the problem quoting what it repeats of the input.
// Field tables (rl/config_fields.h) and enum tables (base/enum_table.h) read through it too.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "base/enum_table.h"
#include "base/error.h"
#include "base/quote.h"

namespace lfgen::yaml {

// The document of `text` (file `file`): refused when it is larger than `max_bytes` ("FILE: N
// bytes, more than the MAX WHAT may be", WHAT e.g. "a spec"), not UTF-8, or not YAML
// ("FILE:LINE: not valid YAML: ...").
YAML::Node load(const std::string& text, const std::string& file, const std::string& what,
                std::size_t max_bytes);

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  // Throws "FILE:LINE: KEY: MSG". The file and key are escaped here (they hold what the user
  // wrote); `msg` must quote what it repeats of the input itself.
  [[noreturn]] void fail(const YAML::Node& node, const std::string& key,
                         const std::string& msg) const {
    const int line = node.IsDefined() && node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
    if (line > 0) throw Error(fmt::format("{}:{}: {}: {}", escape(file_), line, escape(key), msg));
    throw Error(fmt::format("{}: {}: {}", escape(file_), escape(key), msg));
  }

  // A mapping key as a string; a key that is a list or a mapping is refused.
  std::string key(const YAML::Node& k, const std::string& where) const {
    const std::string at = where.empty() ? "(top level)" : where;
    if (!k.IsScalar()) fail(k, at, "a key must be a plain name, not a list or mapping");
    return utf8(k, at);
  }

  // The scalar, which must be UTF-8 (an escape such as "\uD800" can make one that is not).
  std::string utf8(const YAML::Node& node, const std::string& key) const {
    if (first_invalid_utf8(node.Scalar()) != std::string::npos) {
      fail(node, key, quote(node.Scalar()) + " is not UTF-8 text");
    }
    return node.Scalar();
  }

  // Refuses any key of `map` not in `allowed`, and keys given twice.
  void check_keys(const YAML::Node& map, const std::string& where,
                  const std::vector<std::string>& allowed) const {
    std::set<std::string> seen;
    for (const auto& kv : map) {
      const auto k = key(kv.first, where);
      const std::string key = where.empty() ? k : where + "." + k;
      if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
        fail(kv.first, key, fmt::format("unknown key; valid keys here: {}", join(allowed)));
      }
      if (!seen.insert(k).second) fail(kv.first, key, "given twice; give it once");
    }
  }

  YAML::Node require(const YAML::Node& map, const std::string& name, const std::string& where,
                     const std::string& hint) const {
    YAML::Node n = map[name];
    if (!n.IsDefined() || n.IsNull()) {
      fail(map, where.empty() ? name : where + "." + name, "missing; " + hint);
    }
    return n;
  }

  YAML::Node require_map(const YAML::Node& node, const std::string& key,
                         const std::string& hint) const {
    if (!node.IsMap()) fail(node, key, "must be a mapping; " + hint);
    return node;
  }

  std::string string(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, key, "must be a string");
    return utf8(node, key);
  }

  double number(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, key, "must be a number");
    double v = 0.0;
    if (!YAML::convert<double>::decode(node, v)) {
      fail(node, key, fmt::format("{} is not a number", quote(node.Scalar())));
    }
    if (!std::isfinite(v)) {
      fail(node, key, fmt::format("{} is not a finite number", quote(node.Scalar())));
    }
    return v;
  }

  // An integer of at most 9e15 in magnitude (exact as a double).
  long long integer(const YAML::Node& node, const std::string& key) const {
    const double v = number(node, key);
    if (v != std::floor(v) || std::fabs(v) > 9e15) {
      fail(
          node, key,
          fmt::format("{} is not an integer (of at most 9e15 in magnitude)", quote(node.Scalar())));
    }
    return static_cast<long long>(v);
  }

  // An integer in [min, max].
  long long integer(const YAML::Node& node, const std::string& key, long long min,
                    long long max) const {
    double v = 0;
    if (!node.IsScalar() || !YAML::convert<double>::decode(node, v) || !std::isfinite(v) ||
        v != std::floor(v) || v < static_cast<double>(min) || v > static_cast<double>(max)) {
      fail(node, key, fmt::format("must be an integer in {}..{}", min, max));
    }
    return static_cast<long long>(v);
  }

  // One of an enum's names (base/enum_table.h); else "unknown WHAT 'x': valid ones are ...".
  template <class E, std::size_t N>
  E choice(const YAML::Node& node, const std::string& key, const EnumTable<E, N>& table) const {
    if (!node.IsScalar()) fail(node, key, "must be one of " + table.alternatives());
    const std::string s = utf8(node, key);
    for (const auto& [v, n] : table.entries) {
      if (s == n) return v;
    }
    try {
      table.parse(s);
    } catch (const Error& e) {
      fail(node, key, e.what());
    }
    return table.entries[0].first;  // not reached: parse() refused `s`
  }

  bool boolean(const YAML::Node& node, const std::string& key) const {
    bool b = false;
    if (!node.IsScalar() || !YAML::convert<bool>::decode(node, b)) {
      fail(node, key, "must be true or false");
    }
    return b;
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

}  // namespace lfgen::yaml
