// Google Benchmark program for gp/: the incremental update against a full refit, prediction at
// K arms, a 1000-step GP-UCB loop with the PosteriorCache against one that refits every step, a
// STREAM-like memory-bandwidth probe, and the memory footprint of the GP and the cache.
//
// Problem everywhere: Matérn-5/2, lengthscale 0.2, outputscale 1, noise variance 0.01, d = 2,
// points uniform in [0, 1)², K = 1000 arms, fixed seeds. Results: docs/performance.md.
#include <benchmark/benchmark.h>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "maxinfo/core/rng.hpp"
#include "maxinfo/gp/gaussian_process.hpp"
#include "maxinfo/gp/kernel.hpp"
#include "maxinfo/gp/posterior_cache.hpp"

namespace {

namespace core = maxinfo::core;
using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using maxinfo::gp::GaussianProcess;
using maxinfo::gp::Kernel;
using maxinfo::gp::KernelType;
using maxinfo::gp::PosteriorCache;

constexpr int kDim = 2;
constexpr Index kArms = 1000;
constexpr double kLengthscale = 0.2;
constexpr double kOutputscale = 1.0;
constexpr double kNoise = 0.01;
constexpr std::uint64_t kSeed = 20260601;
constexpr Index kMaxN = 4000;  // largest n of the micro benchmarks
constexpr Index kBatch = 10;   // adds timed from one restored state (see BM_IncrementalAdd)
constexpr int kLoopSteps = 1000;
constexpr int kCheckSteps = 100;  // steps over which both loops must pick the same arms
constexpr double kDelta = 0.1;
constexpr double kGB = 1e9;

Kernel bench_kernel() {
  return Kernel::isotropic(KernelType::matern52, kDim, kLengthscale, kOutputscale);
}

// n × d points uniform in [0, 1)², row by row from the stream (problem, stream).
MatrixXd uniform_points(Index n, std::uint64_t stream) {
  core::Rng rng = core::make_rng(kSeed, {core::stream_id(core::StreamPurpose::problem), stream});
  MatrixXd X(n, kDim);
  for (Index i = 0; i < n; ++i)
    for (Index k = 0; k < kDim; ++k) X(i, k) = core::uniform01(rng);
  return X;
}

// The shared data: the arm set, and a pool of kMaxN + kBatch inputs with noisy targets of a
// smooth test function. The micro benchmarks at n use the first n pool points as the data held
// and the next kBatch points as the observations to add.
struct Data {
  MatrixXd arms;
  MatrixXd pool;
  VectorXd targets;
};

const Data& data() {
  static const Data d = [] {
    Data out;
    out.arms = uniform_points(kArms, 1);
    out.pool = uniform_points(kMaxN + kBatch, 2);
    core::Rng rng = core::make_rng(kSeed, {core::stream_id(core::StreamPurpose::noise), 2});
    out.targets.resize(out.pool.rows());
    for (Index i = 0; i < out.pool.rows(); ++i) {
      const double x0 = out.pool(i, 0), x1 = out.pool(i, 1);
      out.targets[i] = std::sin(2.0 * std::numbers::pi * x0) * std::cos(3.0 * x1) +
                       std::sqrt(kNoise) * core::standard_normal(rng);
    }
    return out;
  }();
  return d;
}

// A GP holding the first n pool points and a cache over the arms in step with it, both with room
// for kBatch more observations. Built once per n and kept (the n = 4000 one takes ~2 s to build).
struct Warm {
  GaussianProcess gp;
  PosteriorCache cache;
};

std::unique_ptr<Warm> build_warm(Index n) {
  const Data& d = data();
  GaussianProcess gp(bench_kernel(), kNoise);
  gp.fit(d.pool.topRows(n), d.targets.head(n));
  gp.reserve(n + kBatch);
  PosteriorCache cache(gp, d.arms);
  cache.reserve(n + kBatch);
  return std::make_unique<Warm>(Warm{std::move(gp), std::move(cache)});
}

const Warm& warm(Index n) {
  static std::map<Index, std::unique_ptr<Warm>> built;
  auto& slot = built[n];
  if (!slot) slot = build_warm(n);
  return *slot;
}

// β_t = 2 log(K t² π² / (6δ)) (Srinivas et al. 2010, finite arm set), t = 1, 2, ...
double ucb_beta(Index num_arms, double t) {
  const double pi2 = std::numbers::pi * std::numbers::pi;
  return 2.0 * std::log(static_cast<double>(num_arms) * t * t * pi2 / (6.0 * kDelta));
}

// argmax_i μ_i + √β σ_i; the first index wins a tie. Both loops use this one function.
Index ucb_argmax(const VectorXd& mean, const VectorXd& latent_variance, double sqrt_beta) {
  Index best = 0;
  double best_score = -std::numeric_limits<double>::infinity();
  for (Index i = 0; i < mean.size(); ++i) {
    const double score = mean[i] + sqrt_beta * std::sqrt(latent_variance[i]);
    if (score > best_score) {
      best_score = score;
      best = i;
    }
  }
  return best;
}

// Bytes of L read by the forward solve of one add() with m observations already held: the lower
// triangle, m(m+1)/2 doubles (the dominant memory traffic of GaussianProcess::add).
double l_bytes_per_add(Index m) {
  return static_cast<double>(sizeof(double)) * static_cast<double>(m) * static_cast<double>(m + 1) /
         2.0;
}

// ---------------------------------------------------------------------------------------------
// Memory bandwidth (STREAM-like), so that the cache's bytes per step can be read against it.

// Sum of an array of state.range(0) MiB: one read stream (Eigen's vectorised reduction, several
// accumulators, so it is not bound by the latency of a chain of additions).
void BM_MemoryBandwidth_read(benchmark::State& state) {
  const auto bytes = static_cast<std::size_t>(state.range(0)) << 20;
  const std::vector<double> a(bytes / sizeof(double), 1.0);
  const Eigen::Map<const VectorXd> av(a.data(), static_cast<Index>(a.size()));
  for (auto _ : state) {
    double s = av.sum();
    benchmark::DoNotOptimize(s);
  }
  state.counters["GB_per_s"] = benchmark::Counter(static_cast<double>(bytes) / kGB,
                                                  benchmark::Counter::kIsIterationInvariantRate);
}

// Triad a = b + s·c over three arrays of state.range(0) MiB each. GB_per_s counts 3 arrays per
// pass (the STREAM convention); with the write-allocate read of a the traffic is 4 arrays.
void BM_MemoryBandwidth_triad(benchmark::State& state) {
  const auto bytes = static_cast<std::size_t>(state.range(0)) << 20;
  const auto n = static_cast<Index>(bytes / sizeof(double));
  std::vector<double> a(static_cast<std::size_t>(n), 0.0), b(a.size(), 1.0), c(a.size(), 2.0);
  Eigen::Map<VectorXd> av(a.data(), n);
  const Eigen::Map<const VectorXd> bv(b.data(), n), cv(c.data(), n);
  const double s = 3.0;
  for (auto _ : state) {
    av = bv + s * cv;
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
  }
  state.counters["GB_per_s"] = benchmark::Counter(3.0 * static_cast<double>(bytes) / kGB,
                                                  benchmark::Counter::kIsIterationInvariantRate);
  state.counters["GB_per_s_write_alloc"] = benchmark::Counter(
      4.0 * static_cast<double>(bytes) / kGB, benchmark::Counter::kIsIterationInvariantRate);
}

// ---------------------------------------------------------------------------------------------
// Incremental update against a full refit, at n observations.

// One gp.add(x, y) + cache.sync(gp) on a GP and cache holding n observations.
// The state must not grow without bound inside the timing loop, and there is no "remove", so:
// the working GP and cache are copies of the n-observation state built outside the loop; each
// timed iteration adds ONE new pool point (n, n+1, ..., n+9); after kBatch iterations the copies
// are restored from the originals with the timer paused (copy-assignment into same-sized Eigen
// storage: no allocation). Each reported time is therefore one real update at n..n+9
// observations, with storage already reserved, as in a loop that called reserve().
void BM_IncrementalAdd(benchmark::State& state) {
  const Index n = state.range(0);
  const Data& d = data();
  const Warm& base = warm(n);
  GaussianProcess gp = base.gp;
  PosteriorCache cache = base.cache;
  Index next = 0;
  double cache_bytes = 0.0, l_bytes = 0.0;
  for (auto _ : state) {
    if (next == kBatch) {
      state.PauseTiming();
      gp = base.gp;
      cache = base.cache;
      next = 0;
      state.ResumeTiming();
    }
    l_bytes += l_bytes_per_add(gp.size());
    gp.add(d.pool.row(n + next).transpose(), d.targets[n + next]);
    cache.sync(gp);
    cache_bytes += static_cast<double>(cache.bytes_per_update());
    ++next;
  }
  using benchmark::Counter;
  state.counters["cache_bytes"] = Counter(cache_bytes, Counter::kAvgIterations);
  state.counters["cache_GB_per_s"] = Counter(cache_bytes / kGB, Counter::kIsRate);
  state.counters["L_bytes"] = Counter(l_bytes, Counter::kAvgIterations);
  state.counters["total_GB_per_s"] = Counter((cache_bytes + l_bytes) / kGB, Counter::kIsRate);
}

// The GaussianProcess half of BM_IncrementalAdd alone (same restore scheme, no cache), to split
// the update's time between the O(n²) Cholesky row and the O(nK) cache column.
void BM_GpAddOnly(benchmark::State& state) {
  const Index n = state.range(0);
  const Data& d = data();
  const GaussianProcess& base = warm(n).gp;
  GaussianProcess gp = base;
  Index next = 0;
  double l_bytes = 0.0;
  for (auto _ : state) {
    if (next == kBatch) {
      state.PauseTiming();
      gp = base;
      next = 0;
      state.ResumeTiming();
    }
    l_bytes += l_bytes_per_add(gp.size());
    gp.add(d.pool.row(n + next).transpose(), d.targets[n + next]);
    ++next;
  }
  using benchmark::Counter;
  state.counters["L_bytes"] = Counter(l_bytes, Counter::kAvgIterations);
  state.counters["L_GB_per_s"] = Counter(l_bytes / kGB, Counter::kIsRate);
}

// What a library without incremental updates does per observation: factorise K(X_{n+1}) from
// scratch (O(n³)) and rebuild μ, σ² on the arms (O(n²K)). The GP object is reused across
// iterations, which only spares it the allocation of its factor (favours the refit slightly).
void BM_FullRefit(benchmark::State& state) {
  const Index n = state.range(0);
  const Data& d = data();
  const MatrixXd X = d.pool.topRows(n + 1);
  const VectorXd y = d.targets.head(n + 1);
  GaussianProcess gp(bench_kernel(), kNoise);
  for (auto _ : state) {
    gp.fit(X, y);
    PosteriorCache cache(gp, d.arms);
    benchmark::DoNotOptimize(cache.mean().data());
    benchmark::DoNotOptimize(cache.latent_variance().data());
  }
}

// ---------------------------------------------------------------------------------------------
// Reading the posterior at the K arms.

// μ and σ² at the K arms from scratch: K(X_n, arms), a triangular solve with n × K right-hand
// sides (O(n²K)), then the mean and variance reductions.
void BM_PredictArms(benchmark::State& state) {
  const Index n = state.range(0);
  const Data& d = data();
  const GaussianProcess& gp = warm(n).gp;
  for (auto _ : state) {
    maxinfo::gp::Prediction p = gp.predict(d.arms);
    benchmark::DoNotOptimize(p.mean.data());
    benchmark::DoNotOptimize(p.latent_variance.data());
  }
}

// The same information from the cache: one pass over μ and σ² for argmax μ + √β σ (O(K)).
void BM_CacheRead(benchmark::State& state) {
  const Index n = state.range(0);
  const PosteriorCache& cache = warm(n).cache;
  const double sqrt_beta = std::sqrt(ucb_beta(cache.num_arms(), static_cast<double>(n + 1)));
  for (auto _ : state) {
    Index best = ucb_argmax(cache.mean(), cache.latent_variance(), sqrt_beta);
    benchmark::DoNotOptimize(best);
  }
}

// ---------------------------------------------------------------------------------------------
// Memory footprint at n observations.

// Bytes the allocator has handed out and not taken back (arena + mmap'd blocks); glibc only.
double heap_in_use() {
#if defined(__GLIBC__)
  const struct mallinfo2 mi = mallinfo2();
  return static_cast<double>(mi.uordblks + mi.hblkhd);
#else
  return std::numeric_limits<double>::quiet_NaN();
#endif
}

// Heap held by a GP fitted to n points and by a cache over the K arms built on it, measured with
// mallinfo2 around their construction, next to the header's O(n²) + O(nK): 8n² bytes for L and
// 8nK for V. fit() and the cache's build size their storage exactly (capacity n); growth by add()
// doubles the capacity instead (see docs/performance.md). The time reported is fit + build.
void BM_Memory(benchmark::State& state) {
  const Index n = state.range(0);
  const Data& d = data();
  const MatrixXd X = d.pool.topRows(n);
  const VectorXd y = d.targets.head(n);
  double gp_bytes = 0.0, cache_bytes = 0.0;
  Index l_capacity = 0;
  for (auto _ : state) {
    const double before = heap_in_use();
    auto gp = std::make_unique<GaussianProcess>(bench_kernel(), kNoise);
    gp->fit(X, y);
    const double after_gp = heap_in_use();
    auto cache = std::make_unique<PosteriorCache>(*gp, d.arms);
    const double after_cache = heap_in_use();
    gp_bytes = after_gp - before;
    cache_bytes = after_cache - after_gp;
    l_capacity = gp->cholesky().outerStride();
    benchmark::DoNotOptimize(cache->mean().data());
  }
  const double nd = static_cast<double>(n), kd = static_cast<double>(kArms);
  const double l_model = 8.0 * nd * nd, v_model = 8.0 * nd * kd;
  state.counters["gp_heap_bytes"] = gp_bytes;
  state.counters["L_8n2_bytes"] = l_model;
  state.counters["cache_heap_bytes"] = cache_bytes;
  state.counters["V_8nK_bytes"] = v_model;
  state.counters["heap_over_model"] = (gp_bytes + cache_bytes) / (l_model + v_model);
  state.counters["L_capacity"] = static_cast<double>(l_capacity);
}

// ---------------------------------------------------------------------------------------------
// GP-UCB on K = 1000 arms for 1000 steps, with the cache against refitting from scratch.

struct UcbProblem {
  MatrixXd arms;
  VectorXd f;  // one draw from the GP prior at the arms
  double f_max = 0.0;
};

const UcbProblem& ucb_problem() {
  static const UcbProblem p = [] {
    UcbProblem out;
    out.arms = data().arms;
    const GaussianProcess prior(bench_kernel(), kNoise);
    core::Rng rng = core::make_rng(kSeed, {core::stream_id(core::StreamPurpose::problem), 3});
    out.f = prior.sample(out.arms, 1, rng).col(0);
    out.f_max = out.f.maxCoeff();
    return out;
  }();
  return p;
}

struct UcbRun {
  std::vector<Index> chosen;
  double regret = 0.0;       // Σ_t f_max − f(x_t)
  double cache_bytes = 0.0;  // Σ_t cache.bytes_per_update() (cache loop only)
  double l_bytes = 0.0;      // Σ_t bytes of L read by gp.add (cache loop only)
};

// steps rounds of GP-UCB; observations f(x_t) + N(0, σ_n²) from a fixed noise stream, so two
// runs that pick the same arms see the same data. With use_cache, one GP grows by add() and the
// cache is synced; otherwise a fresh GP is fitted to all data so far and predicts at the arms.
UcbRun run_gp_ucb(const UcbProblem& p, int steps, bool use_cache) {
  core::Rng noise = core::make_rng(kSeed, {core::stream_id(core::StreamPurpose::noise), 3});
  const double noise_sd = std::sqrt(kNoise);
  const Index num_arms = p.arms.rows();
  UcbRun run;
  run.chosen.reserve(static_cast<std::size_t>(steps));
  MatrixXd X(steps, kDim);
  VectorXd y(steps);
  GaussianProcess gp(bench_kernel(), kNoise);
  gp.reserve(steps);
  PosteriorCache cache(gp, p.arms);
  cache.reserve(steps);
  for (int t = 1; t <= steps; ++t) {
    const double sqrt_beta = std::sqrt(ucb_beta(num_arms, static_cast<double>(t)));
    Index arm = 0;
    if (use_cache) {
      arm = ucb_argmax(cache.mean(), cache.latent_variance(), sqrt_beta);
    } else {
      GaussianProcess fresh(bench_kernel(), kNoise);
      fresh.fit(X.topRows(t - 1), y.head(t - 1));
      const maxinfo::gp::Prediction pred = fresh.predict(p.arms);
      arm = ucb_argmax(pred.mean, pred.latent_variance, sqrt_beta);
    }
    const double obs = p.f[arm] + noise_sd * core::standard_normal(noise);
    run.chosen.push_back(arm);
    run.regret += p.f_max - p.f[arm];
    X.row(t - 1) = p.arms.row(arm);
    y[t - 1] = obs;
    if (use_cache) {
      run.l_bytes += l_bytes_per_add(gp.size());
      gp.add(p.arms.row(arm).transpose(), obs);
      cache.sync(gp);
      run.cache_bytes += static_cast<double>(cache.bytes_per_update());
    }
  }
  return run;
}

// Both loops must pick the same arms: checked once, untimed, over the first kCheckSteps steps.
void check_loops_agree(const UcbProblem& p) {
  static const bool checked = [&p] {
    const UcbRun a = run_gp_ucb(p, kCheckSteps, true);
    const UcbRun b = run_gp_ucb(p, kCheckSteps, false);
    for (int t = 0; t < kCheckSteps; ++t) {
      const auto i = static_cast<std::size_t>(t);
      if (a.chosen[i] != b.chosen[i]) {
        std::fprintf(stderr,
                     "bench_gp: GP-UCB with the cache picked arm %ld at step %d but the refitting "
                     "loop picked arm %ld; the two loops must agree\n",
                     static_cast<long>(a.chosen[i]), t + 1, static_cast<long>(b.chosen[i]));
        std::abort();
      }
    }
    return true;
  }();
  (void)checked;
}

// The cache loop's choices, kept so that the refit loop can report how far the two agree.
std::vector<Index>& cache_loop_choices() {
  static std::vector<Index> chosen;
  return chosen;
}

void BM_GpUcbLoop(benchmark::State& state, bool use_cache) {
  const UcbProblem& p = ucb_problem();
  check_loops_agree(p);
  UcbRun run;
  for (auto _ : state) {
    run = run_gp_ucb(p, kLoopSteps, use_cache);
    benchmark::DoNotOptimize(run.regret);
  }
  using benchmark::Counter;
  state.counters["cumulative_regret"] = run.regret;
  state.counters["distinct_arms"] =
      static_cast<double>(std::set<Index>(run.chosen.begin(), run.chosen.end()).size());
  if (use_cache) {
    cache_loop_choices() = run.chosen;
    state.counters["cache_bytes_per_step"] = run.cache_bytes / kLoopSteps;
    state.counters["L_bytes_per_step"] = run.l_bytes / kLoopSteps;
    // Rates over the whole loop (iterations is 1): bytes streamed / loop time.
    state.counters["cache_GB_per_s"] = Counter(run.cache_bytes / kGB, Counter::kIsRate);
    state.counters["total_GB_per_s"] =
        Counter((run.cache_bytes + run.l_bytes) / kGB, Counter::kIsRate);
  } else if (!cache_loop_choices().empty()) {
    // Steps, from the first, on which the refit loop picked what the cache loop picked.
    const std::vector<Index>& c = cache_loop_choices();
    std::size_t same = 0;
    while (same < c.size() && same < run.chosen.size() && c[same] == run.chosen[same]) ++same;
    state.counters["steps_same_as_cache"] = static_cast<double>(same);
  }
}

}  // namespace

BENCHMARK(BM_MemoryBandwidth_read)
    ->Name("BM_MemoryBandwidth/read")
    ->ArgName("MiB")
    ->Arg(8)
    ->Arg(256)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MemoryBandwidth_triad)
    ->Name("BM_MemoryBandwidth/triad")
    ->ArgName("MiB")
    ->Arg(256)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IncrementalAdd)->Arg(100)->Arg(1000)->Arg(4000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GpAddOnly)->Arg(100)->Arg(1000)->Arg(4000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FullRefit)->Arg(100)->Arg(1000)->Arg(4000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PredictArms)->Arg(100)->Arg(1000)->Arg(4000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CacheRead)->Arg(100)->Arg(1000)->Arg(4000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Memory)->Arg(1000)->Arg(4000)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GpUcbLoop, cache, true)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GpUcbLoop, refit, false)->Iterations(1)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("eigen_simd", Eigen::SimdInstructionSetsInUse());
  benchmark::AddCustomContext("eigen_threads", std::to_string(Eigen::nbThreads()));
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
