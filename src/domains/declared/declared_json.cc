// declared_grid's state as JSON: the fixed layout a program reads (EnvOptions::layout), and the
// env's layout_json() and state_json(), which write that form.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/json_parse.h"
#include "base/quote.h"
#include "domains/declared/declared_env.h"

namespace lfgen::domains::declared {
namespace {

bool is_integer(double v) {
  return std::isfinite(v) && std::floor(v) == v;
}

int json_int(const Json& j, const std::string& what) {
  if (!j.is_number() || !is_integer(j.get<double>()) || std::fabs(j.get<double>()) > 1e6) {
    throw Error("declared_grid layout: " + what + " must be an integer (a cell), got " +
                json_excerpt(j));
  }
  return static_cast<int>(j.get<double>());
}

}  // namespace

void DeclaredProgram::read_layout(const Json& j) {
  const oomdp::LfDynamics& d = *dyn;
  if (!j.is_object()) {
    throw Error("declared_grid layout: must be a JSON object, got " + json_excerpt(j));
  }
  std::vector<std::string> keys = {"agent"};
  for (const auto& e : d.entities) keys.push_back(e.layout);
  for (const auto& [key, value] : j.items()) {
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
      throw Error("declared_grid layout: unknown key " + quote(key) +
                  "; valid keys: " + join(keys, JoinNames::kRaw));
    }
  }
  const std::string shape = d.dims == 3 ? "[x, y, z]" : "[x, y]";
  auto read_cell = [&](const Json& p, const std::string& what) {
    if (!p.is_array() || static_cast<int>(p.size()) != d.dims) {
      throw Error(fmt::format("declared_grid layout: each of '{}' must be {}, got {}", what, shape,
                              json_excerpt(p)));
    }
    Body b;
    for (int a = 0; a < d.dims; ++a) b.p[a] = json_int(p[a], what);
    const int n[3] = {w, h, depth};
    for (int a = 0; a < d.dims; ++a) {
      if (b.p[a] < 0 || b.p[a] >= n[a]) {
        throw Error(fmt::format(
            "declared_grid layout: {} at {} is outside the {} grid (x in 0..{}, y in 0..{}{})",
            what, json_excerpt(p),
            d.dims == 3 ? fmt::format("{} x {} x {}", w, h, depth) : fmt::format("{} x {}", w, h),
            w - 1, h - 1, d.dims == 3 ? fmt::format(", z in 0..{}", depth - 1) : std::string()));
      }
    }
    b.cell = cell(b.p[0], b.p[1], b.p[2]);
    return b;
  };
  std::vector<char> used(grid_size, 0);
  fixed_bodies.assign(body_entity.size(), Body{});
  for (std::size_t k = 0; k < d.entities.size(); ++k) {
    const oomdp::DeclaredEntity& ent = d.entities[k];
    const std::string& key = ent.layout;
    const Json empty = Json::array();
    const Json& list = j.contains(key) && !j.at(key).is_null() ? j.at(key) : empty;
    // An optional entity that no cell keeps connected is left out of every layout.
    int want = counts[k];
    if (static_cast<int>(k) == pre_entity && pre_cells.empty()) want = 0;
    const bool ok_size = list.is_array() && (static_cast<int>(list.size()) == want ||
                                             (ent.optional && static_cast<int>(k) != pre_entity &&
                                              static_cast<int>(list.size()) <= want));
    if (!ok_size) {
      throw Error(fmt::format(
          "declared_grid layout: '{}' must list {} cells {} (the task's count{}), got {}", key,
          want, shape, want < counts[k] ? ": no cell keeps the grid connected" : "",
          json_excerpt(list)));
    }
    int i = 0;
    for (const auto& p : list) {
      const Body b = read_cell(p, key);
      if (ent.region == oomdp::Region::kFloor && b.p[2] != 0) {
        throw Error(fmt::format("declared_grid layout: {} must be on the floor (z = 0), got {}",
                                key, json_excerpt(p)));
      }
      if (used[b.cell]) {
        throw Error(fmt::format("declared_grid layout: {} at {} is on a cell an entity occupies",
                                key, json_excerpt(p)));
      }
      if (ent.occupies) {
        used[b.cell] = 1;
        fixed_items.push_back({static_cast<int>(2 + k), b.cell});
      } else {
        fixed_bodies[first_body[k] + i++] = b;
      }
    }
  }
  if (!j.contains("agent") || !j.at("agent").is_object()) {
    throw Error(fmt::format("declared_grid layout: needs \"agent\": {}",
                            d.dims == 3  ? "{\"x\": X, \"y\": Y, \"z\": Z}"
                            : d.headings ? "{\"x\": X, \"y\": Y, \"heading\": 0..3}"
                                         : "{\"x\": X, \"y\": Y}"));
  }
  const Json& a = j.at("agent");
  std::vector<const char*> agent_keys = {"x", "y"};
  if (d.dims == 3) agent_keys.push_back("z");
  if (d.headings) agent_keys.push_back("heading");
  Json p = Json::array();
  for (const char* k : agent_keys) {
    if (!a.contains(k)) throw Error(std::string("declared_grid layout: agent lacks '") + k + "'");
    if (std::string(k) != "heading") p.push_back(a.at(k));
  }
  for (auto it = a.begin(); it != a.end(); ++it) {
    const std::string& key = it.key();
    if (std::find_if(agent_keys.begin(), agent_keys.end(),
                     [&key](const char* k) { return key == k; }) == agent_keys.end()) {
      throw Error("declared_grid layout: agent has no key " + quote(key));
    }
  }
  fixed_bodies[0] = read_cell(p, "the agent");
  fixed_heading = d.headings ? json_int(a.at("heading"), "agent.heading") : 0;
  if (fixed_heading < 0 || fixed_heading > 3) {
    throw Error(
        fmt::format("declared_grid layout: agent.heading = {} must be 0 (+x), 1 (+y), 2 "
                    "(-x) or 3 (-y)",
                    fixed_heading));
  }
  if (used[fixed_bodies[0].cell]) {
    throw Error(
        fmt::format("declared_grid layout: the agent stands on an entity at {}", json_excerpt(p)));
  }
}

