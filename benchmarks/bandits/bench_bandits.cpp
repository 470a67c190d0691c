// Google Benchmark program for bandits/: the per-step cost of every kernel policy
// at K = 1000 arms as the number of observations n grows, for both GP representations (arm
// space, O(K²) per step; data, O(nK + n²) per step), and the per-step cost of the
// independent-arm policies at K = 9 and K = 100.
//
// Everything is built through the public API: a config from bandit_defaults() with --set style
// overrides, parse_bandit_settings, draw_instance, make_belief, make_policy; a step is what
// run_policy does per step: select, instance.observe, observe. Results: docs/performance.md.
#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "maxinfo/bandits/belief.hpp"
#include "maxinfo/bandits/policy.hpp"
#include "maxinfo/bandits/problem.hpp"
#include "maxinfo/bandits/runner.hpp"
#include "maxinfo/core/config.hpp"
#include "maxinfo/core/rng.hpp"

namespace {

namespace bandits = maxinfo::bandits;
namespace core = maxinfo::core;
using Eigen::Index;

constexpr std::uint64_t kSeed = 20260601;

// ---------------------------------------------------------------------------------------------
// Kernel problems: gp-sample, RBF ℓ = 0.2, d = 2, σ_n = 0.1, K = 1000 random arms; the model is
// the generating kernel (the theory's setting), so no refits.

constexpr std::int64_t kKernelArms = 1000;
constexpr std::int64_t kMaxObservations = 2000;
// Timed steps per kernel benchmark: from n observations to n + kKernelSteps, so the figure is
// the mean cost per step at n … n + 19 (1% of n at n = 2000).
constexpr int kKernelSteps = 20;
constexpr std::int64_t kKernelHorizon = kMaxObservations + kKernelSteps;
const std::vector<std::int64_t> kObservations = {0, 250, 500, 1000, 1500, 2000};
const std::vector<std::string> kRepresentations = {"arms", "data"};
const std::vector<std::string> kKernelPolicies = {"greedy",    "eps-greedy",        "eps-maxinfo",
                                                  "boltzmann", "boltzmann-maxinfo", "gp-ucb",
                                                  "gp-ts",     "max-variance"};

// Independent arms.
constexpr std::int64_t kIndependentHorizon = 10000;  // steps per timed run
const std::vector<std::string> kIndependentProblems = {"bernoulli-arms", "gaussian-arms"};
const std::vector<std::int64_t> kIndependentArms = {9, 100};
const std::vector<std::string> kIndependentPolicies = {
    "ucb1",       "kl-ucb",      "ts",        "boltzmann-gumbel",
    "eps-greedy", "eps-maxinfo", "boltzmann", "boltzmann-maxinfo",
    "greedy"};

std::string yaml_list(const std::vector<std::string>& names) {
  std::string s = "[";
  for (const std::string& n : names) s += (s.size() > 1 ? ", " : "") + n;
  return s + "]";
}

bandits::BanditSettings settings_from(const std::vector<std::string>& sets) {
  core::Config cfg(bandits::bandit_defaults());
  for (const std::string& s : sets) cfg.set(s);
  return bandits::parse_bandit_settings(cfg);
}

const bandits::PolicySpec& find_spec(const bandits::BanditSettings& s, const std::string& name) {
  for (const bandits::PolicySpec& p : s.policies)
    if (p.name == name) return p;
  throw std::runtime_error("bench_bandits: no policy spec '" + name + "'");
}

// A copy of a belief (the snapshots below are copied for every benchmark, so that each starts
// from the same state).
std::unique_ptr<bandits::ArmBelief> clone(const bandits::ArmBelief& b) {
  if (const auto* a = dynamic_cast<const bandits::ArmSpaceGpBelief*>(&b))
    return std::make_unique<bandits::ArmSpaceGpBelief>(*a);
  if (const auto* g = dynamic_cast<const bandits::GpBelief*>(&b))
    return std::make_unique<bandits::GpBelief>(*g);
  throw std::runtime_error("bench_bandits: unexpected belief type");
}

// One representation's problem draw and its beliefs after n = 0, 250, … observations of
// uniformly random arms (y from the instance's common noise at t = 1..n). The per-step cost of
// either representation depends on n and K, not on which arms were played.
struct KernelSetup {
  bandits::BanditSettings settings;
  bandits::BanditInstance instance;
  std::map<std::int64_t, std::unique_ptr<bandits::ArmBelief>> snapshots;
};

const KernelSetup& kernel_setup(const std::string& representation) {
  static std::map<std::string, std::unique_ptr<KernelSetup>> built;
  auto& slot = built[representation];
  if (slot) return *slot;
  auto s = std::make_unique<KernelSetup>();
  s->settings = settings_from(
      {"seed=" + std::to_string(kSeed), "problem.name=gp-sample", "problem.dim=2",
       "problem.kernel=rbf", "problem.lengthscale=0.2", "problem.noise_sd=0.1", "arms.type=random",
       "arms.count=" + std::to_string(kKernelArms), "model.representation=" + representation,
       "horizon=" + std::to_string(kKernelHorizon), "replicates=1",
       "policies=" + yaml_list(kKernelPolicies)});
  s->instance = bandits::draw_instance(s->settings.problem, kSeed, 0, kKernelHorizon);
  std::unique_ptr<bandits::ArmBelief> belief =
      bandits::make_belief(s->instance, s->settings.model, kSeed, kKernelHorizon);
  const bool arm_space = dynamic_cast<bandits::ArmSpaceGpBelief*>(belief.get()) != nullptr;
  if (arm_space != (representation == "arms")) {
    throw std::runtime_error("bench_bandits: model.representation=" + representation +
                             " built the other belief type");
  }
  core::Rng rng = core::make_rng(kSeed, {core::stream_id(core::StreamPurpose::eval), 1});
  std::int64_t t = 0;
  for (std::int64_t n : kObservations) {
    for (; t < n; ++t) {
      const auto arm = static_cast<Index>(core::uniform_index(rng, kKernelArms));
      belief->observe(arm, s->instance.observe(arm, t + 1));
    }
    s->snapshots[n] = clone(*belief);
  }
  slot = std::move(s);
  return *slot;
}

// kKernelSteps steps (select + instance.observe + observe) of one policy from a belief holding
// n = state.range(0) observations; one iteration is one step, so the time is per step.
void BM_KernelStep(benchmark::State& state, const std::string& representation,
                   const std::string& name) {
  const KernelSetup& s = kernel_setup(representation);
  const std::int64_t n = state.range(0);
  std::unique_ptr<bandits::Policy> policy =
      bandits::make_policy(find_spec(s.settings, name), s.instance);
  bandits::ArmDomain domain(clone(*s.snapshots.at(n)));
  core::Rng rng = core::make_rng(
      kSeed, {core::stream_id(core::StreamPurpose::policy), static_cast<std::uint64_t>(n)});
  std::int64_t t = n + 1;
  // Untimed warm-up select (not observed): gp-ts builds its one-off K × K prior factor here
  // (BM_GpTsFirstSample times that), and the belief is brought into cache.
  benchmark::DoNotOptimize(policy->select(domain, t, kKernelHorizon, rng));
  double total = 0.0;
  for (auto _ : state) {
    const Index arm = policy->select(domain, t, kKernelHorizon, rng);
    const double y = s.instance.observe(arm, t);
    domain.observe(arm, y);
    total += y;
    ++t;
  }
  benchmark::DoNotOptimize(total);
  if (domain.belief().observations() != n + static_cast<std::int64_t>(state.iterations())) {
    state.SkipWithError("the belief did not fold in one observation per step");
  }
  state.counters["n"] = static_cast<double>(n);
}

// gp-ts's first sample on a fresh belief: the O(K³) Cholesky factor of K(X, X) that every later
// draw reuses (once per run, or per hyperparameter refit).
void BM_GpTsFirstSample(benchmark::State& state, const std::string& representation) {
  const KernelSetup& s = kernel_setup(representation);
  core::Rng rng = core::make_rng(kSeed, {core::stream_id(core::StreamPurpose::policy), 99});
  for (auto _ : state) {
    state.PauseTiming();
    std::unique_ptr<bandits::Policy> policy =
        bandits::make_policy(find_spec(s.settings, "gp-ts"), s.instance);
    auto domain = std::make_unique<bandits::ArmDomain>(clone(*s.snapshots.at(0)));
    state.ResumeTiming();
    benchmark::DoNotOptimize(policy->select(*domain, 1, kKernelHorizon, rng));
    state.PauseTiming();
    policy.reset();
    domain.reset();
    state.ResumeTiming();
  }
}

// ---------------------------------------------------------------------------------------------
// Independent arms: means drawn uniformly in [0, 1], σ_n = 0.1 (gaussian-arms), T = 10 000.

struct IndependentSetup {
  bandits::BanditSettings settings;
  bandits::BanditInstance instance;
};

const IndependentSetup& independent_setup(const std::string& problem, std::int64_t arms) {
  static std::map<std::pair<std::string, std::int64_t>, std::unique_ptr<IndependentSetup>> built;
  auto& slot = built[{problem, arms}];
  if (slot) return *slot;
  auto s = std::make_unique<IndependentSetup>();
  s->settings = settings_from({"seed=" + std::to_string(kSeed), "problem.name=" + problem,
                               "problem.noise_sd=0.1", "arms.count=" + std::to_string(arms),
                               "horizon=" + std::to_string(kIndependentHorizon), "replicates=1",
                               "policies=" + yaml_list(kIndependentPolicies)});
  s->instance = bandits::draw_instance(s->settings.problem, kSeed, 0, kIndependentHorizon);
  slot = std::move(s);
  return *slot;
}

void set_step_counters(benchmark::State& state, std::int64_t steps_per_iteration) {
  using benchmark::Counter;
  const double steps = static_cast<double>(steps_per_iteration);
  state.SetItemsProcessed(state.iterations() * steps_per_iteration);
  // (steps · iterations / CPU seconds)⁻¹: CPU seconds per step, printed with an SI prefix.
  state.counters["per_step"] =
      Counter(steps, Counter::kIsIterationInvariantRate | Counter::kInvert);
}

// A policy-step: select + instance.observe + observe, over a whole run of T steps from a fresh
// belief (built with the timer paused), so the round-robin start of the index policies counts.
void BM_IndependentStep(benchmark::State& state, const std::string& problem, std::int64_t arms,
                        const std::string& name) {
  const IndependentSetup& s = independent_setup(problem, arms);
  const bandits::PolicySpec& spec = find_spec(s.settings, name);
  core::Rng rng = core::make_rng(kSeed, {core::stream_id(core::StreamPurpose::policy), 1});
  double total = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    std::unique_ptr<bandits::Policy> policy = bandits::make_policy(spec, s.instance);
    auto domain = std::make_unique<bandits::ArmDomain>(
        bandits::make_belief(s.instance, s.settings.model, kSeed, kIndependentHorizon));
    state.ResumeTiming();
    for (std::int64_t t = 1; t <= kIndependentHorizon; ++t) {
      const Index arm = policy->select(*domain, t, kIndependentHorizon, rng);
      const double y = s.instance.observe(arm, t);
      domain->observe(arm, y);
      total += y;
    }
    state.PauseTiming();
    policy.reset();
    domain.reset();
    state.ResumeTiming();
  }
  benchmark::DoNotOptimize(total);
  set_step_counters(state, kIndependentHorizon);
}

