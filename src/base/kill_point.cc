#include "base/kill_point.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <mutex>
#include <string>

namespace lfgen {

namespace {

struct KillPlan {
  std::mutex mu;
  std::map<std::string, long long> at;      // name -> count at which to die
  std::map<std::string, long long> passed;  // name -> times passed
};

// nullptr when LFGEN_KILL_AT is not set (the usual case).
KillPlan* plan() {
  static KillPlan* p = []() -> KillPlan* {
    const char* spec = std::getenv("LFGEN_KILL_AT");
    if (spec == nullptr || *spec == '\0') return nullptr;
    auto* k = new KillPlan;  // lives for the process
    std::string s(spec);
    std::size_t pos = 0;
    while (pos <= s.size()) {
      const std::size_t end = std::min(s.find(',', pos), s.size());
      const std::string item = s.substr(pos, end - pos);
      const std::size_t colon = item.rfind(':');
      if (colon != std::string::npos) {
        k->at[item.substr(0, colon)] = std::atoll(item.c_str() + colon + 1);
      }
      pos = end + 1;
    }
    return k;
  }();
  return p;
}

}  // namespace

void kill_point(const char* name) {
  KillPlan* p = plan();
  if (p == nullptr) return;
  std::lock_guard<std::mutex> lock(p->mu);
  const auto it = p->at.find(name);
  if (it == p->at.end()) return;
  if (++p->passed[name] >= it->second) ::kill(::getpid(), SIGKILL);
}

}  // namespace lfgen
