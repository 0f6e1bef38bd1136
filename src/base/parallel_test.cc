#include "base/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

namespace lfgen {
namespace {

TEST(ParallelFor, RunsEveryIndexOnceWhateverTheJobs) {
  for (int jobs : {1, 2, 4, 64}) {
    std::vector<std::atomic<int>> seen(1000);
    parallel_for(1000, jobs, [&](int i) { ++seen[static_cast<std::size_t>(i)]; });
    for (const auto& s : seen) ASSERT_EQ(s.load(), 1) << jobs << " jobs";
  }
  int calls = 0;
  parallel_for(0, 2, [&](int) { ++calls; });
  EXPECT_EQ(calls, 0);
}

TEST(ParallelFor, ResultsWrittenByIndexAreTheSameWithOneOrTwoJobs) {
  auto work = [](int jobs) {
    std::vector<double> out(257);
    parallel_for(257, jobs, [&](int i) {
      double x = i;
      for (int k = 0; k < 1000; ++k) x = x * 0.999 + 1.0;
      out[static_cast<std::size_t>(i)] = x;
    });
    return out;
  };
  EXPECT_EQ(work(1), work(2));
}

TEST(ParallelFor, AnExceptionIsRethrownAfterEveryThreadEnds) {
  std::atomic<int> done{0};
  EXPECT_THROW(parallel_for(100, 2,
                            [&](int i) {
                              if (i == 7) throw std::runtime_error("seven");
                              ++done;
                            }),
               std::runtime_error);
  EXPECT_EQ(done.load(), 99);  // the other indices still ran
}

}  // namespace
}  // namespace lfgen
