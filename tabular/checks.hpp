// The six checks of Theorem 3.1 (docs/theory.md §4) as measurements on a given MDP: each returns
// the measured number and its bound, so tests can also show that a broken operator fails them.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "maxinfo/core/rng.hpp"
#include "maxinfo/tabular/soft_bellman.hpp"

namespace maxinfo::tabular {

/// An operator on Q tables (T*, T^π, or a deliberately broken variant in tests).
using QOperator = std::function<QTable(const QTable&)>;

/// The largest ratio ‖T Q1 − T Q2‖∞ / ‖Q1 − Q2‖∞ and the largest (T Q1 − T Q2)+ for Q2 ≥ Q1.
struct ContractionMeasurement {
  /// max ‖T Q1 − T Q2‖∞ / ‖Q1 − Q2‖∞ over the pairs (≤ γ for a γ-contraction).
  double modulus = 0.0;
  /// max (T Q1 − T Q3)+ over pairs with Q3 ≥ Q1 (0 for a monotone operator).
  double monotonicity_violation = 0.0;
};

/// Measures the operator on `pairs` random pairs with entries uniform in ±scale (every third
/// pair differs by a constant shift, the direction in which soft operators are tightest).
/// pairs < 1 throws UsageError.
ContractionMeasurement measure_contraction(const QOperator& op, Index num_states, Index num_actions,
                                           int pairs, double scale, core::Rng& rng);

/// max_k max_{s,a} (Q_k − Q_{k+1})+: how far a sequence of Q^{π_k} is from monotone improvement.
double improvement_violation(const std::vector<QTable>& q_sequence);

/// The geometric rate (e_last / e_first)^{1/(last − first)} of errors e_k above `floor`,
/// and the largest single-step ratio e_{k+1} / e_k among them.
struct RateFit {
  /// (e_last / e_first)^{1/(last − first)}; 0 with fewer than two points.
  double fitted_rate = 0.0;
  /// max e_{k+1} / e_k over the fitted points; 0 with fewer than two.
  double worst_ratio = 0.0;
  /// The number of errors fitted (the first unbroken run above floor).
  std::int64_t points = 0;
};
/// Fits the first unbroken run of errors above floor, from the first error above it.
RateFit fit_geometric_rate(const std::vector<double>& errors, double floor);

/// A posterior-mean model of `mdp` after `samples_per_pair` seeded draws of each (s, a), with a
/// Dirichlet(prior) over all S successors (rewards known), and its Dirichlet information gains.
struct SampledPosterior {
  /// The posterior-mean MDP: P̂(s'|s, a) = (n_s' + prior) / (n + prior·S); true r and ρ0.
  SparseMdp mean_model;
  /// The Dirichlet information gain of each pair's posterior (S×A).
  QTable information_gain;
};
/// samples_per_pair < 0 or S²A > 5e7 (dense posterior) throws UsageError.
SampledPosterior sampled_posterior(const SparseMdp& mdp, std::int64_t samples_per_pair,
                                   double prior, std::uint64_t seed);

/// max_s ½ Σ_a |π1(a|s) − π2(a|s)|.
double policy_tv_distance(const Policy& p1, const Policy& p2);

/// One row of the check table.
struct CheckRow {
  std::string check;     // "1 contraction T*", ...
  std::string quantity;  // what was measured
  /// The measured number.
  double measured = 0.0;
  double bound = 0.0;  // measured must be ≤ bound (or ≥ for rows marked lower)
  /// Whether measured ≤ bound (the α → 0 row also needs its gaps to decrease).
  bool pass = false;
  /// Extra context, e.g. the sweeps taken (may be empty).
  std::string note;
};

/// Settings of run_theory_checks.
struct CheckOptions {
  /// α (> 0) and β of the soft operators checked.
  SoftParams params{0.1, 0.5};
  std::int64_t bonus_samples = 10;  // I(s,a) = the Dirichlet gain after this many draws per (s,a)
  double prior = 1.0;               // Dirichlet prior of that posterior
  int pairs = 50;                   // random Q pairs for check 1
  /// Seeds the bonus draws, the random Q pairs and the random policy.
  std::uint64_t seed = 0;
};

/// The most value-iteration steps the convergence trace takes (γ near 1 would take more).
inline constexpr std::int64_t kMaxTraceIterations = 10'000'000;

/// Everything `maxinfo tabular check` reports, plus ‖Q_k − Q*‖∞ of soft value iteration.
struct CheckReport {
  /// One row per measurement, checks 1 to 6 in order.
  std::vector<CheckRow> rows;
  std::vector<double> vi_errors;   // ‖Q_k − Q*‖∞, k = 0, 1, ...
  std::int64_t vi_iterations = 0;  // to vi_tolerance, at most kMaxTraceIterations
  double vi_tolerance = 1e-10;     // max(1e-10, 64 ulps of vmax, 2·ref_err), docs/theory.md §4.3
  /// Whether every row passed.
  bool all_pass = false;
};
/// Runs the six checks; an invalid MDP, α ≤ 0 or bad options throw UsageError.
CheckReport run_theory_checks(const SparseMdp& mdp, const CheckOptions& options);

}  // namespace maxinfo::tabular
