// parallel_for: fn(i) for i in [0, n) on `jobs` threads (the calling thread alone when jobs is
// 1). Work is handed out in index order; the first exception is rethrown after all threads end.
#pragma once

#include <functional>

namespace lfgen {

void parallel_for(int n, int jobs, const std::function<void(int)>& fn);

}  // namespace lfgen
