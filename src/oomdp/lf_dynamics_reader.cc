// The lf_dynamics reader: YAML -> LfDynamics, every key checked, expressions compiled to flat
// stack programs (oomdp/lf_expr.h). This file: the entry point, the file a section may name, and
// the sections that set up the grid (grid, entities, placement, agent); the rules and the
// rewards are read in lf_dynamics_rules.cc, the observation and the goals in
// lf_dynamics_observation.cc. Reference: docs/lf_dynamics.md.
#include "oomdp/lf_dynamics_reader.h"

#include <filesystem>

#include <nlohmann/json.hpp>

#include "base/files.h"
#include "oomdp/lf_dynamics_sections.h"
#include "oomdp/spec.h"

namespace lfgen::oomdp {
namespace {

Json yaml_json(const YAML::Node& n) {
  if (n.IsMap()) {
    Json j = Json::object();
    for (const auto& kv : n) j[kv.first.Scalar()] = yaml_json(kv.second);
    return j;
  }
  if (n.IsSequence()) {
    Json j = Json::array();
    for (const auto& x : n) j.push_back(yaml_json(x));
    return j;
  }
  if (n.IsScalar()) return n.Scalar();
  return nullptr;
}

// An expression: a YAML scalar (a number or a text).
std::string expr_text(const Reader& r, const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) r.fail(n, key, "must be an expression (a text or a number)");
  return r.utf8(n, key);
}

}  // namespace

std::shared_ptr<const LfDynamics> DynamicsReader::read(const YAML::Node& root) {
  r_.require_map(root, "lf_dynamics", "see docs/lf_dynamics.md");
  r_.check_keys(root, "lf_dynamics",
                {"grid", "entities", "placement", "agent", "actions", "observation", "goals",
                 "rewards", "max_steps", "terminates_on_goal"});
  d_.file = r_.file();
  d_.source = yaml_json(root).dump();
  read_grid(r_.require(root, "grid", "lf_dynamics",
                       "e.g. grid: {size: [wall.width, wall.height], border: wall}"));
  if (d_.dims == 3) d_.headings = 0;  // a 3D agent moves along the axes
  read_entities(root["entities"]);
  read_placement(root["placement"]);
  read_agent(root["agent"]);
  read_actions(r_.require(root, "actions", "lf_dynamics",
                          "map each action to its rules, e.g. actions: {forward: [{do: [move "
                          "forward]}]}"));
  read_observation(r_.require(root, "observation", "lf_dynamics",
                              "list the observation's blocks (beams, counters)"));
  read_goals(
      r_.require(root, "goals", "lf_dynamics", "give a predicate for each goal of the domain"));
  read_rewards(root["rewards"]);
  if (const YAML::Node m = root["max_steps"]; m.IsDefined()) {
    const long long v = r_.integer(m, "lf_dynamics.max_steps");
    if (v < 1 || v > 100000) r_.fail(m, "lf_dynamics.max_steps", "must be an integer in 1..100000");
    d_.max_steps = static_cast<int>(v);
  }
  if (const YAML::Node t = root["terminates_on_goal"]; t.IsDefined()) {
    d_.terminates_on_goal = r_.boolean(t, "lf_dynamics.terminates_on_goal");
  }
  check_events();
  if (d_.goal_conditioned && !d_.events.empty()) {
    r_.fail(event_nodes_.front(), "lf_dynamics.rewards.events." + d_.events.front().name,
            "a goal-conditioned declaration (goal vectors) rewards only the goal and the step, "
            "so that the reward is a function of the goals (hindsight relabelling); drop the "
            "events");
  }
  return std::make_shared<const LfDynamics>(std::move(d_));
}

Expr DynamicsReader::compile(const YAML::Node& n, const std::string& key, bool counters_allowed) {
  return compile_expr(r_, n, key, ExprNames{&domain_, &d_, counters_allowed},
                      expr_text(r_, n, key));
}

const ObjectClass& DynamicsReader::known_class(const YAML::Node& n, const std::string& key) {
  const std::string c = r_.string(n, key);
  if (const ObjectClass* k = domain_.find_class(c)) return *k;
  std::vector<std::string> names;
  for (const auto& k : domain_.classes()) names.push_back(k.name);
  r_.fail(n, key, fmt::format("{} names no class; the classes are: {}", quote(c), join(names)));
}

