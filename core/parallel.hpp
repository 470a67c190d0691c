#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "maxinfo/core/signals.hpp"

namespace maxinfo::core {

// The number of hardware threads (at least 1): the default for --threads.
inline std::size_t default_threads() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : n;
}

// Runs task(i) for every i in [0, n_tasks) on up to `threads` threads (0 = default_threads()),
// each thread claiming the next index from a shared counter so uneven tasks balance.
// Contract: results are identical for any thread count when task i writes only to its own slot
// i and draws from its own RNG stream (Rng.ParallelStreamsMatchAcrossThreadCounts,
// Likelihood.FitIsIdenticalForAnyThreadCount, Trainer.ResultsDoNotDependOnTheThreadCount).
// The first exception thrown by a task is rethrown here after all threads have joined; once a
// task has failed, indices not yet claimed are skipped.
template <class F>
void parallel_for(std::size_t n_tasks, std::size_t threads, F&& task) {
  if (n_tasks == 0) return;
  if (threads == 0) threads = default_threads();
  threads = std::min(threads, n_tasks);
  if (threads == 1) {
    for (std::size_t i = 0; i < n_tasks; ++i) task(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr first_error;
  std::mutex error_mutex;
  auto worker = [&] {
    while (!failed.load(std::memory_order_relaxed)) {
      const std::size_t i = next.fetch_add(1, std::memory_order_relaxed);
      if (i >= n_tasks) return;
      try {
        task(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!first_error) first_error = std::current_exception();
        failed.store(true, std::memory_order_relaxed);
        return;
      }
    }
  };
  {
    std::vector<std::jthread> pool;
    pool.reserve(threads - 1);
    for (std::size_t t = 0; t + 1 < threads; ++t)
      pool.emplace_back([&] {
        block_stop_signals_in_this_thread();  // signals go to the main thread (core/signals.hpp)
        worker();
      });
    worker();  // the calling thread works too
  }            // jthreads join here
  if (first_error) std::rethrow_exception(first_error);
}

}  // namespace maxinfo::core
