// The field tables of rl's configs (internal to src/rl: it exposes yaml-cpp). A table lists a
// config struct's fields once, each with its limit:
//
//   struct PpoTable {
//     template <class F>
//     static void fields(PpoConfig& c, F&& f) {
//       f("num_envs", c.num_envs, Positive{kMaxEnvs});
//       f("gamma", c.gamma, InRange{0, 1});
//     }
//   };
//
// and that one table serves YAML reading (every key checked, an unknown one refused with the
// valid ones), JSON writing and reading (config.json), and the range checks. FieldSection<C>
// turns a table into the SectionType of an algorithm's entry (rl/algorithm.h).
#pragma once

#include <climits>
#include <cmath>
#include <optional>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/quote.h"
#include "base/yaml_reader.h"
#include "rl/algorithm.h"
#include "rl/config.h"

namespace lfgen::rl::fields {

// ---- limits ----------------------------------------------------------------------------------

inline constexpr long long kUnbounded = LLONG_MAX;
struct NoLimit {};
// An integer > 0 and at most `max`.
struct Positive {
  long long max = kUnbounded;
};
// An integer >= 0 and at most `max`.
struct NonNegative {
  long long max = kUnbounded;
};
// A number in [lo, hi], or (lo, hi] when open_lo.
struct InRange {
  double lo, hi;
  bool open_lo = false;
};
// Hidden-layer widths: at most kMaxLayers layers, each width in [1, kMaxWidth].
struct Widths {};

// `file` is escaped; `key` is "section.field".
inline void at_most(long long v, long long max, const std::string& file, const std::string& key) {
  if (v > max) {
    throw Error(
        fmt::format("{}: {} = {} is more than lfgen allows (at most {})", file, key, v, max));
  }
}
inline void positive(long long v, const std::string& file, const std::string& key) {
  if (v <= 0) throw Error(file + ": " + key + " must be positive, got " + std::to_string(v));
}

template <class T>
void check(const T& /*v*/, NoLimit, const std::string& /*file*/, const std::string& /*key*/) {}
template <class T>
void check(const T& v, Positive l, const std::string& file, const std::string& key) {
  positive(v, file, key);
  if (l.max != kUnbounded) at_most(v, l.max, file, key);
}
template <class T>
void check(const T& v, NonNegative l, const std::string& file, const std::string& key) {
  if (v < 0) throw Error(file + ": " + key + " must be >= 0");
  if (l.max != kUnbounded) at_most(v, l.max, file, key);
}
inline void check(double v, InRange r, const std::string& file, const std::string& key) {
  if (v < r.lo || v > r.hi || (r.open_lo && v == r.lo)) {
    throw Error(fmt::format("{}: {} = {} must be in {}{}, {}]", file, key, v, r.open_lo ? "(" : "[",
                            r.lo, r.hi));
  }
}
inline void check(const std::vector<int>& hidden, Widths, const std::string& file,
                  const std::string& key) {
  for (int h : hidden) positive(h, file, key);
  at_most(static_cast<long long>(hidden.size()), kMaxLayers, file, key + " (layers)");
  for (int h : hidden) at_most(h, kMaxWidth, file, key);
}

// ---- enums (each has an EnumTable found by table_of(E{}) through argument lookup) ------------

template <class T>
concept Enum = std::is_enum_v<T>;

// ---- JSON ------------------------------------------------------------------------------------

template <class T>
void put(Json& j, const char* k, const T& v) {
  if constexpr (Enum<T>) {
    j[k] = table_of(T{}).name(v);
  } else {
    j[k] = v;
  }
}
inline void put(Json& j, const char* k, const std::optional<double>& v) {
  if (v) {
    j[k] = *v;
  } else {
    j[k] = nullptr;
  }
}

template <class T>
void get(const Json& j, T& v) {
  if constexpr (Enum<T>) {
    v = table_of(T{}).parse(j.get<std::string>());
  } else {
    v = j.get<T>();
  }
}
inline void get(const Json& j, std::optional<double>& v) {
  if (j.is_null()) {
    v.reset();
  } else {
    v = j.get<double>();
  }
}

template <class Table, class C>
std::string valid_keys(C& c) {
  std::string keys;
  Table::fields(c, [&](const char* name, auto&&...) {
    keys += (keys.empty() ? "" : ", ") + std::string(name);
  });
  return keys;
}

template <class Table, class C>
Json to_json(const C& c) {
  Json j = Json::object();
  C copy = c;
  Table::fields(copy, [&](const char* name, auto& v, auto&&...) { put(j, name, v); });
  return j;
}

template <class Table, class C>
void from_json(C& c, const Json& j, const std::string& what) {
  if (!j.is_object()) throw Error(what + ": expected an object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool found = false;
    Table::fields(c, [&](const char* name, auto& v, auto&&...) {
      if (it.key() != name) return;
      found = true;
      try {
        get(it.value(), v);
      } catch (const nlohmann::json::exception& e) {
        throw Error(what + "." + escape(it.key()) + ": " + escape(e.what(), 400));
      }
    });
    if (!found) {
      throw Error(what + ": unknown key " + quote(it.key()) +
                  "; valid keys: " + valid_keys<Table>(c));
    }
  }
}

// ---- YAML (through base/yaml_reader.h: "FILE:LINE: KEY: problem; what is valid") -------------

inline void yget(const yaml::Reader& r, const YAML::Node& n, int& v, const std::string& key) {
  v = static_cast<int>(r.integer(n, key, INT_MIN, INT_MAX));
}
inline void yget(const yaml::Reader& r, const YAML::Node& n, long long& v, const std::string& key) {
  v = r.integer(n, key);
}
inline void yget(const yaml::Reader& r, const YAML::Node& n, double& v, const std::string& key) {
  v = r.number(n, key);
}
inline void yget(const yaml::Reader& r, const YAML::Node& n, bool& v, const std::string& key) {
  v = r.boolean(n, key);
}
template <Enum E>
void yget(const yaml::Reader& r, const YAML::Node& n, E& v, const std::string& key) {
  v = r.choice(n, key, table_of(E{}));
}
inline void yget(const yaml::Reader& r, const YAML::Node& n, std::optional<double>& v,
                 const std::string& key) {
  if (n.IsNull()) {
    v.reset();
  } else {
    v = r.number(n, key);
  }
}
inline void yget(const yaml::Reader& r, const YAML::Node& n, std::vector<int>& v,
                 const std::string& key) {
  if (!n.IsSequence()) r.fail(n, key, "must be a list of integers, e.g. [64, 64]");
  v.clear();
  for (const auto& e : n) v.push_back(static_cast<int>(r.integer(e, key, INT_MIN, INT_MAX)));
}

// The keys of the mapping `node` (the section `section` of r's file) on top of `c`.
template <class Table, class C>
void from_yaml(C& c, const YAML::Node& node, const yaml::Reader& r, const std::string& section) {
  if (!node.IsMap()) r.fail(node, section, "must be a mapping of " + section + " settings");
  std::vector<std::string> keys;
  Table::fields(c, [&](const char* name, auto&&...) { keys.emplace_back(name); });
  r.check_keys(node, section, keys);
  for (const auto& kv : node) {
    const std::string key = kv.first.Scalar();
    Table::fields(c, [&](const char* field, auto& v, auto&&...) {
      if (key == field) yget(r, kv.second, v, section + "." + key);
    });
  }
}

// Every field of `c` within its limit; `file` is escaped. Then Table::check(c, file, section)
// where the table has cross-field checks.
template <class Table, class C>
void validate(const C& c, const std::string& file, const std::string& section) {
  C copy = c;
  Table::fields(copy, [&](const char* name, auto& v, auto limit) {
    check(v, limit, file, section + "." + name);
  });
  if constexpr (requires { Table::check(c, file, section); }) Table::check(c, file, section);
}

// The SectionType of an algorithm's config struct C with its table: C::defaults(f), C::num_envs,
// Table::fields, and optionally Table::check and Table::to_json_filter (keys left out of
// config.json).
template <class C, class Table>
class FieldSection final : public SectionType {
 public:
  explicit FieldSection(std::string name) : name_(std::move(name)) {}
  Section defaults(oomdp::Fidelity f) const override { return Section(C::defaults(f)); }
  Section initial() const override { return Section(C{}); }
  void read_yaml(Section& s, const YAML::Node& node, const yaml::Reader& r,
                 const std::string& key) const override {
    from_yaml<Table>(s.as<C>(), node, r, key);
  }
  Json to_json(const Section& s) const override {
    Json j = fields::to_json<Table>(s.as<C>());
    if constexpr (requires { Table::to_json_filter(s.as<C>(), j); }) {
      Table::to_json_filter(s.as<C>(), j);
    }
    return j;
  }
  void from_json(Section& s, const Json& j, const std::string& what) const override {
    fields::from_json<Table>(s.as<C>(), j, what);
  }
  void validate(const Section& s, const std::string& file) const override {
    fields::validate<Table>(s.as<C>(), file, name_);
  }
  int num_envs(const Section& s) const override { return s.as<C>().num_envs; }

 private:
  std::string name_;
};

// The registry entry of config struct C read through Table, named C::kAlgorithm. The caller sets
// what the algorithm needs of an env (rl/algorithm.h); rl/algorithms.cc adds the factory.
template <class C, class Table>
Algorithm entry(std::string summary) {
  static const FieldSection<C, Table> settings(C::kAlgorithm);
  Algorithm a;
  a.name = C::kAlgorithm;
  a.summary = std::move(summary);
  a.settings = &settings;
  return a;
}

}  // namespace lfgen::rl::fields