int DynamicsReader::small_int(const YAML::Node& n, const std::string& key, int lo, int hi) {
  const long long v = r_.integer(n, key);
  if (v < lo || v > hi) r_.fail(n, key, fmt::format("{} must be an integer in {}..{}", v, lo, hi));
  return static_cast<int>(v);
}

void DynamicsReader::read_grid(const YAML::Node& g) {
  const std::string k = "lf_dynamics.grid";
  r_.require_map(g, k, "e.g. grid: {size: [wall.width, wall.height], border: wall}");
  r_.check_keys(g, k, {"size", "limits", "border", "cell_size"});
  const YAML::Node size = r_.require(g, "size", k, "size: [wall.width, wall.height]");
  if (!size.IsSequence() || (size.size() != 2 && size.size() != 3)) {
    r_.fail(size, k + ".size",
            "must list two parameters (width, height: a 2D grid) or three (length, width, "
            "height: a 3D grid) in cells, e.g. [wall.width, wall.height]");
  }
  d_.dims = static_cast<int>(size.size());
  int axes[3] = {0, 0, -1};
  for (int a = 0; a < d_.dims; ++a) {
    const Expr e = compile(size[a], k + ".size", false);
    if (e.code.size() != 1 || e.code[0].op != ExprOp::kParam) {
      r_.fail(size[a], k + ".size", "each side must be one parameter, class.parameter");
    }
    axes[a] = e.code[0].index;
  }
  d_.width_param = axes[0];
  d_.height_param = axes[1];
  d_.depth_param = axes[2];
  if (const YAML::Node l = g["limits"]; l.IsDefined()) {
    if (!l.IsSequence() || l.size() != 2) {
      r_.fail(l, k + ".limits", "must be [lo, hi], the sides (cells) a task may have");
    }
    d_.min_side = small_int(l[0], k + ".limits", 1, kMaxDeclaredSide);
    d_.max_side = small_int(l[1], k + ".limits", d_.min_side, kMaxDeclaredSide);
  }
  if (const YAML::Node b = g["border"]; b.IsDefined()) {
    d_.border = known_class(b, k + ".border").name;
  }
  if (const YAML::Node c = g["cell_size"]; c.IsDefined()) {
    d_.cell_size = r_.number(c, k + ".cell_size");
    if (!(d_.cell_size > 0.0) || d_.cell_size > 1000.0) {
      r_.fail(c, k + ".cell_size", "must be a length in metres in (0, 1000], e.g. 0.05");
    }
  }
}

void DynamicsReader::read_entities(const YAML::Node& list) {
  const std::string list_key = "lf_dynamics.entities";
  if (!list.IsDefined()) return;
  if (!list.IsSequence()) {
    r_.fail(list, list_key,
            "must be a list, e.g. [{class: tree, count: tree.count, layout: trees}]");
  }
  for (std::size_t index = 0; index < list.size(); ++index) {
    const YAML::Node e = list[index];
    // Keys under the list carry the entity's index: lf_dynamics.entities[2].count.
    const std::string k = fmt::format("{}[{}]", list_key, index);
    r_.require_map(e, k, "e.g. {class: tree, count: tree.count, layout: trees}");
    r_.check_keys(e, k,
                  {"class", "count", "max", "layout", "shape", "color", "name", "occupies", "on",
                   "keeps_connected", "optional", "apart_from", "otherwise", "falls"});
    DeclaredEntity ent;
    if (const YAML::Node cn = e["class"]; cn.IsDefined()) {
      ent.cls = known_class(cn, k + ".class").name;
      if (ent.cls == d_.border) {
        r_.fail(cn, k + ".class", quote(ent.cls) + " is grid.border's class; list it once");
      }
    } else if (!e["name"].IsDefined()) {
      r_.fail(e, k + ".class",
              "missing; give the entity's class (class: tree), or a name (name: target) for "
              "an entity that is no object of the domain");
    }
    ent.name = e["name"].IsDefined() ? r_.string(e["name"], k + ".name") : ent.cls;
    if (d_.entity_named(ent.name) >= 0) {
      r_.fail(e["name"].IsDefined() ? e["name"] : e["class"],
              k + (e["name"].IsDefined() ? ".name" : ".class"),
              quote(ent.name) +
                  " is already an entity; list a class once, or give each entity of a class "
                  "its own name");
    }
    if (ent.name == "agent" || ent.name == "any") {
      const bool named = e["name"].IsDefined();  // else the name is the class's
      r_.fail(named ? e["name"] : e["class"], k + (named ? ".name" : ".class"),
              quote(ent.name) + " is a word of the expressions; give the entity another name");
    }
    ent.count = compile(r_.require(e, "count", k, "e.g. count: tree.count"), k + ".count", false);
    if (const YAML::Node m = e["max"]; m.IsDefined()) {
      ent.max = small_int(m, k + ".max", 0, kMaxDeclaredEntities);
    }
    read_entity_placement(e, k, ent);
    ent.layout = e["layout"].IsDefined() ? r_.string(e["layout"], k + ".layout") : ent.name;
    if (ent.layout == "agent") r_.fail(e["layout"], k + ".layout", "'agent' is the agent's key");
    for (const auto& other : d_.entities) {
      if (other.layout == ent.layout) {
        r_.fail(e, k + ".layout", quote(ent.layout) + " is another entity's layout key");
      }
    }
    if (const YAML::Node s = e["shape"]; s.IsDefined()) {
      ent.shape = r_.string(s, k + ".shape");
      if (ent.shape != "square" && ent.shape != "circle") {
        r_.fail(s, k + ".shape", quote(ent.shape) + " is not a shape; valid: square, circle");
      }
    }
    if (const YAML::Node c = e["color"]; c.IsDefined()) {
      if (!c.IsSequence() || c.size() != 3) r_.fail(c, k + ".color", "must be [r, g, b] in [0, 1]");
      for (int i = 0; i < 3; ++i) {
        ent.color[i] = r_.number(c[i], k + ".color");
        if (ent.color[i] < 0 || ent.color[i] > 1) r_.fail(c[i], k + ".color", "must lie in [0, 1]");
      }
    }
    if (d_.entities.size() + 2 >= 64) r_.fail(e, k, "at most 62 entities");
    d_.entities.push_back(std::move(ent));
  }
}

