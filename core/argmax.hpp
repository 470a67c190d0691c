#pragma once
// argmax with random tie-breaking, shared by the bandit policies and the tabular agents. Inline:
// it is the inner loop of every greedy step, and a call across libraries made the greedy steps
// of bench_bandits measurably slower (git history of docs/performance.md).

#include <cstddef>

#include "maxinfo/core/rng.hpp"

namespace maxinfo::core {

// The index of the largest of x[0..n) (n ≥ 1), ties broken uniformly at random by reservoir
// sampling (one uniform_index draw per later tie, none for the first maximum).
inline std::size_t argmax_random_tie(const double* x, std::size_t n, Rng& rng) {
  std::size_t best = 0, ties = 1;
  double best_value = x[0];
  for (std::size_t i = 1; i < n; ++i) {
    const double v = x[i];
    if (v > best_value) {
      best_value = v;
      best = i;
      ties = 1;
    } else if (v == best_value && uniform_index(rng, ++ties) == 0) {
      best = i;
    }
  }
  return best;
}

}  // namespace maxinfo::core
