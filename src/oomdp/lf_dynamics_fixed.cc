// The lf_dynamics reader's fixed cells: `entities[].at` and `agent.start.at` (and `heading`), a
// map given in the declaration, whose cells are expressions of task parameters (an entity's may
// read `i`, the index of its instance), so that a door can stand before the exit whatever the
// grid's size. Reference: docs/lf_dynamics.md, `entities[].at`.
#include <fmt/format.h>

#include "base/error.h"
#include "base/quote.h"
#include "oomdp/lf_dynamics_sections.h"

namespace lfgen::oomdp {

std::vector<Expr> DynamicsReader::read_at(const YAML::Node& n, const std::string& key,
                                          bool index_allowed) {
  const std::string shape = d_.dims == 3 ? "[X, Y, Z]" : "[X, Y]";
  if (!n.IsSequence() || static_cast<int>(n.size()) != d_.dims) {
    r_.fail(n, key,
            fmt::format("must be a cell {}, expressions of task parameters{}, e.g. {}", shape,
                        index_allowed ? " and i (the instance's index, 0-based)" : "",
                        d_.dims == 3 ? "[0, 0, 0]" : "[room.width - 1, i]"));
  }
  std::vector<Expr> at;
  for (const auto& c : n) {
    if (!c.IsScalar()) r_.fail(c, key, "each coordinate must be an expression (a text or number)");
    at.push_back(
        compile_expr(r_, c, key, ExprNames{&domain_, &d_, false, index_allowed}, r_.utf8(c, key)));
  }
  return at;
}

void DynamicsReader::read_fixed(const YAML::Node& e, const std::string& k, DeclaredEntity& ent) {
  const YAML::Node at = e["at"];
  if (!at.IsDefined()) return;
  ent.at = read_at(at, k + ".at", true);
  if (first_at_.empty()) {
    first_at_.push_back(at);
    first_at_key_ = fmt::format("entities[{}].at", d_.entities.size());  // this entity's
  }
  const char* other = ent.keeps_connected          ? "keeps_connected"
                      : ent.optional               ? "optional"
                      : !ent.apart_from.empty()    ? "apart_from"
                      : ent.otherwise >= 0         ? "otherwise"
                      : ent.region != Region::kAny ? "on"
                                                   : nullptr;
  if (other != nullptr) {
    r_.fail(at, k + ".at",
            fmt::format("an entity with fixed cells takes no draw, so {} has no meaning for it; "
                        "drop one of the two",
                        other));
  }
}

void DynamicsReader::read_agent_start_at(const YAML::Node& st, const std::string& sk) {
  if (const YAML::Node at = st["at"]; at.IsDefined()) {
    d_.agent_at = read_at(at, sk + ".at", false);
    if (first_at_.empty()) {
      first_at_.push_back(at);
      first_at_key_ = "agent.start.at";
    }
    if (!d_.agent_apart_from.empty() || d_.agent_otherwise >= 0) {
      r_.fail(at, sk + ".at",
              "a fixed start takes no draw, so apart_from and otherwise have no meaning; drop "
              "them or at");
    }
  }
  if (const YAML::Node h = st["heading"]; h.IsDefined()) {
    if (d_.headings == 0) {
      r_.fail(h, sk + ".heading", "the agent has no heading (agent.headings: 0)");
    }
    d_.agent_heading = small_int(h, sk + ".heading", 0, 3);
  }
}

// After the placement: fixed cells are placed before any draw, which spacing, connectivity and
// the packing fallback would have to know of.
void DynamicsReader::check_fixed() {
  if (first_at_.empty()) return;
  const std::string k = "lf_dynamics." + first_at_key_;
  if (d_.spaced || d_.connected) {
    r_.fail(first_at_.front(), k,
            "fixed cells are not kept by placement's spacing: no_shared_edge and connected: "
            "true (nor by its packing fallback); use one or the other");
  }
  for (const auto& ent : d_.entities) {
    if (ent.keeps_connected) {
      r_.fail(first_at_.front(), k,
              fmt::format("fixed cells are not kept by {}'s keeps_connected; use one or the "
                          "other",
                          quote(ent.name)));
    }
  }
}

}  // namespace lfgen::oomdp