// A token named by `n` (its index), placed before the entity being read or (self_ok) that
// entity itself, which is at index d_.entities.size().
int DynamicsReader::earlier_token(const YAML::Node& n, const std::string& key,
                                  const DeclaredEntity* self) {
  const std::string name = r_.string(n, key);
  if (self != nullptr && name == self->name) return static_cast<int>(d_.entities.size());
  const int t = d_.entity_named(name);
  std::vector<std::string> tokens;
  for (const auto& ent : d_.entities) {
    if (!ent.occupies) tokens.push_back(ent.name);
  }
  if (t < 0 || d_.entities[t].occupies) {
    r_.fail(n, key,
            fmt::format("{} {}; it must name an entity with occupies: false listed before: {}",
                        quote(name), t < 0 ? "names no entity listed before" : "occupies its cell",
                        tokens.empty() ? std::string("(none)") : join(tokens)));
  }
  return t;
}

// An entity's placement keys: occupies, on, keeps_connected, optional, apart_from, otherwise,
// falls.
void DynamicsReader::read_entity_placement(const YAML::Node& e, const std::string& k,
                                           DeclaredEntity& ent) {
  if (const YAML::Node o = e["occupies"]; o.IsDefined()) {
    ent.occupies = r_.boolean(o, k + ".occupies");
  }
  if (ent.occupies) {
    for (const auto& other : d_.entities) {
      if (!other.occupies) {
        r_.fail(e, k + ".occupies",
                fmt::format("{} occupies its cell but comes after {}, which does not; list the "
                            "entities that occupy cells first",
                            quote(ent.name), quote(other.name)));
      }
    }
  }
  if (const YAML::Node on = e["on"]; on.IsDefined()) {
    const std::string key = k + ".on";
    if (on.IsMap()) {
      r_.check_keys(on, key, {"floor_probability"});
      const YAML::Node p = r_.require(on, "floor_probability", key, "{floor_probability: 0.3}");
      ent.floor_probability = r_.number(p, key + ".floor_probability");
      if (!(ent.floor_probability >= 0.0 && ent.floor_probability <= 1.0)) {
        r_.fail(p, key + ".floor_probability", "must be a probability in [0, 1]");
      }
      ent.region = Region::kFloorOrLayer;
    } else {
      const std::string v = r_.string(on, key);
      if (v == "any") {
        ent.region = Region::kAny;
      } else if (v == "floor") {
        ent.region = Region::kFloor;
      } else {
        r_.fail(on, key, quote(v) + " is not a region; valid: any, floor, {floor_probability: P}");
      }
    }
    if (ent.region != Region::kAny && d_.dims != 3) {
      r_.fail(on, key, "the floor is the z = 0 layer of a 3D grid (grid.size of three)");
    }
  }
  if (const YAML::Node c = e["keeps_connected"]; c.IsDefined()) {
    ent.keeps_connected = r_.boolean(c, k + ".keeps_connected");
  }
  if (const YAML::Node o = e["optional"]; o.IsDefined()) {
    ent.optional = r_.boolean(o, k + ".optional");
  }
  if (!ent.occupies && (ent.keeps_connected || ent.optional)) {
    r_.fail(e, k + (ent.keeps_connected ? ".keeps_connected" : ".optional"),
            "only an entity that occupies its cell can disconnect the grid or be left out");
  }
  if (ent.keeps_connected && !ent.optional) {
    r_.fail(e["keeps_connected"], k + ".keeps_connected",
            "a grid may have no cell that keeps it connected (a 1 x 1 floor); say what "
            "happens then with optional: true (the entity is left out)");
  }
  if (const YAML::Node a = e["apart_from"]; a.IsDefined()) {
    if (ent.occupies) {
      r_.fail(a, k + ".apart_from", "an occupying entity is apart from everything already");
    }
    if (!a.IsSequence()) r_.fail(a, k + ".apart_from", "must list entities, e.g. [cube]");
    for (const auto& n : a) ent.apart_from.push_back(earlier_token(n, k + ".apart_from", &ent));
  }
  if (const YAML::Node o = e["otherwise"]; o.IsDefined()) {
    if (ent.occupies) {
      r_.fail(o, k + ".otherwise", "an occupying entity cannot share another's cell");
    }
    ent.otherwise = earlier_token(o, k + ".otherwise", nullptr);
  }
  if (const YAML::Node f = e["falls"]; f.IsDefined()) {
    ent.falls = r_.boolean(f, k + ".falls");
    if (ent.falls && (ent.occupies || d_.dims != 3)) {
      r_.fail(f, k + ".falls",
              "only a token (occupies: false) of a 3D grid falls, when the agent releases it");
    }
  }
}

