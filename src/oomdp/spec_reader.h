// The spec reader's checking machinery, shared by the spec loader and the lf_dynamics reader
// (internal to lfgen::core: it exposes yaml-cpp). Every refusal is "FILE:LINE: KEY: MSG".
#pragma once

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "base/error.h"
#include "base/quote.h"

namespace lfgen::oomdp {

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

}  // namespace lfgen::oomdp
