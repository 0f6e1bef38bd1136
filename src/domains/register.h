// Registers every built-in env (both fidelities of each shipped domain, and the template
// domain) with a registry. Registry::global() calls it once, on first use.
#pragma once

namespace lfgen::env {
class Registry;
}

namespace lfgen::domains {

void register_builtin_envs(env::Registry& registry);

}  // namespace lfgen::domains