void DynamicsReader::read_placement(const YAML::Node& p) {
  const std::string k = "lf_dynamics.placement";
  if (!p.IsDefined()) return;
  r_.require_map(p, k, "e.g. placement: {spacing: no_shared_edge, connected: true}");
  r_.check_keys(p, k, {"spacing", "connected", "attempts", "fallback"});
  if (const YAML::Node s = p["spacing"]; s.IsDefined()) {
    const std::string v = r_.string(s, k + ".spacing");
    if (v != "none" && v != "no_shared_edge") {
      r_.fail(s, k + ".spacing", quote(v) + " is not a spacing; valid: none, no_shared_edge");
    }
    d_.spaced = v == "no_shared_edge";
  }
  if (const YAML::Node c = p["connected"]; c.IsDefined()) {
    d_.connected = r_.boolean(c, k + ".connected");
  }
  if (const YAML::Node a = p["attempts"]; a.IsDefined()) {
    d_.attempts = small_int(a, k + ".attempts", 1, 10000);
  }
  if (const YAML::Node f = p["fallback"]; f.IsDefined()) {
    const std::string v = r_.string(f, k + ".fallback");
    if (v != "none" && v != "packing") {
      r_.fail(f, k + ".fallback", quote(v) + " is not a fallback; valid: none, packing");
    }
    d_.packing_fallback = v == "packing";
    if (d_.packing_fallback && !d_.spaced && !d_.connected) {
      r_.fail(f, k + ".fallback",
              "packing is for spacing: no_shared_edge or connected: true, where a random draw "
              "can fail; without them every draw succeeds: use fallback: none");
    }
  }
  if ((d_.spaced || d_.connected) && d_.dims == 3) {
    r_.fail(p, k, "spacing: no_shared_edge and connected: true are for 2D grids");
  }
  if ((d_.spaced || d_.connected) && !d_.packing_fallback) {
    r_.fail(p, k + ".fallback",
            "with spacing: no_shared_edge or connected: true a random draw can fail every "
            "attempt; give fallback: packing (the densest layout that keeps the rules)");
  }
}

