// declared_grid's fixed cells (entities[].at, agent.start.at; docs/lf_dynamics.md): bound to a
// task's cells when the program is compiled, and placed at every reset before any draw, so
// that the random draws keep off them.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "base/error.h"
#include "base/quote.h"
#include "domains/declared/declared_env.h"

namespace lfgen::domains::declared {
namespace {

// An `at` coordinate's value: its parameters and `i` are constants here.
double coordinate(const oomdp::Expr& e, const std::vector<double>& params, int i) {
  oomdp::Expr c = e;
  for (auto& instr : c.code) {
    if (instr.op == oomdp::ExprOp::kParam) instr = {oomdp::ExprOp::kConst, params[instr.index]};
    if (instr.op == oomdp::ExprOp::kIndex) instr = {oomdp::ExprOp::kConst, double(i)};
  }
  return oomdp::constant_value(c).value_or(0.0);
}

}  // namespace

void DeclaredProgram::bind_fixed(const std::vector<double>& params) {
  const oomdp::LfDynamics& d = *dyn;
  const std::string size =
      d.dims == 3 ? fmt::format("{} x {} x {}", w, h, depth) : fmt::format("{} x {}", w, h);
  // The unpadded cell of `at` for instance i, checked against the grid.
  auto cell_of = [&](const std::vector<oomdp::Expr>& at, int i, const std::string& who) {
    const int n[3] = {w, h, depth};
    int p[3] = {0, 0, 0};
    for (int a = 0; a < d.dims; ++a) {
      const double v = coordinate(at[a], params, i);
      if (!std::isfinite(v) || std::floor(v) != v || v < 0 || v >= n[a]) {
        throw Error(fmt::format(
            "declared_grid: the {} of {}, {}, is {} in this task; it must be an integer cell "
            "inside the {} grid ({} in 0..{})",
            "xyz"[a], who, quote(at[a].text), v, size, "xyz"[a], n[a] - 1));
      }
      p[a] = static_cast<int>(v);
    }
    return p[0] + w * (p[1] + h * p[2]);
  };
  std::vector<char> occupied(static_cast<std::size_t>(cells), 0);
  std::vector<std::int32_t> free_cells;  // fixed tokens and the agent: no entity may occupy them
  at_cells.assign(d.entities.size(), {});
  for (std::size_t k = 0; k < d.entities.size(); ++k) {
    const oomdp::DeclaredEntity& ent = d.entities[k];
    if (ent.at.empty()) continue;
    for (int i = 0; i < counts[k]; ++i) {
      const std::string who = fmt::format("{} (instance {})", quote(ent.name), i);
      const int u = cell_of(ent.at, i, who);
      if (occupied[u]) {
        throw Error(fmt::format(
            "declared_grid: {} is on cell [{}, {}], which another entity occupies; give each "
            "occupying entity its own cell",
            who, body_at(u).p[0], body_at(u).p[1]));
      }
      if (ent.occupies) {
        occupied[u] = 1;
      } else {
        free_cells.push_back(u);
      }
      at_cells[k].push_back(u);
    }
  }
  if (!d.agent_at.empty()) {
    agent_at = cell_of(d.agent_at, 0, "the agent");
    free_cells.push_back(agent_at);
  }
  agent_heading = d.agent_heading;
  for (const std::int32_t u : free_cells) {
    if (occupied[u]) {
      throw Error(fmt::format(
          "declared_grid: a fixed token or the agent's fixed start is on cell [{}, {}], which "
          "a fixed entity occupies; move one of them",
          body_at(u).p[0], body_at(u).p[1]));
    }
  }
  fixed_free = std::move(free_cells);
}

void DeclaredEnv::place_fixed() {
  for (std::size_t k = 0; k < prog_->at_cells.size(); ++k) {
    const std::vector<std::int32_t>& at = prog_->at_cells[k];
    if (at.empty()) continue;
    if (prog_->dyn->entities[k].occupies) {
      for (const std::int32_t u : at) {
        grid_[prog_->body_at(u).cell] = static_cast<std::uint8_t>(2 + k);
        occupied_[n_occupied_++] = u;
      }
    } else {
      for (std::size_t i = 0; i < at.size(); ++i) {
        bodies_[prog_->first_body[k] + static_cast<int>(i)] = prog_->body_at(at[i]);
      }
    }
  }
}

int DeclaredEnv::exclude_fixed(int at) {
  for (const std::int32_t u : prog_->fixed_free) excluded_[at++] = u;
  return at;
}

}  // namespace lfgen::domains::declared
