// What memory this process can still have, so that a config whose buffers cannot fit is
// refused with the figures before any work, not killed by std::bad_alloc (or the OOM killer)
// when it allocates them.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace lfgen {

// The least of what the system reports this process can still allocate and touch: the
// machine's MemAvailable (/proc/meminfo), the address-space limit (RLIMIT_AS) less the address
// space in use, and the cgroup's memory.max less its memory.current. nullopt when none is known.
std::optional<std::uint64_t> available_memory_bytes();

// "11.8 GB" (decimal units, three significant figures).
std::string human_bytes(double bytes);

// Throws lfgen::Error "WHAT needs N of memory, more than the M this process can have now:
// REMEDY" when `bytes` is more than available_memory_bytes() (nothing when that is unknown).
void require_memory(std::uint64_t bytes, const std::string& what, const std::string& remedy);

}  // namespace lfgen