void DynamicsReader::read_agent(const YAML::Node& a) {
  const std::string k = "lf_dynamics.agent";
  if (!a.IsDefined()) return;
  r_.require_map(a, k, "e.g. agent: {headings: 4, counters: {wood: {init: agent.wood}}}");
  r_.check_keys(a, k, {"headings", "counters", "start"});
  if (const YAML::Node h = a["headings"]; h.IsDefined()) {
    d_.headings = small_int(h, k + ".headings", 0, 4);
    if (d_.headings != 0 && d_.headings != 4) {
      r_.fail(h, k + ".headings", "must be 4 (quarter turns) or 0 (no heading)");
    }
    if (d_.headings != 0 && d_.dims == 3) {
      r_.fail(h, k + ".headings",
              "an agent of a 3D grid has no heading (headings: 0); it moves along the axes");
    }
  }
  if (const YAML::Node st = a["start"]; st.IsDefined()) {
    const std::string sk = k + ".start";
    r_.require_map(st, sk, "e.g. start: {apart_from: [cube], otherwise: cube}");
    r_.check_keys(st, sk, {"apart_from", "otherwise"});
    if (const YAML::Node ap = st["apart_from"]; ap.IsDefined()) {
      if (!ap.IsSequence()) r_.fail(ap, sk + ".apart_from", "must list entities, e.g. [cube]");
      for (const auto& n : ap) {
        d_.agent_apart_from.push_back(earlier_token(n, sk + ".apart_from", nullptr));
      }
    }
    if (const YAML::Node o = st["otherwise"]; o.IsDefined()) {
      d_.agent_otherwise = earlier_token(o, sk + ".otherwise", nullptr);
    }
  }
  const YAML::Node cs = a["counters"];
  if (!cs.IsDefined()) return;
  r_.require_map(cs, k + ".counters", "map each counter to {init: EXPR, max: N}");
  std::set<std::string> seen;
  for (const auto& kv : cs) {
    const std::string name = r_.key(kv.first, k + ".counters");
    const std::string ck = k + ".counters." + name;
    if (!seen.insert(name).second) r_.fail(kv.first, ck, "given twice");
    if (name == "faced" || name == "min" || name == "max" || name == "and" || name == "or" ||
        name == "not" || name == "true" || name == "false" || name == "any" || name == "held" ||
        name == "agent" || name == "x" || name == "y" || name == "z" || name == "x0" ||
        name == "y0" || name == "z0") {
      r_.fail(kv.first, ck, quote(name) + " is a word of the expressions; choose another name");
    }
    if (d_.counters.size() >= static_cast<std::size_t>(kMaxDeclaredCounters)) {
      r_.fail(kv.first, ck, fmt::format("at most {} counters", kMaxDeclaredCounters));
    }
    DeclaredCounter c;
    c.name = name;
    if (!kv.second.IsNull()) {
      r_.require_map(kv.second, ck, "e.g. {init: agent.wood, max: 16} or {}");
      r_.check_keys(kv.second, ck, {"init", "max"});
      if (const YAML::Node i = kv.second["init"]; i.IsDefined()) {
        c.init = compile(i, ck + ".init", false);
      }
      if (const YAML::Node m = kv.second["max"]; m.IsDefined()) {
        c.max = small_int(m, ck + ".max", 0, 1000000);
      }
    }
    d_.counters.push_back(std::move(c));
  }
}

int DynamicsReader::counter_named(const std::string& name, const YAML::Node& n,
                                  const std::string& key) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < d_.counters.size(); ++i) {
    if (d_.counters[i].name == name) return static_cast<int>(i);
    names.push_back(d_.counters[i].name);
  }
  r_.fail(n, key,
          fmt::format("{} names no counter; the counters (agent.counters) are: {}", quote(name),
                      names.empty() ? std::string("(none)") : join(names)));
}
std::shared_ptr<const LfDynamics> read_lf_dynamics(const Reader& r, const YAML::Node& node,
                                                   const Domain& domain) {
  if (node.IsScalar()) {
    // A file beside the spec.
    const std::string name = r.string(node, "lf_dynamics");
    std::filesystem::path path(name);
    if (path.is_relative()) path = std::filesystem::path(r.file()).parent_path() / path;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
      r.fail(node, "lf_dynamics",
             fmt::format("the file {} does not exist (a file name is read relative to the "
                         "spec's folder)",
                         quote(path.string())));
    }
    const std::string text = read_file(path.string(), kMaxSpecBytes);
    require_utf8(text, path.string());
    YAML::Node root;
    try {
      root = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      throw Error(fmt::format("{}:{}: not valid YAML: {}", escape(path.string()), e.mark.line + 1,
                              escape(e.msg)));
    }
    Reader inner(path.string());
    return DynamicsReader(inner, domain).read(root);
  }
  return DynamicsReader(r, domain).read(node);
}

}  // namespace lfgen::oomdp
