// The expression language of `lf_dynamics:` (docs/lf_dynamics.md, "Expressions"): its value
// types, and the compiler that turns a text such as "wood >= min(2, tree.count) and stone >= 1"
// into a flat stack program, every name resolved against the declaration read so far.
//
// Grammar, loosest binding first (the compiler is a recursive descent in this order):
//   or      := and ("or" and)*
//   and     := not ("and" not)*
//   not     := "not" not | cmp                  ("not a == b" is "not (a == b)")
//   cmp     := sum [("<=" | ">=" | "==" | "!=" | "<" | ">") sum]   (at most one comparison)
//   sum     := prod (("+" | "-") prod)*         (left to right)
//   prod    := unary (("*" | "/") unary)*       (left to right)
//   unary   := "-" unary | primary
//   primary := "(" or ")" | NUMBER | "true" | "false" | "min(" or "," or ")" | "max(" ... ")"
//            | "faced(" CLASS ("," CLASS)* ")" | "faced(any)" | "held(" TOKEN ("," ...)* ")"
//            | "held(any)" | ("x" | "y" | "z" | "x0" | "y0" | "z0") "(" ("agent" | TOKEN) ")"
//            | CLASS "." PARAMETER | COUNTER
// A NUMBER starts with a digit or '.' and is read by std::stod (so "1e3" is a number); names are
// letters, digits and '_'; a word (or, and, not, ...) must not run on into a name ("order" is a
// name). Booleans are 0 and 1: comparisons, and/or/not give 0 or 1, and and/or/not take any
// non-zero value as true. `/` is floating-point division, and a division by 0 gives 0.
// An expression nests at most 64 levels and needs at most kMaxExprStack values.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace lfgen::yaml {
class Reader;
}

namespace lfgen::oomdp {

class Domain;
using yaml::Reader;
struct LfDynamics;

// Deepest value stack an expression may need (checked when it is compiled).
inline constexpr int kMaxExprStack = 16;

enum class ExprOp : std::uint8_t {
  kConst,    // push value
  kParam,    // push the task's total of params[index] (bound to a constant by the env)
  kCounter,  // push counters[index]
  kFaced,    // push 1 when the faced cell's kind is in `mask` (bit k: kind k), else 0
  kPos,      // push a coordinate (axis `mask`: 0 x, 1 y, 2 z) of body `index` (-1: the agent, else
             // the first instance of entity `index`), in cells
  kStart,    // the same, at reset (where the body was placed)
  kHeld,     // push 1 when the agent holds an instance of an entity in `mask` (bit i: entity i)
  kAdd,
  kSub,
  kMul,
  kDiv,
  kLt,
  kLe,
  kGt,
  kGe,
  kEq,
  kNe,
  kAnd,
  kOr,
  kMin,
  kMax,  // pop 2, push 1
  kNot,
  kNeg,  // pop 1, push 1
};

// The value of a two-operand op (kAdd .. kMax; 0 for any other): one definition for the env's
// interpreter and the reader's constant folding. Division by 0 gives 0; booleans are 0 / 1.
inline double apply_binary(ExprOp op, double a, double b) {
  switch (op) {
    case ExprOp::kAdd:
      return a + b;
    case ExprOp::kSub:
      return a - b;
    case ExprOp::kMul:
      return a * b;
    case ExprOp::kDiv:
      return b != 0.0 ? a / b : 0.0;
    case ExprOp::kLt:
      return a < b;
    case ExprOp::kLe:
      return a <= b;
    case ExprOp::kGt:
      return a > b;
    case ExprOp::kGe:
      return a >= b;
    case ExprOp::kEq:
      return a == b;
    case ExprOp::kNe:
      return a != b;
    case ExprOp::kAnd:
      return a != 0.0 && b != 0.0;
    case ExprOp::kOr:
      return a != 0.0 || b != 0.0;
    case ExprOp::kMin:
      return b < a ? b : a;
    case ExprOp::kMax:
      return a < b ? b : a;
    default:
      return 0.0;
  }
}

struct ExprInstr {
  ExprOp op = ExprOp::kConst;
  double value = 0.0;
  int index = 0;
  std::uint64_t mask = 0;
};

// An expression, e.g. "wood >= min(2, tree.count) and stone >= 1". Booleans are 0 / 1.
struct Expr {
  std::vector<ExprInstr> code;  // empty: the constant 1 (true)
  std::string text;             // as written, for messages
  bool reads_faced() const;
  bool reads_counters() const;
  bool reads_bodies() const;  // positions or what is held
};

// What an expression may name: task parameters (class.param, added to dyn->params as they are
// met), counters, the entities (tokens by name) and the classes on the grid (for faced(...)).
struct ExprNames {
  const Domain* domain = nullptr;
  LfDynamics* dyn = nullptr;
  bool counters_allowed = true;  // counter initial values and entity counts read parameters only
};

// Compiles `text`. Throws lfgen::Error through r.fail(node, key, ...) on a problem, with what
// the user wrote quoted: "FILE:LINE: KEY: in 'SHOWN': what is wrong; what is valid". `shown` is
// the whole text `text` was taken from (an effect such as "hp -= min(hp, 1)"; empty: `text`).
Expr compile_expr(const Reader& r, const YAML::Node& node, const std::string& key,
                  const ExprNames& names, const std::string& text, const std::string& shown = "");

// An expression's value when it reads neither the state nor parameters (an empty expression:
// 1, true); nullopt otherwise. What tells a rule or goal that can never hold.
std::optional<double> constant_value(const Expr& e);

}  // namespace lfgen::oomdp