// The runner's unit, run_policy: the policy-step plus the trace (regret, simple regret via
// recommend(), ε/τ/λ) and the belief's construction. Its per-step time is what summary.csv
// reports as time per step.
void BM_RunPolicy(benchmark::State& state, const std::string& problem, std::int64_t arms,
                  const std::string& name) {
  const IndependentSetup& s = independent_setup(problem, arms);
  const bandits::PolicySpec& spec = find_spec(s.settings, name);
  double total = 0.0;
  for (auto _ : state) {
    const bandits::RunTrace trace = bandits::run_policy(s.settings, spec, s.instance, 0);
    total += trace.regret.back();
  }
  benchmark::DoNotOptimize(total);
  set_step_counters(state, kIndependentHorizon);
}

void register_benchmarks() {
  for (const std::string& rep : kRepresentations) {
    for (const std::string& name : kKernelPolicies) {
      auto* b = benchmark::RegisterBenchmark(("BM_KernelStep/" + rep + "/" + name).c_str(),
                                             BM_KernelStep, rep, name);
      b->ArgName("n")->Iterations(kKernelSteps)->Unit(benchmark::kMicrosecond);
      for (std::int64_t n : kObservations) b->Arg(n);
    }
    benchmark::RegisterBenchmark(("BM_GpTsFirstSample/" + rep).c_str(), BM_GpTsFirstSample, rep)
        ->Iterations(3)
        ->Unit(benchmark::kMillisecond);
  }
  for (const std::string& problem : kIndependentProblems) {
    for (std::int64_t k : kIndependentArms) {
      const std::string suffix = problem + "/K:" + std::to_string(k) + "/";
      for (const std::string& name : kIndependentPolicies) {
        benchmark::RegisterBenchmark(("BM_IndependentStep/" + suffix + name).c_str(),
                                     BM_IndependentStep, problem, k, name)
            ->MinTime(0.2)
            ->Unit(benchmark::kMicrosecond);
      }
    }
  }
  for (const std::string& problem : kIndependentProblems) {
    for (std::int64_t k : kIndependentArms) {
      const std::string suffix = problem + "/K:" + std::to_string(k) + "/";
      for (const std::string& name : kIndependentPolicies) {
        benchmark::RegisterBenchmark(("BM_RunPolicy/" + suffix + name).c_str(), BM_RunPolicy,
                                     problem, k, name)
            ->MinTime(0.2)
            ->Unit(benchmark::kMicrosecond);
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  register_benchmarks();
  benchmark::AddCustomContext("eigen_simd", Eigen::SimdInstructionSetsInUse());
  benchmark::AddCustomContext("eigen_threads", std::to_string(Eigen::nbThreads()));
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
