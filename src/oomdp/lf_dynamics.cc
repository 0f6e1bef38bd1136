// LfDynamics's lookups (oomdp/lf_dynamics.h).
#include "oomdp/lf_dynamics.h"

namespace lfgen::oomdp {

std::vector<std::string> LfDynamics::option_names() const {
  std::vector<std::string> out = {"max_steps", step_option, goal_option};
  for (const auto& e : events) out.push_back(e.option);
  return out;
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

}  // namespace lfgen::oomdp
