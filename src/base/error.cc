#include "base/error.h"

#include <cstdio>
#include <cstdlib>

namespace lfgen {

void check_failed(const char* expr, const char* file, int line) {
  std::fprintf(stderr, "lfgen: internal check failed: %s (%s:%d); please report this bug\n", expr,
               file, line);
  std::abort();
}

}  // namespace lfgen
