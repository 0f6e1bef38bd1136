// The random baseline's field table and registry entry.
#include "rl/random_config.h"

#include "rl/config_fields.h"

namespace lfgen::rl {

namespace fields {
struct RandomTable {
  template <class F>
  static void fields(RandomConfig& c, F&& f) {
    f("num_envs", c.num_envs, Positive{kMaxEnvs});
  }
};
}  // namespace fields

Algorithm random_algorithm() {
  Algorithm a = fields::entry<RandomConfig, fields::RandomTable>(
      "uniform random actions, no learning: the floor a learner should clear");
  a.discrete_actions = true;
  a.box_actions = true;
  return a;
}

}  // namespace lfgen::rl