Json DeclaredEnv::cell_json(const Body& b) const {
  Json c = Json::array();
  for (int a = 0; a < prog_->dyn->dims; ++a) c.push_back(b.p[a]);
  return c;
}

Json DeclaredEnv::items_json(int kind) const {
  Json list = Json::array();
  const int k = kind - 2;
  if (!prog_->dyn->entities[k].occupies) {
    for (int b = prog_->first_body[k], end = b + prog_->counts[k]; b < end; ++b) {
      if (bodies_[b].cell >= 0) list.push_back(cell_json(bodies_[b]));  // -1: removed
    }
    return list;
  }
  for (int u = 0; u < prog_->cells; ++u) {
    const Body b = prog_->body_at(u);
    if (grid_[b.cell] == kind) list.push_back(cell_json(b));
  }
  return list;
}

Json DeclaredEnv::agent_json() const {
  const Body& a = bodies_[0];
  Json j = {{"x", a.p[0]}, {"y", a.p[1]}};
  if (prog_->dyn->dims == 3) j["z"] = a.p[2];
  if (prog_->dyn->headings) j["heading"] = heading_;
  return j;
}

Json DeclaredEnv::layout_json() const {
  Json j;
  j["agent"] = agent_json();
  for (std::size_t k = 0; k < prog_->dyn->entities.size(); ++k) {
    j[prog_->dyn->entities[k].layout] = items_json(static_cast<int>(2 + k));
  }
  return j;
}

Json DeclaredEnv::state_json() const {
  Json j;
  j["steps"] = steps_;
  j["agent"] = agent_json();
  Json c = Json::object();
  for (std::size_t i = 0; i < prog_->dyn->counters.size(); ++i)
    c[prog_->dyn->counters[i].name] = counters_[i];
  j["counters"] = std::move(c);
  for (std::size_t k = 0; k < prog_->dyn->entities.size(); ++k) {
    j[prog_->dyn->entities[k].layout] = items_json(static_cast<int>(2 + k));
  }
  if (bodies_.size() > 1) {
    j["held"] =
        held_ >= 0 ? Json(prog_->dyn->entities[prog_->body_entity[held_]].name) : Json(nullptr);
  }
  j["done"] = done_;
  return j;
}

}  // namespace lfgen::domains::declared
