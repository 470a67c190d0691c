#include "maxinfo/core/parallel.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

namespace {

using maxinfo::core::parallel_for;

TEST(Parallel, EveryTaskRunsExactlyOnce) {
  for (std::size_t threads : {0u, 1u, 3u, 8u}) {
    const std::size_t n = 1000;
    std::vector<std::atomic<int>> runs(n);
    parallel_for(n, threads, [&](std::size_t i) { runs[i].fetch_add(1); });
    for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(runs[i].load(), 1) << "i=" << i;
  }
  int calls = 0;
  parallel_for(0, 4, [&](std::size_t) { ++calls; });
  EXPECT_EQ(calls, 0);
}

TEST(Parallel, UsesSeveralThreads) {
  std::atomic<int> inside{0}, max_inside{0};
  parallel_for(8, 4, [&](std::size_t) {
    const int now = ++inside;
    int prev = max_inside.load();
    while (now > prev && !max_inside.compare_exchange_weak(prev, now)) {
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    --inside;
  });
  EXPECT_GT(max_inside.load(), 1);
  EXPECT_LE(max_inside.load(), 4);
}

TEST(Parallel, ExceptionsPropagateAfterJoin) {
  for (std::size_t threads : {1u, 4u}) {
    std::atomic<int> finished{0};
    try {
      parallel_for(100, threads, [&](std::size_t i) {
        if (i == 10) throw std::runtime_error("task 10 failed");
        ++finished;
      });
      FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "task 10 failed");
    }
    EXPECT_LT(finished.load(), 100);
  }
}

TEST(Parallel, DefaultThreadsIsPositive) {
  EXPECT_GE(maxinfo::core::default_threads(), 1u);
}

}  // namespace
