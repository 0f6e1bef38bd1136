#include "base/memory.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "base/error.h"

namespace lfgen {

namespace {

// A number from the first line of `path` that starts with `key` (then `scale` per unit), or
// the first word of the file when key is empty; nullopt when absent or not a number ("max").
std::optional<std::uint64_t> number_in(const char* path, const std::string& key,
                                       std::uint64_t scale) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (!key.empty() && line.rfind(key, 0) != 0) continue;
    std::istringstream words(key.empty() ? line : line.substr(key.size()));
    std::uint64_t v = 0;
    if (words >> v) return v * scale;
    return std::nullopt;
  }
  return std::nullopt;
}

void keep_least(std::optional<std::uint64_t>* least, std::optional<std::uint64_t> v) {
  if (v && (!*least || *v < **least)) *least = v;
}

}  // namespace

std::optional<std::uint64_t> available_memory_bytes() {
  std::optional<std::uint64_t> least;
  keep_least(&least, number_in("/proc/meminfo", "MemAvailable:", 1024));
  rlimit as{};
  if (getrlimit(RLIMIT_AS, &as) == 0 && as.rlim_cur != RLIM_INFINITY) {
    const auto pages = number_in("/proc/self/statm", "", 1);
    const std::uint64_t used =
        pages ? *pages * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE)) : 0;
    keep_least(&least, as.rlim_cur > used ? as.rlim_cur - used : 0);
  }
  const auto max = number_in("/sys/fs/cgroup/memory.max", "", 1);
  const auto current = number_in("/sys/fs/cgroup/memory.current", "", 1);
  if (max && current) keep_least(&least, *max > *current ? *max - *current : 0);
  return least;
}

std::string human_bytes(double bytes) {
  const char* units[] = {"bytes", "kB", "MB", "GB", "TB", "PB", "EB"};
  int u = 0;
  while (bytes >= 1000.0 && u < 6) {
    bytes /= 1000.0;
    ++u;
  }
  return u == 0 ? fmt::format("{:.0f} bytes", bytes) : fmt::format("{:.3g} {}", bytes, units[u]);
}

void require_memory(std::uint64_t bytes, const std::string& what, const std::string& remedy) {
  const auto available = available_memory_bytes();
  if (!available || bytes <= *available) return;
  throw Error(fmt::format("{} needs {} of memory, more than the {} this process can have now: {}",
                          what, human_bytes(static_cast<double>(bytes)),
                          human_bytes(static_cast<double>(*available)), remedy));
}

}  // namespace lfgen
