// The expression compiler of lf_expr.h: a recursive-descent parser that emits stack code as it
// goes, resolving names against the declaration read so far.
#include "oomdp/lf_expr.h"
#include "base/yaml_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "base/quote.h"
#include "oomdp/domain.h"
#include "oomdp/lf_dynamics.h"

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
namespace {

// Compiles one expression; on a problem, fails at `node` with the expression quoted.
class ExprCompiler {
 public:
  ExprCompiler(const Reader& r, const YAML::Node& node, std::string key, const ExprNames& names,
               std::string shown)
      : r_(r), node_(node), key_(std::move(key)), names_(names), shown_(std::move(shown)) {}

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
  // Quotes what the user wrote (shown_, else the expression), and, for an unquoted YAML text
  // whose '(' outnumber its ')', says that YAML may have cut it at a comma (a flow list item
  // such as [hp -= min(hp, 1)] is "hp -= min(hp" and "1)").
  [[noreturn]] void fail(const std::string& msg) const {
    const std::string& shown = shown_.empty() ? text_ : shown_;
    std::string hint;
    if (node_.IsDefined() && node_.Tag() == "?" &&
        std::count(shown.begin(), shown.end(), '(') > std::count(shown.begin(), shown.end(), ')')) {
      hint =
          "; if it holds a comma, quote the whole text: YAML ends an unquoted item of a [...] "
          "list or {...} mapping at a comma, e.g. \"hp -= min(hp, 1)\"";
    }
    r_.fail(node_, key_, fmt::format("in {}: {}{}", quote(shown), msg, hint));
  }
  // The text from `at`, at most 16 characters, trailing spaces left out: where a message points.
  std::string excerpt(std::size_t at) const {
    std::string e = text_.substr(at, 16);
    while (!e.empty() && e.back() == ' ') e.pop_back();
    return e;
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
    const std::size_t at = pos_;
    const std::string n = name();
    if (n.empty()) {
      fail(pos_ < text_.size() ? fmt::format("unexpected '{}'", text_.substr(pos_, 12))
                               : std::string("it ends where a value is expected"));
    }
    // A word where a value belongs: point at it, not at a counter it does not name.
    if (n == "and" || n == "or") {
      fail(fmt::format("a value is missing before {} (at '{}'); {} joins two conditions", quote(n),
                       excerpt(at), quote(n)));
    }
    if (n == "not") {
      fail(
          fmt::format("'not' stands inside an operand (at '{}'); it negates a whole comparison "
                      "('not n == 1' is 'not (n == 1)'): put it in parentheses, e.g. (not b)",
                      excerpt(at)));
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
  ExprNames names_;
  std::string shown_;
  std::string text_;
  std::size_t pos_ = 0;
  int depth_ = 0, max_depth_ = 0;
  int nest_ = 0;
};

}  // namespace

Expr compile_expr(const Reader& r, const YAML::Node& node, const std::string& key,
                  const ExprNames& names, const std::string& text, const std::string& shown) {
  ExprCompiler c(r, node, key, names, shown);
  return c.compile(text);
}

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

}  // namespace lfgen::oomdp
