// The lf_dynamics reader: YAML -> LfDynamics, every key checked, expressions compiled to flat
// stack programs (oomdp/lf_dynamics.h). Reference: docs/lf_dynamics.md.
#include "oomdp/lf_dynamics_reader.h"

#include <cctype>
#include <filesystem>
#include <map>
#include <optional>

#include <nlohmann/json.hpp>

#include "base/files.h"
#include "oomdp/spec.h"

namespace lfgen::oomdp {

bool Expr::reads_faced() const {
  for (const auto& i : code) {
    if (i.op == ExprOp::kFaced) return true;
  }
  return false;
}

bool Expr::reads_counters() const {
  for (const auto& i : code) {
    if (i.op == ExprOp::kCounter) return true;
  }
  return false;
}

bool Expr::reads_bodies() const {
  for (const auto& i : code) {
    if (i.op == ExprOp::kPos || i.op == ExprOp::kStart || i.op == ExprOp::kHeld) return true;
  }
  return false;
}

int LfDynamics::entity_of(const std::string& cls) const {
  for (std::size_t i = 0; i < entities.size(); ++i) {
    if (entities[i].cls == cls) return static_cast<int>(i);
  }
  return -1;
}

int LfDynamics::entity_named(const std::string& name) const {
  for (std::size_t i = 0; i < entities.size(); ++i) {
    if (entities[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::uint64_t LfDynamics::kinds_of_class(const std::string& cls) const {
  std::uint64_t mask = 0;
  for (std::size_t i = 0; i < entities.size(); ++i) {
    if (entities[i].cls == cls && entities[i].occupies) mask |= 1ULL << (2 + i);
  }
  return mask;
}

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

// What an expression may name: task parameters (class.param), counters, and the classes on the
// grid (for faced(...)).
struct Names {
  const Domain* domain = nullptr;
  LfDynamics* dyn = nullptr;
  bool counters_allowed = true;  // counter initial values and entity counts read parameters only
};

// Compiles one expression; on a problem, fails at `node` with the expression quoted.
class ExprCompiler {
 public:
  ExprCompiler(const Reader& r, const YAML::Node& node, std::string key, const Names& names)
      : r_(r), node_(node), key_(std::move(key)), names_(names) {}

  Expr compile(const std::string& text) {
    text_ = text;
    pos_ = 0;
    Expr e;
    e.text = text;
    if (text.find_first_not_of(" \t") == std::string::npos) fail("the expression is empty");
    parse_or(e);
    skip();
    if (pos_ < text_.size()) fail(fmt::format("unexpected '{}'", text_.substr(pos_, 12)));
    if (max_depth_ > kMaxExprStack) {
      fail(fmt::format("it nests deeper than {} values; split it", kMaxExprStack));
    }
    return e;
  }

 private:
  [[noreturn]] void fail(const std::string& msg) const {
    r_.fail(node_, key_, fmt::format("in {}: {}", quote(text_), msg));
  }
  void skip() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  bool accept(const std::string& tok) {
    skip();
    if (text_.compare(pos_, tok.size(), tok) != 0) return false;
    // A word must not run on into a name: "order" is not "or".
    if (std::isalpha(static_cast<unsigned char>(tok[0]))) {
      const std::size_t end = pos_ + tok.size();
      if (end < text_.size() &&
          (std::isalnum(static_cast<unsigned char>(text_[end])) || text_[end] == '_')) {
        return false;
      }
    }
    pos_ += tok.size();
    return true;
  }
  std::string name() {
    skip();
    const std::size_t start = pos_;
    while (pos_ < text_.size() &&
           (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_')) {
      ++pos_;
    }
    return text_.substr(start, pos_ - start);
  }
  void emit(Expr& e, ExprInstr i, int delta) {
    e.code.push_back(i);
    depth_ += delta;
    max_depth_ = std::max(max_depth_, depth_);
  }
  void binary(Expr& e, ExprOp op) { emit(e, {op}, -1); }

  // Bounds the parser's recursion (a spec may hold "((((..." a megabyte deep).
  struct Nest {
    ExprCompiler& c;
    explicit Nest(ExprCompiler& compiler) : c(compiler) {
      if (++c.nest_ > 64) c.fail("it nests deeper than 64 levels; split it");
    }
    ~Nest() { --c.nest_; }
  };

  void parse_or(Expr& e) {
    const Nest nest(*this);
    parse_and(e);
    while (accept("or")) {
      parse_and(e);
      binary(e, ExprOp::kOr);
    }
  }
  void parse_and(Expr& e) {
    parse_not(e);
    while (accept("and")) {
      parse_not(e);
      binary(e, ExprOp::kAnd);
    }
  }
  void parse_not(Expr& e) {
    const Nest nest(*this);
    if (accept("not")) {
      parse_not(e);
      emit(e, {ExprOp::kNot}, 0);
      return;
    }
    parse_cmp(e);
  }
  void parse_cmp(Expr& e) {
    parse_sum(e);
    static const std::pair<const char*, ExprOp> kOps[] = {{"<=", ExprOp::kLe}, {">=", ExprOp::kGe},
                                                          {"==", ExprOp::kEq}, {"!=", ExprOp::kNe},
                                                          {"<", ExprOp::kLt},  {">", ExprOp::kGt}};
    for (const auto& [tok, op] : kOps) {
      if (accept(tok)) {
        parse_sum(e);
        binary(e, op);
        return;
      }
    }
  }
  void parse_sum(Expr& e) {
    parse_prod(e);
    for (;;) {
      if (accept("+")) {
        parse_prod(e);
        binary(e, ExprOp::kAdd);
      } else if (accept("-")) {
        parse_prod(e);
        binary(e, ExprOp::kSub);
      } else {
        return;
      }
    }
  }
  void parse_prod(Expr& e) {
    parse_unary(e);
    for (;;) {
      if (accept("*")) {
        parse_unary(e);
        binary(e, ExprOp::kMul);
      } else if (accept("/")) {
        parse_unary(e);
        binary(e, ExprOp::kDiv);
      } else {
        return;
      }
    }
  }
  void parse_unary(Expr& e) {
    const Nest nest(*this);
    if (accept("-")) {
      parse_unary(e);
      emit(e, {ExprOp::kNeg}, 0);
      return;
    }
    parse_primary(e);
  }
  void parse_primary(Expr& e) {
    skip();
    if (accept("(")) {
      parse_or(e);
      if (!accept(")")) fail("a ')' is missing");
      return;
    }
    if (pos_ < text_.size() &&
        (std::isdigit(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '.')) {
      std::size_t used = 0;
      double v = 0.0;
      try {
        v = std::stod(text_.substr(pos_), &used);
      } catch (const std::exception&) {
        fail("a number is malformed");
      }
      if (!std::isfinite(v)) fail("a number is not finite");
      pos_ += used;
      emit(e, {ExprOp::kConst, v}, 1);
      return;
    }
    const std::string n = name();
    if (n.empty()) {
      fail(pos_ < text_.size() ? fmt::format("unexpected '{}'", text_.substr(pos_, 12))
                               : std::string("it ends where a value is expected"));
    }
    if (n == "true" || n == "false") {
      emit(e, {ExprOp::kConst, n == "true" ? 1.0 : 0.0}, 1);
      return;
    }
    if (n == "min" || n == "max") {
      if (!accept("(")) fail(n + " takes two values: " + n + "(a, b)");
      parse_or(e);
      if (!accept(",")) fail(n + " takes two values: " + n + "(a, b)");
      parse_or(e);
      if (!accept(")")) fail("a ')' is missing after " + n + "(a, b");
      binary(e, n == "min" ? ExprOp::kMin : ExprOp::kMax);
      return;
    }
    if (n == "faced") {
      parse_faced(e);
      return;
    }
    if (n == "held") {
      parse_held(e);
      return;
    }
    if (n == "x" || n == "y" || n == "z" || n == "x0" || n == "y0" || n == "z0") {
      parse_position(e, n);
      return;
    }
    if (accept(".")) {
      const std::string p = name();
      emit(e, {ExprOp::kParam, 0.0, param_index(n, p)}, 1);
      return;
    }
    emit(e, {ExprOp::kCounter, 0.0, counter_index(n)}, 1);
  }

  // The names of the entities an expression may name by name: the tokens (non-occupying).
  std::string token_names() const {
    std::vector<std::string> names;
    for (const auto& ent : names_.dyn->entities) {
      if (!ent.occupies) names.push_back(ent.name);
    }
    return names.empty() ? std::string("(none: no entity has occupies: false)") : join(names);
  }

  // The token named by the next name, or -1 for `agent` when `agent_ok`.
  int token(bool agent_ok, const std::string& what) {
    const std::string c = name();
    if (agent_ok && c == "agent") return -1;
    const int k = names_.dyn->entity_named(c);
    if (k < 0 || names_.dyn->entities[k].occupies) {
      fail(fmt::format("{} {}; {} names {}{}", quote(c),
                       k < 0 ? "names no entity" : "occupies its cell (only tokens move)", what,
                       agent_ok ? "agent or " : "", token_names()));
    }
    return k;
  }

  void state_only(const std::string& fn) {
    if (!names_.counters_allowed) {
      fail(fn + "(...) reads the episode's state, which is not known here; use parameters");
    }
  }

  // x(E), y(E), z(E): a coordinate (cells) of the agent or of a token's first instance; x0(E),
  // y0(E), z0(E): the same where it was placed at reset.
  void parse_position(Expr& e, const std::string& fn) {
    state_only(fn);
    if (!accept("(")) fail(fn + " takes an entity: " + fn + "(agent) or " + fn + "(cube)");
    const int axis = fn[0] - 'x';
    if (axis >= names_.dyn->dims) fail(fn + "(...) needs a 3D grid (grid.size of three)");
    const int body = token(true, fn + "(...)");
    if (!accept(")")) fail("a ')' is missing after " + fn + "(...");
    const ExprOp op = fn.size() == 2 ? ExprOp::kStart : ExprOp::kPos;
    emit(e, {op, 0.0, body, static_cast<std::uint64_t>(axis)}, 1);
  }

  // held(E, ...) or held(any): whether the agent holds an instance of one of these tokens.
  void parse_held(Expr& e) {
    state_only("held");
    if (!accept("(")) fail("held takes tokens: held(cube) or held(any)");
    std::uint64_t mask = 0;
    do {
      skip();
      if (accept("any")) {
        for (std::size_t i = 0; i < names_.dyn->entities.size(); ++i) {
          if (!names_.dyn->entities[i].occupies) mask |= 1ULL << i;
        }
        continue;
      }
      mask |= 1ULL << token(false, "held(...)");
    } while (accept(","));
    if (!accept(")")) fail("a ')' is missing after held(...");
    if (mask == 0) fail("held(any) can never hold: no entity has occupies: false");
    emit(e, {ExprOp::kHeld, 0.0, 0, mask}, 1);
  }

  // faced(cls, ...) or faced(any): whether the cell in front of the agent holds one of them.
  void parse_faced(Expr& e) {
    if (!names_.counters_allowed) {
      fail("faced(...) reads the episode's state, which is not known here; use parameters");
    }
    if (names_.dyn->headings == 0) {
      fail("faced(...) needs a heading (agent.headings: 4)");
    }
    if (!accept("(")) fail("faced takes classes: faced(tree) or faced(any)");
    std::uint64_t mask = 0;
    do {
      const std::string c = name();
      if (c == "any") {
        for (std::size_t i = 0; i < names_.dyn->entities.size(); ++i) {
          if (names_.dyn->entities[i].occupies) mask |= 1ULL << (2 + i);
        }
        continue;
      }
      std::vector<std::string> on_grid;
      if (!names_.dyn->border.empty()) on_grid.push_back(names_.dyn->border);
      for (const auto& ent : names_.dyn->entities) {
        if (ent.occupies && !ent.cls.empty() &&
            std::find(on_grid.begin(), on_grid.end(), ent.cls) == on_grid.end()) {
          on_grid.push_back(ent.cls);
        }
      }
      on_grid.push_back("any");
      if (names_.domain->find_class(c) == nullptr) {
        fail(fmt::format("{} names no class; on the grid are: {}", quote(c), join(on_grid)));
      }
      if (c == names_.dyn->border) {
        mask |= 1ULL << kKindBorder;
      } else if (const std::uint64_t kinds = names_.dyn->kinds_of_class(c); kinds != 0) {
        mask |= kinds;
      } else {
        fail(fmt::format(
            "class {} is never on the grid (it is neither grid.border nor an entity that "
            "occupies a cell), so this can never hold; on the grid are: {}",
            quote(c), join(on_grid)));
      }
    } while (accept(","));
    if (!accept(")")) fail("a ')' is missing after faced(...");
    emit(e, {ExprOp::kFaced, 0.0, 0, mask}, 1);
  }

  int param_index(const std::string& cls, const std::string& p) {
    const ObjectClass* c = names_.domain->find_class(cls);
    if (c == nullptr) {
      std::vector<std::string> names;
      for (const auto& k : names_.domain->classes()) names.push_back(k.name);
      fail(fmt::format("{} names no class; the classes are: {}", quote(cls), join(names)));
    }
    if (c->find(p) == nullptr) {
      std::vector<std::string> names;
      for (const auto& q : c->parameters) names.push_back(cls + "." + q.name);
      fail(fmt::format("{} names no parameter; the parameters of {} are: {}", quote(cls + "." + p),
                       escape(cls), join(names)));
    }
    auto& params = names_.dyn->params;
    const ParamRef ref{cls, p};
    for (std::size_t i = 0; i < params.size(); ++i) {
      if (params[i] == ref) return static_cast<int>(i);
    }
    params.push_back(ref);
    return static_cast<int>(params.size()) - 1;
  }

  int counter_index(const std::string& n) {
    if (!names_.counters_allowed) {
      fail(
          fmt::format("{} is not class.parameter: grid sizes, entity counts and counters' "
                      "initial values read task parameters only, not counters",
                      quote(n)));
    }
    std::vector<std::string> names;
    for (std::size_t i = 0; i < names_.dyn->counters.size(); ++i) {
      if (names_.dyn->counters[i].name == n) {
        return static_cast<int>(i);
      }
      names.push_back(names_.dyn->counters[i].name);
    }
    fail(
        fmt::format("{} names no counter (agent.counters) and is not class.parameter; the "
                    "counters are: {}",
                    quote(n), names.empty() ? std::string("(none)") : join(names)));
  }

  const Reader& r_;
  YAML::Node node_;
  std::string key_;
  Names names_;
  std::string text_;
  std::size_t pos_ = 0;
  int depth_ = 0, max_depth_ = 0;
  int nest_ = 0;
};

// An expression's value when it reads neither the state nor parameters; nullopt otherwise.
std::optional<double> constant_value(const Expr& e) {
  if (e.code.empty()) return 1.0;
  double stack[kMaxExprStack + 1];
  int n = 0;
  for (const auto& i : e.code) {
    switch (i.op) {
      case ExprOp::kConst:
        stack[n++] = i.value;
        break;
      case ExprOp::kParam:
      case ExprOp::kCounter:
      case ExprOp::kFaced:
        return std::nullopt;
      default: {
        if (i.op == ExprOp::kNot || i.op == ExprOp::kNeg) {
          stack[n - 1] = i.op == ExprOp::kNot ? (stack[n - 1] == 0.0) : -stack[n - 1];
          break;
        }
        const double b = stack[--n];
        stack[n - 1] = apply_binary(i.op, stack[n - 1], b);
      }
    }
  }
  return stack[0];
}

// An expression: a YAML scalar (a number or a text).
std::string expr_text(const Reader& r, const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) r.fail(n, key, "must be an expression (a text or a number)");
  return r.utf8(n, key);
}

class DynamicsReader {
 public:
  DynamicsReader(const Reader& r, const Domain& domain) : r_(r), domain_(domain) {}

  std::shared_ptr<const LfDynamics> read(const YAML::Node& root) {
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
      if (v < 1 || v > 100000)
        r_.fail(m, "lf_dynamics.max_steps", "must be an integer in 1..100000");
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

 private:
  Expr compile(const YAML::Node& n, const std::string& key, bool counters_allowed) {
    ExprCompiler c(r_, n, key, Names{&domain_, &d_, counters_allowed});
    return c.compile(expr_text(r_, n, key));
  }

  const ObjectClass& known_class(const YAML::Node& n, const std::string& key) {
    const std::string c = r_.string(n, key);
    if (const ObjectClass* k = domain_.find_class(c)) return *k;
    std::vector<std::string> names;
    for (const auto& k : domain_.classes()) names.push_back(k.name);
    r_.fail(n, key, fmt::format("{} names no class; the classes are: {}", quote(c), join(names)));
  }

  int small_int(const YAML::Node& n, const std::string& key, int lo, int hi) {
    const long long v = r_.integer(n, key);
    if (v < lo || v > hi)
      r_.fail(n, key, fmt::format("{} must be an integer in {}..{}", v, lo, hi));
    return static_cast<int>(v);
  }

  void read_grid(const YAML::Node& g) {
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

  void read_entities(const YAML::Node& list) {
    const std::string k = "lf_dynamics.entities";
    if (!list.IsDefined()) return;
    if (!list.IsSequence()) {
      r_.fail(list, k, "must be a list, e.g. [{class: tree, count: tree.count, layout: trees}]");
    }
    for (const auto& e : list) {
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
        r_.fail(e["name"], k + ".name", quote(ent.name) + " is a word of the expressions");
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
        if (!c.IsSequence() || c.size() != 3)
          r_.fail(c, k + ".color", "must be [r, g, b] in [0, 1]");
        for (int i = 0; i < 3; ++i) {
          ent.color[i] = r_.number(c[i], k + ".color");
          if (ent.color[i] < 0 || ent.color[i] > 1)
            r_.fail(c[i], k + ".color", "must lie in [0, 1]");
        }
      }
      if (d_.entities.size() + 2 >= 64) r_.fail(e, k, "at most 62 entities");
      d_.entities.push_back(std::move(ent));
    }
  }

  // A token named by `n` (its index), placed before the entity being read or (self_ok) that
  // entity itself, which is at index d_.entities.size().
  int earlier_token(const YAML::Node& n, const std::string& key, const DeclaredEntity* self) {
    const std::string name = r_.string(n, key);
    if (self != nullptr && name == self->name) return static_cast<int>(d_.entities.size());
    const int t = d_.entity_named(name);
    std::vector<std::string> tokens;
    for (const auto& ent : d_.entities) {
      if (!ent.occupies) tokens.push_back(ent.name);
    }
    if (t < 0 || d_.entities[t].occupies) {
      r_.fail(
          n, key,
          fmt::format("{} {}; it must name an entity with occupies: false listed before: {}",
                      quote(name), t < 0 ? "names no entity listed before" : "occupies its cell",
                      tokens.empty() ? std::string("(none)") : join(tokens)));
    }
    return t;
  }

  // An entity's placement keys: occupies, on, keeps_connected, optional, apart_from, otherwise,
  // falls.
  void read_entity_placement(const YAML::Node& e, const std::string& k, DeclaredEntity& ent) {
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
          r_.fail(on, key,
                  quote(v) + " is not a region; valid: any, floor, {floor_probability: P}");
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

  void read_placement(const YAML::Node& p) {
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

  void read_agent(const YAML::Node& a) {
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

  int counter_named(const std::string& name, const YAML::Node& n, const std::string& key) {
    std::vector<std::string> names;
    for (std::size_t i = 0; i < d_.counters.size(); ++i) {
      if (d_.counters[i].name == name) return static_cast<int>(i);
      names.push_back(d_.counters[i].name);
    }
    r_.fail(n, key,
            fmt::format("{} names no counter; the counters (agent.counters) are: {}", quote(name),
                        names.empty() ? std::string("(none)") : join(names)));
  }

  Effect read_effect(const YAML::Node& n, const std::string& key) {
    const std::string s = r_.string(n, key);
    const auto words = [&](std::size_t from) {
      const std::size_t p = s.find_first_not_of(' ', from);
      return p == std::string::npos ? std::string() : s.substr(p);
    };
    Effect e;
    if (s == "move forward") {
      if (d_.headings == 0) r_.fail(n, key, "move forward needs a heading (agent.headings: 4)");
      e.kind = EffectKind::kMoveForward;
      return e;
    }
    if (s == "turn left" || s == "turn right") {
      if (d_.headings == 0) r_.fail(n, key, "turning needs a heading (agent.headings: 4)");
      e.kind = EffectKind::kTurn;
      e.amount = s == "turn left" ? 1 : 3;
      return e;
    }
    if (s == "remove faced") {
      if (d_.headings == 0) r_.fail(n, key, "remove faced needs a heading (agent.headings: 4)");
      e.kind = EffectKind::kRemoveFaced;
      return e;
    }
    static const char* const kAxes[6] = {"move +x", "move -x", "move +y",
                                         "move -y", "move +z", "move -z"};
    for (int a = 0; a < 6; ++a) {
      if (s != kAxes[a]) continue;
      if (a >= 4 && d_.dims != 3) r_.fail(n, key, "moves along z need a 3D grid");
      e.kind = EffectKind::kMoveAxis;
      e.amount = a;
      return e;
    }
    if (s.rfind("grasp ", 0) == 0) {
      e.kind = EffectKind::kGrasp;
      const std::string name = words(6);
      const int t = d_.entity_named(name);
      if (t < 0 || d_.entities[t].occupies) {
        std::vector<std::string> tokens;
        for (const auto& ent : d_.entities) {
          if (!ent.occupies) tokens.push_back(ent.name);
        }
        r_.fail(n, key,
                fmt::format("grasp {}: {}; the agent can hold an entity with occupies: false: {}",
                            name, t < 0 ? "no such entity" : "it occupies its cell",
                            tokens.empty() ? std::string("(none)") : join(tokens)));
      }
      e.index = t;
      return e;
    }
    if (s == "release") {
      e.kind = EffectKind::kRelease;
      return e;
    }
    if (s.rfind("event ", 0) == 0) {
      e.kind = EffectKind::kEvent;
      std::string rest = words(6);
      std::string name = rest.substr(0, rest.find(' '));
      const std::size_t if_at = rest.find(" if ");
      if (rest.find(' ') != std::string::npos && if_at == std::string::npos) {
        r_.fail(n, key, "an event is 'event NAME' or 'event NAME if EXPR'");
      }
      e.index = event_index(name);
      if (if_at != std::string::npos) {
        ExprCompiler c(r_, n, key, Names{&domain_, &d_, true});
        e.value = c.compile(rest.substr(if_at + 4));
      }
      return e;
    }
    for (const auto& [tok, kind] :
         {std::pair{"+=", EffectKind::kAdd}, std::pair{"-=", EffectKind::kAdd},
          std::pair{"=", EffectKind::kSet}}) {
      const std::size_t at = s.find(tok);
      if (at == std::string::npos || at == 0) continue;
      if (std::string(tok) == "=" && (s[at - 1] == '+' || s[at - 1] == '-')) continue;
      std::string lhs = s.substr(0, at);
      while (!lhs.empty() && lhs.back() == ' ') lhs.pop_back();
      e.kind = kind;
      e.index = counter_named(lhs, n, key);
      std::string rhs = words(at + std::string(tok).size());
      if (std::string(tok) == "-=") rhs = "-(" + rhs + ")";
      ExprCompiler c(r_, n, key, Names{&domain_, &d_, true});
      e.value = c.compile(rhs);
      return e;
    }
    r_.fail(n, key,
            fmt::format("{} is not an effect; valid: move forward, turn left, turn right, remove "
                        "faced, move +x (-x, +y, -y, +z, -z), grasp ENTITY, release, COUNTER += "
                        "EXPR, COUNTER -= EXPR, COUNTER = EXPR, event NAME [if EXPR]",
                        quote(s)));
  }

  int event_index(const std::string& name) {
    for (std::size_t i = 0; i < raised_.size(); ++i) {
      if (raised_[i] == name) return static_cast<int>(i);
    }
    raised_.push_back(name);
    return static_cast<int>(raised_.size()) - 1;
  }

  void read_actions(const YAML::Node& acts) {
    const std::string k = "lf_dynamics.actions";
    r_.require_map(acts, k, "map each action's name to its list of rules");
    std::set<std::string> seen;
    for (const auto& kv : acts) {
      DeclaredAction a;
      a.name = r_.key(kv.first, k);
      const std::string ak = k + "." + a.name;
      if (!seen.insert(a.name).second) r_.fail(kv.first, ak, "given twice");
      if (!kv.second.IsSequence() || kv.second.size() == 0) {
        r_.fail(kv.second, ak, "must be a non-empty list of rules {when: EXPR, do: [EFFECT, ...]}");
      }
      bool always_fired = false;
      for (const auto& rule : kv.second) {
        r_.require_map(rule, ak, "a rule is {when: EXPR, do: [EFFECT, ...]}");
        r_.check_keys(rule, ak, {"when", "do"});
        if (always_fired) {
          r_.fail(rule, ak,
                  "this rule can never fire: the rule before it has no condition that can fail, "
                  "and an action fires its first rule that holds");
        }
        Rule out;
        if (const YAML::Node w = rule["when"]; w.IsDefined()) {
          out.when = compile(w, ak + ".when", true);
          if (const auto v = constant_value(out.when); v && *v == 0.0) {
            r_.fail(w, ak + ".when",
                    quote(out.when.text) + " is always false: the rule can never fire");
          }
        }
        always_fired = constant_value(out.when).has_value();
        const YAML::Node effects = r_.require(rule, "do", ak, "list the rule's effects");
        if (!effects.IsSequence()) r_.fail(effects, ak + ".do", "must be a list of effects");
        for (const auto& eff : effects) out.effects.push_back(read_effect(eff, ak + ".do"));
        a.rules.push_back(std::move(out));
      }
      d_.actions.push_back(std::move(a));
    }
    if (d_.actions.empty()) r_.fail(acts, k, "declare at least one action");
  }

  void read_observation(const YAML::Node& obs) {
    const std::string k = "lf_dynamics.observation";
    if (!obs.IsSequence()) r_.fail(obs, k, "must be a list of blocks, e.g. [{beams: 8, ...}]");
    bool beams = false, counters = false;
    for (const auto& b : obs) {
      r_.require_map(b, k,
                     "a block is {beams: N, range: R, classes: [...]}, {counters: [...]}, "
                     "{positions: [...]} or {flags: [...]}");
      if (b["beams"].IsDefined()) {
        d_.blocks.push_back({ObsBlockKind::kBeams, {}, {}});
        r_.check_keys(b, k, {"beams", "range", "classes"});
        if (beams) r_.fail(b, k, "one beams block at most");
        beams = true;
        d_.beams = small_int(b["beams"], k + ".beams", 4, 8);
        if (d_.beams != 4 && d_.beams != 8) {
          r_.fail(b["beams"], k + ".beams", "must be 8 (45-degree steps) or 4 (90-degree steps)");
        }
        if (d_.headings == 0) r_.fail(b, k + ".beams", "beams need a heading (agent.headings: 4)");
        d_.beam_range = r_.number(r_.require(b, "range", k, "range: R (cells)"), k + ".range");
        if (!(d_.beam_range > 0) || d_.beam_range > 1000) {
          r_.fail(b["range"], k + ".range", "must be a number of cells in (0, 1000]");
        }
        const YAML::Node cl = r_.require(b, "classes", k, "list the classes the beams see");
        if (!cl.IsSequence() || cl.size() == 0) {
          r_.fail(cl, k + ".classes", "must list classes on the grid, one slot each");
        }
        for (const auto& c : cl) {
          const std::string name = known_class(c, k + ".classes").name;
          const std::uint64_t kinds =
              name == d_.border ? (1ULL << kKindBorder) : d_.kinds_of_class(name);
          if (kinds == 0) {
            r_.fail(c, k + ".classes",
                    quote(name) +
                        " is never on the grid (neither grid.border nor an entity that occupies "
                        "a cell), so its slot would always be 0");
          }
          for (std::uint64_t seen : d_.beam_slots) {
            if (seen == kinds) r_.fail(c, k + ".classes", quote(name) + " is listed twice");
          }
          d_.beam_slots.push_back(kinds);
        }
      } else if (b["positions"].IsDefined()) {
        r_.check_keys(b, k, {"positions"});
        const YAML::Node pl = b["positions"];
        if (!pl.IsSequence() || pl.size() == 0) {
          r_.fail(pl, k + ".positions", "must list the agent or entities, e.g. [agent, cube]");
        }
        if (d_.cell_size == 0.0) {
          r_.fail(b, k + ".positions",
                  "positions are in metres: give grid.cell_size (metres per cell)");
        }
        ObsBlock block{ObsBlockKind::kPositions, {}, {}};
        for (const auto& n : pl) {
          const std::string name = r_.string(n, k + ".positions");
          block.bodies.push_back(name == "agent" ? -1
                                                 : earlier_token(n, k + ".positions", nullptr));
        }
        d_.blocks.push_back(std::move(block));
      } else if (b["flags"].IsDefined()) {
        r_.check_keys(b, k, {"flags"});
        const YAML::Node fl = b["flags"];
        if (!fl.IsSequence() || fl.size() == 0) {
          r_.fail(fl, k + ".flags", "must list expressions, e.g. [closed, \"held(cube)\"]");
        }
        ObsBlock block{ObsBlockKind::kFlags, {}, {}};
        for (const auto& n : fl) block.flags.push_back(compile(n, k + ".flags", true));
        d_.blocks.push_back(std::move(block));
      } else if (b["counters"].IsDefined()) {
        d_.blocks.push_back({ObsBlockKind::kCounters, {}, {}});
        r_.check_keys(b, k, {"counters", "high"});
        if (counters) r_.fail(b, k, "one counters block at most");
        counters = true;
        const YAML::Node cl = b["counters"];
        if (!cl.IsSequence()) r_.fail(cl, k + ".counters", "must list counters");
        for (const auto& c : cl) {
          d_.observed_counters.push_back(
              counter_named(r_.string(c, k + ".counters"), c, k + ".counters"));
        }
        if (const YAML::Node h = b["high"]; h.IsDefined()) {
          d_.counter_high = r_.number(h, k + ".high");
          if (!(d_.counter_high > 0)) r_.fail(h, k + ".high", "must be > 0");
        }
      } else {
        r_.fail(b, k, "unknown block; valid blocks: beams, counters, positions, flags");
      }
    }
    if (d_.blocks.empty()) r_.fail(obs, k, "the observation is empty");
  }

  void read_goals(const YAML::Node& g) {
    const std::string k = "lf_dynamics.goals";
    r_.require_map(g, k, "map each goal of the spec's goals to a predicate");
    std::map<std::string, Expr> by_goal;
    std::map<std::string, GoalVectors> vectors;
    int kinds[2] = {0, 0};  // predicates, goal vectors
    for (const auto& kv : g) {
      const std::string goal = r_.key(kv.first, k);
      if (!domain_.has_goal(goal)) {
        r_.fail(kv.first, k + "." + goal,
                fmt::format("{} is not in goals; valid: {}", quote(goal), join(domain_.goals())));
      }
      if (by_goal.count(goal)) r_.fail(kv.first, k + "." + goal, "given twice");
      if (kv.second.IsMap()) {
        if (kinds[0] > 0) {
          r_.fail(kv.second, k + "." + goal,
                  "goals are all predicates or all goal vectors {achieved, desired} (the "
                  "observation's layout may not change with the task's goal)");
        }
        ++kinds[1];
        vectors[goal] = read_goal_vectors(kv.second, k + "." + goal);
        const GoalVectors& first = vectors.begin()->second;
        if (vectors[goal].achieved.size() != first.achieved.size()) {
          r_.fail(kv.second, k + "." + goal,
                  fmt::format("has {} components and another goal {}: every goal's vectors have "
                              "the same size (the observation's layout)",
                              vectors[goal].achieved.size(), first.achieved.size()));
        }
        by_goal[goal] = Expr{};
        continue;
      }
      if (kinds[1] > 0) {
        r_.fail(kv.second, k + "." + goal,
                "goals are all predicates or all goal vectors {achieved, desired}");
      }
      ++kinds[0];
      Expr e = compile(kv.second, k + "." + goal, true);
      if (const auto v = constant_value(e); v && *v == 0.0) {
        r_.fail(kv.second, k + "." + goal, "always false: the goal could never be reached");
      }
      by_goal[goal] = std::move(e);
    }
    d_.goal_conditioned = kinds[1] > 0;
    for (const auto& goal : domain_.goals()) {
      auto it = by_goal.find(goal);
      if (it == by_goal.end()) {
        r_.fail(g, k + "." + goal, "missing: every goal in goals needs a predicate here");
      }
      d_.goal_names.push_back(goal);
      d_.goals.push_back(it->second);
      if (d_.goal_conditioned) d_.goal_vectors.push_back(vectors[goal]);
    }
  }

  // {achieved: V, desired: V, match: [...], tolerance: T}; V is an entity (agent or a token: its
  // position) or a list of expressions in cells.
  GoalVectors read_goal_vectors(const YAML::Node& n, const std::string& k) {
    r_.check_keys(n, k, {"achieved", "desired", "match", "tolerance"});
    if (d_.cell_size == 0.0) {
      r_.fail(n, k, "goal vectors are written in metres: give grid.cell_size (metres per cell)");
    }
    GoalVectors v;
    auto vec = [&](const char* which, std::vector<Expr>& out) {
      const std::string key = k + "." + which;
      const YAML::Node x =
          r_.require(n, which, k, "an entity (agent, cube) or a list of expressions in cells");
      if (x.IsScalar()) {
        const std::string name = r_.string(x, key);
        if (name != "agent") earlier_token(x, key, nullptr);
        static const char* const kAxes[3] = {"x", "y", "z"};
        for (int a = 0; a < d_.dims; ++a) {
          ExprCompiler c(r_, x, key, Names{&domain_, &d_, true});
          out.push_back(c.compile(std::string(kAxes[a]) + "(" + name + ")"));
        }
        return;
      }
      if (!x.IsSequence() || x.size() == 0 || x.size() > 16) {
        r_.fail(x, key, "must be an entity or a list of 1 to 16 expressions");
      }
      for (const auto& e : x) out.push_back(compile(e, key, true));
    };
    vec("achieved", v.achieved);
    vec("desired", v.desired);
    if (v.achieved.size() != v.desired.size()) {
      r_.fail(n, k,
              fmt::format("achieved has {} components and desired {}; they must match",
                          v.achieved.size(), v.desired.size()));
    }
    v.match.assign(v.achieved.size(), GoalMatch::kEqual);
    if (const YAML::Node m = n["match"]; m.IsDefined()) {
      if (!m.IsSequence() || m.size() != v.achieved.size()) {
        r_.fail(m, k + ".match",
                fmt::format("must list {} tests, one per component: equal, at_least, at_most or "
                            "any",
                            v.achieved.size()));
      }
      bool tested = false;
      for (std::size_t i = 0; i < m.size(); ++i) {
        const std::string t = r_.string(m[i], k + ".match");
        if (t == "equal") {
          v.match[i] = GoalMatch::kEqual;
        } else if (t == "at_least") {
          v.match[i] = GoalMatch::kAtLeast;
        } else if (t == "at_most") {
          v.match[i] = GoalMatch::kAtMost;
        } else if (t == "any") {
          v.match[i] = GoalMatch::kAny;
        } else {
          r_.fail(m[i], k + ".match",
                  quote(t) + " is not a test; valid: equal, at_least, at_most, any");
        }
        tested |= v.match[i] != GoalMatch::kAny;
      }
      if (!tested) r_.fail(m, k + ".match", "every component is 'any': the goal always holds");
    }
    if (const YAML::Node t = n["tolerance"]; t.IsDefined()) {
      v.tolerance = r_.number(t, k + ".tolerance");
      if (!(v.tolerance > 0.0) || v.tolerance > 1e6) {
        r_.fail(t, k + ".tolerance", "must be a number of cells in (0, 1e6], e.g. 0.5");
      }
    }
    return v;
  }

  void read_rewards(const YAML::Node& rw) {
    const std::string k = "lf_dynamics.rewards";
    if (!rw.IsDefined()) return;
    r_.require_map(rw, k, "e.g. rewards: {step: {option: step_reward, value: -1}, ...}");
    r_.check_keys(rw, k, {"step", "goal", "events"});
    auto one = [&](const YAML::Node& n, const std::string& key, std::string& option, double& value,
                   bool* source_only) {
      r_.require_map(n, key, "e.g. {option: step_reward, value: -1}");
      if (source_only) {
        r_.check_keys(n, key, {"option", "value", "source_tasks_only"});
        if (n["source_tasks_only"].IsDefined()) {
          *source_only = r_.boolean(n["source_tasks_only"], key + ".source_tasks_only");
        }
      } else {
        r_.check_keys(n, key, {"option", "value"});
      }
      if (n["option"].IsDefined()) option = r_.string(n["option"], key + ".option");
      if (n["value"].IsDefined()) {
        value = r_.number(n["value"], key + ".value");
        if (std::fabs(value) > 1e9) r_.fail(n["value"], key + ".value", "must lie in [-1e9, 1e9]");
      }
      if (option == "max_steps" || option.empty()) {
        r_.fail(n, key + ".option", "name the env option that sets this reward (not max_steps)");
      }
      for (const auto& o : options_) {
        if (o == option) r_.fail(n, key + ".option", quote(option) + " names another reward");
      }
      options_.push_back(option);
    };
    if (rw["step"].IsDefined())
      one(rw["step"], k + ".step", d_.step_option, d_.step_reward, nullptr);
    if (rw["goal"].IsDefined())
      one(rw["goal"], k + ".goal", d_.goal_option, d_.goal_reward, nullptr);
    if (const YAML::Node ev = rw["events"]; ev.IsDefined()) {
      r_.require_map(ev, k + ".events", "map each event to {option: NAME, value: V}");
      for (const auto& kv : ev) {
        DeclaredEvent e;
        e.name = r_.key(kv.first, k + ".events");
        for (const auto& other : d_.events) {
          if (other.name == e.name) r_.fail(kv.first, k + ".events." + e.name, "given twice");
        }
        e.option = e.name;
        one(kv.second, k + ".events." + e.name, e.option, e.reward, &e.source_tasks_only);
        event_nodes_.push_back(kv.first);
        d_.events.push_back(std::move(e));
      }
    }
    rewards_node_ = rw;
  }

  // Every raised event has a reward and every rewarded event is raised; the effects' event
  // indices are renumbered into d_.events.
  void check_events() {
    std::vector<int> to_declared(raised_.size(), -1);
    for (std::size_t i = 0; i < raised_.size(); ++i) {
      for (std::size_t j = 0; j < d_.events.size(); ++j) {
        if (d_.events[j].name == raised_[i]) to_declared[i] = static_cast<int>(j);
      }
      if (to_declared[i] < 0) {
        std::vector<std::string> names;
        for (const auto& e : d_.events) names.push_back(e.name);
        throw Error(fmt::format(
            "{}: lf_dynamics.actions: event {} is raised but has no reward; declare it under "
            "lf_dynamics.rewards.events (declared: {})",
            escape(d_.file), quote(raised_[i]),
            names.empty() ? std::string("(none)") : join(names)));
      }
    }
    for (std::size_t j = 0; j < d_.events.size(); ++j) {
      if (std::find(raised_.begin(), raised_.end(), d_.events[j].name) == raised_.end()) {
        r_.fail(event_nodes_[j], "lf_dynamics.rewards.events." + d_.events[j].name,
                "no rule raises this event (an effect 'event " + d_.events[j].name +
                    "'), so its reward can never be given");
      }
    }
    for (auto& a : d_.actions) {
      for (auto& rule : a.rules) {
        for (auto& e : rule.effects) {
          if (e.kind == EffectKind::kEvent) e.index = to_declared[e.index];
        }
      }
    }
  }

  const Reader& r_;
  const Domain& domain_;
  LfDynamics d_;
  std::vector<std::string> raised_;  // events named by effects, in order of first mention
  std::vector<YAML::Node> event_nodes_;
  std::vector<std::string> options_;
  YAML::Node rewards_node_;
};

}  // namespace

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
