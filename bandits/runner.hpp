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
#include "maxinfo/core/option_schema.hpp"

namespace maxinfo::bandits {

/// A whole bandit experiment, validated from the config.
struct BanditSettings {
  /// The master seed every problem draw, noise sequence and policy stream derives from.
  std::uint64_t seed = 0;
  /// T, the steps per run, in [1, 10⁶].
  std::int64_t horizon = 2000;
  /// Independent problem draws, in [1, 10⁵]; every policy sees the same draws and noise.
  std::int64_t replicates = 20;
  /// The problem and its arms.
  ProblemSettings problem;
  /// The learner's model.
  ModelSettings model;
  /// The policies to run, each giving one trace per replicate.
  std::vector<PolicySpec> policies;
  std::int64_t continuous_candidates = 1000;  // continuous mode: Boltzmann candidate points
  int continuous_evaluations = 300;           // continuous mode: DIRECT-L budget per step
};

/// The experiment's own keys (experiment, seed, horizon, replicates, continuous.*), declared
/// once; parse_bandit_settings reads them through it.
const core::OptionSchema<BanditSettings>& bandit_options();
/// Every config key of `maxinfo bandit` but the policies' parameters (`policy.NAME.PARAM`: the
/// policies' own tables), dotted from the root, in the order of bandit_defaults.
std::vector<core::OptionDoc> bandit_config_keys();
/// Every key `maxinfo bandit` accepts, with its default (the built-in experiment).
YAML::Node bandit_defaults();
/// Reads and validates a resolved config; errors name the key, the value and what is allowed.
BanditSettings parse_bandit_settings(const core::Config& cfg);

/// One policy on one replicate: what it played and what that cost, step by step (t = 1..T).
struct RunTrace {
  std::vector<std::int64_t> arm;  // -1 in continuous mode
  std::vector<double> point;      // continuous mode: the played x, T × d row-major
  /// Per step: y_t, the regret f* − f(x_t), and the simple regret f* − f(recommended arm).
  std::vector<double> observation, regret, simple_regret;
  /// Per step: 1 if the policy's step was exploratory, else 0.
  std::vector<std::uint8_t> explored;
  std::vector<double> epsilon, tau, lambda;  // NaN where the policy has none
  double seconds = 0.0;                      // wall time of the policy's select + observe
  /// f*, the instance's best value.
  double best_value = 0.0;
};

/// Traces of every policy and replicate: traces[p][r].
struct BanditResults {
  /// The policies' labels, in settings order.
  std::vector<std::string> labels;
  /// traces[p][r]: policy p on replicate r.
  std::vector<std::vector<RunTrace>> traces;
  /// T, the steps per run.
  std::int64_t horizon = 0;
  /// The problem's dimension d.
  int dim = 0;
  /// Whether the arms were the whole unit cube.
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
  /// The policy's label.
  std::string label;
  /// Final cumulative regret R_T: mean, standard error and 95% t interval over replicates.
  double final_regret_mean = 0, final_regret_se = 0, final_regret_lower = 0, final_regret_upper = 0;
  /// Final simple regret: mean and standard error over replicates.
  double simple_regret_mean = 0, simple_regret_se = 0;
  /// The fitted exponent b and its bootstrap interval; NaN if T < 20 or the fit fails.
  double exponent = 0, exponent_lower = 0, exponent_upper = 0;  // R_t ≈ a·t^b on [T/10, T]
  /// The mean fraction of exploratory steps.
  double explored_fraction = 0;
  /// Wall time of select + observe per step, in µs, averaged over replicates.
  double microseconds_per_step = 0;
  /// The number of replicates summarised.
  std::size_t replicates = 0;
};

/// The per-policy summary; the exponent's interval is a bootstrap over replicates (seeded).
std::vector<PolicySummary> summarize(const BanditResults& results, std::uint64_t seed);

/// Mean and standard error over replicates of one per-step series of a policy.
struct MeanCurve {
  /// Per step: the mean and the standard error over replicates.
  std::vector<double> mean, se;
};
/// series(trace) picks the vector to average: e.g. the cumulative regret or the simple regret.
/// Every series must have the same length (unchecked); no traces give an empty curve.
MeanCurve mean_curve(const std::vector<RunTrace>& traces,
                     const std::function<std::vector<double>(const RunTrace&)>& series);
/// R_t = Σ_{s ≤ t} r_s of one trace.
std::vector<double> cumulative_regret(const RunTrace& trace);

}  // namespace maxinfo::bandits
