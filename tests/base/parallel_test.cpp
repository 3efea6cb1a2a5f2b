// parallel_for: every index once, and a body's exception reaches the caller (the demo
// aborted with "terminate called without an active exception" when one did not).
#include "fapkit/base/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

namespace fapkit {
namespace {

TEST(ParallelFor, VisitsEveryIndexOnce) {
  std::vector<std::atomic<int>> seen(1000);
  parallel_for(1000, [&](int b, int e, int) {
    for (int i = b; i < e; ++i) ++seen[static_cast<std::size_t>(i)];
  }, 7, 4);
  for (const auto& s : seen) EXPECT_EQ(s.load(), 1);
}

TEST(ParallelFor, AnExceptionInAWorkerReachesTheCaller) {
  for (int threads : {1, 2, 4}) {
    EXPECT_THROW(
        {
          try {
            parallel_for(200, [&](int b, int, int) {
              if (b == 3) throw std::runtime_error("item 3: cannot write track.json");
            }, 1, threads);
          } catch (const std::runtime_error& e) {
            EXPECT_STREQ(e.what(), "item 3: cannot write track.json");
            throw;
          }
        },
        std::runtime_error);
  }
}

}  // namespace
}  // namespace fapkit
