#include "domains/register.h"

#include "domains/crafter/crafter.h"
#include "domains/pick_place/pick_place.h"
#include "domains/template/template.h"
#include "env/registry.h"

namespace lfgen::domains {

// One line per domain: a new domain adds its register call here (see template/template.h).
void register_builtin_envs(env::Registry& registry) {
  crafter::register_envs(registry);
  pick_place::register_envs(registry);
  template_domain::register_envs(registry);
}

}  // namespace lfgen::domains
