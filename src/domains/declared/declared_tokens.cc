// declared_grid's walk-on tokens: on(E, ...) (an instance on the agent's cell, whichever of
// them) and `remove TOKEN` (docs/lf_dynamics.md, Effects). A removed token's cell is -1, which
// no cell equals, so on(), grasp and the layouts pass it by; its position stays its last one.
#include "domains/declared/declared_env.h"

namespace lfgen::domains::declared {

bool DeclaredEnv::on(std::uint64_t mask) const {
  const int at = bodies_[0].cell;
  for (std::size_t b = 1; b < bodies_.size(); ++b) {
    if (bodies_[b].cell == at && ((mask >> prog_->body_entity[b]) & 1ULL)) return true;
  }
  return false;
}

void DeclaredEnv::remove_token(int entity) {
  const int at = bodies_[0].cell;
  for (int b = prog_->first_body[entity], end = b + prog_->counts[entity]; b < end; ++b) {
    if (bodies_[b].cell != at) continue;
    bodies_[b].cell = -1;
    if (held_ == b) held_ = -1;
    return;
  }
}

}  // namespace lfgen::domains::declared
