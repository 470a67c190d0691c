// The bandit experiment runner: replicates × policies in parallel with deterministic streams and
// common random numbers, and the regret statistics reported for each policy.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "maxinfo/bandits/belief.hpp"
#include "maxinfo/bandits/policy.hpp"
#include "maxinfo/bandits/problem.hpp"
#include "maxinfo/core/config.hpp"

namespace maxinfo::bandits {

/// A whole bandit experiment, validated from the config.
struct BanditSettings {
  std::uint64_t seed = 0;
  std::int64_t horizon = 2000;
  std::int64_t replicates = 20;
  ProblemSettings problem;
  ModelSettings model;
  std::vector<PolicySpec> policies;
  std::int64_t continuous_candidates = 1000;  // continuous mode: Boltzmann candidate points
  int continuous_evaluations = 300;           // continuous mode: DIRECT-L budget per step
};

/// Every key `maxinfo bandit` accepts, with its default (the built-in experiment).
YAML::Node bandit_defaults();
/// Reads and validates a resolved config; errors name the key, the value and what is allowed.
BanditSettings parse_bandit_settings(const core::Config& cfg);

/// One policy on one replicate: what it played and what that cost, step by step (t = 1..T).
struct RunTrace {
  std::vector<std::int64_t> arm;  // -1 in continuous mode
  std::vector<double> point;      // continuous mode: the played x, T × d row-major
  std::vector<double> observation, regret, simple_regret;
  std::vector<std::uint8_t> explored;
  std::vector<double> epsilon, tau, lambda;  // NaN where the policy has none
  double seconds = 0.0;                      // wall time of the policy's select + observe
  double best_value = 0.0;
};

/// Traces of every policy and replicate: traces[p][r].
struct BanditResults {
  std::vector<std::string> labels;
  std::vector<std::vector<RunTrace>> traces;
  std::int64_t horizon = 0;
  int dim = 0;
  bool continuous = false;
};

/// Runs every (policy, replicate) pair on up to `threads` threads (0 = all); the results do not
/// depend on the thread count. on_done(done, total) is called after each pair (from workers).
BanditResults run_bandit(const BanditSettings& settings, std::size_t threads,
                         const std::function<void(std::size_t, std::size_t)>& on_done = {});

/// A stable 64-bit id of a policy label (FNV-1a), so a policy's streams do not depend on which
/// other policies run beside it or in which order.
std::uint64_t label_id(const std::string& label);

/// Runs one policy on one replicate (the unit run_bandit parallelises; for tests and benchmarks).
RunTrace run_policy(const BanditSettings& settings, const PolicySpec& spec,
                    const BanditInstance& instance, std::int64_t replicate);

/// A policy's summary over replicates.
struct PolicySummary {
  std::string label;
  double final_regret_mean = 0, final_regret_se = 0, final_regret_lower = 0, final_regret_upper = 0;
  double simple_regret_mean = 0, simple_regret_se = 0;
  double exponent = 0, exponent_lower = 0, exponent_upper = 0;  // R_t ≈ a·t^b on [T/10, T]
  double explored_fraction = 0;
  double microseconds_per_step = 0;
  std::size_t replicates = 0;
};

/// The per-policy summary; the exponent's interval is a bootstrap over replicates (seeded).
std::vector<PolicySummary> summarize(const BanditResults& results, std::uint64_t seed);

/// Mean and standard error over replicates of one per-step series of a policy.
struct MeanCurve {
  std::vector<double> mean, se;
};
/// series(trace) picks the vector to average: e.g. the cumulative regret or the simple regret.
MeanCurve mean_curve(const std::vector<RunTrace>& traces,
                     const std::function<std::vector<double>(const RunTrace&)>& series);
/// R_t = Σ_{s ≤ t} r_s of one trace.
std::vector<double> cumulative_regret(const RunTrace& trace);

}  // namespace maxinfo::bandits
