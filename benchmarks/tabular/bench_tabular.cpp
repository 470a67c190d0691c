// Google Benchmark program for tabular/: one soft value iteration sweep (V = α·logsumexp((Q+βI)/α)
// per state, then Q = r + γ P V over the sparse rows) on Garnet(S = 1e4, A = 10, branching 10)
// and DeepSea(N = 50), against a plain streaming pass that reads the same bytes (successor
// indices, probabilities, rewards, Q, bonus) and sums them. Results: docs/performance.md.
#include <benchmark/benchmark.h>

#include <cstdint>

#include "maxinfo/tabular/environments.hpp"
#include "maxinfo/tabular/soft_bellman.hpp"

namespace {

namespace tab = maxinfo::tabular;

tab::Environment make(bool garnet) {
  tab::EnvParams p;
  if (garnet) {
    p.name = "garnet";
    p.size = 10000;
    p.actions = 10;
    p.branching = 10;
  } else {
    p.name = "deepsea";
    p.size = 50;
  }
  p.gamma = 0.99;
  return tab::make_environment(p);
}

// The bytes one sweep must read at least once.
double sweep_bytes(const tab::SparseMdp& m) {
  const double rows = static_cast<double>(m.num_states) * m.num_actions;
  return static_cast<double>(m.num_transitions()) * (sizeof(tab::Index) + sizeof(double)) +
         rows * (sizeof(std::int64_t) + 3 * sizeof(double));  // row_start, reward, Q, bonus
}

void BM_SoftValueIterationSweep(benchmark::State& state) {
  const tab::Environment env = make(state.range(0) == 0);
  const tab::SparseMdp& m = env.mdp;
  const tab::QTable bonus = tab::QTable::Constant(m.num_states, m.num_actions, 0.1);
  tab::QTable q = tab::QTable::Zero(m.num_states, m.num_actions), next = q;
  Eigen::VectorXd v(m.num_states);
  tab::SoftValueScratch scratch;
  for (auto _ : state) {
    tab::soft_state_value_into(q, bonus, {0.1, 0.5}, v, scratch);
    tab::bellman_backup_into(m, v, next);
    q.swap(next);
    benchmark::DoNotOptimize(q.data());
  }
  state.SetItemsProcessed(state.iterations());  // sweeps
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * sweep_bytes(m)));
  state.SetLabel(env.description);
}

void BM_StreamingPass(benchmark::State& state) {
  const tab::Environment env = make(state.range(0) == 0);
  const tab::SparseMdp& m = env.mdp;
  const tab::QTable bonus = tab::QTable::Constant(m.num_states, m.num_actions, 0.1);
  const tab::QTable q = tab::QTable::Zero(m.num_states, m.num_actions);
  const auto rows = static_cast<std::int64_t>(m.num_states) * m.num_actions;
  for (auto _ : state) {
    // read every byte a sweep reads, in order, with the least work per element
    double acc = 0.0;
    std::int64_t iacc = 0;
    for (std::int64_t j = 0; j < m.num_transitions(); ++j) {
      acc += m.probability[j];
      iacc += m.next_state[j];
    }
    for (std::int64_t k = 0; k < rows; ++k) {
      acc += m.reward.data()[k] + q.data()[k] + bonus.data()[k];
      iacc += m.row_start[k];
    }
    benchmark::DoNotOptimize(acc);
    benchmark::DoNotOptimize(iacc);
  }
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * sweep_bytes(m)));
  state.SetLabel(env.description);
}

}  // namespace

// Arg 0: Garnet(1e4, 10, 10); arg 1: DeepSea(50).
BENCHMARK(BM_SoftValueIterationSweep)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StreamingPass)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
