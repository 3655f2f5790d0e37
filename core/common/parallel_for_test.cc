#include "core/common/parallel_for.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace semroad {
namespace {

TEST(ParallelForTest, CallsEveryItemOnceWhateverTheThreadCount) {
  for (const int threads : {1, 2, 3, 8}) {
    std::vector<int> calls(1000, 0);
    ParallelFor(static_cast<int>(calls.size()), threads, [&](int i) { ++calls[i]; });
    for (size_t i = 0; i < calls.size(); ++i) ASSERT_EQ(calls[i], 1) << i << ", " << threads;
  }
  ParallelFor(0, 2, [](int) { FAIL() << "no items, no calls"; });
}

TEST(ParallelForTest, RethrowsWhatAnItemThrows) {
  EXPECT_THROW(ParallelFor(100, 2,
                           [](int i) {
                             if (i == 37) throw std::runtime_error("item 37");
                           }),
               std::runtime_error);
}

}  // namespace
}  // namespace semroad
