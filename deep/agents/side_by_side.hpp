#pragma once

// Two independent pieces of work on two threads (or one after the other), with exceptions from
// either side rethrown on the caller's thread: the learners use it to run networks that share
// nothing (the twin critic's heads, ε-MaxInfoSAC's two learners) on both cores.

#include <future>
#include <utility>

#include "maxinfo/core/signals.hpp"

namespace maxinfo::deep {

// Runs first() and second(), concurrently when parallel (second on a new thread); the results
// must not depend on the order. An exception from either is rethrown after both have finished.
template <class F, class G>
void side_by_side(bool parallel, F&& first, G&& second) {
  if (!parallel) {
    first();
    second();
    return;
  }
  // The new thread never takes a stop signal: oneDNN's kernels may run there with rsp pointing
  // into the heap, where a signal frame would be written (core/signals.hpp).
  std::future<void> other = std::async(std::launch::async, [&second] {
    core::block_stop_signals_in_this_thread();
    second();
  });
  try {
    first();
  } catch (...) {
    other.wait();
    throw;
  }
  other.get();
}

}  // namespace maxinfo::deep
