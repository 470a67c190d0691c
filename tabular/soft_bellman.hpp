// Soft Bellman operators with an entropy temperature α and an information weight β on a bonus
// I(s, a) ≥ 0 (docs/theory.md §4; MaxInfoRL, Sukhija et al. 2025, Theorem 3.1), and their solvers.
#pragma once

#include <functional>

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "maxinfo/tabular/mdp.hpp"

namespace maxinfo::tabular {

/// α ≥ 0 is the entropy temperature (α = 0: the hard max / greedy limit); β ≥ 0 weighs I(s, a).
struct SoftParams {
  /// The entropy temperature α ≥ 0 (0 = hard max).
  double alpha = 1.0;
  /// The information weight β ≥ 0 on I(s, a).
  double beta = 0.0;
};

/// The terms of the bound on the soft values, |Q*| ≤ (max|r| + β max I + α log A)/(1 − γ).
struct SoftValueBound {
  double max_reward = 0.0;    // max |r(s, a)|
  double bonus_term = 0.0;    // β · max I
  double entropy_term = 0.0;  // α · log A
  double bound = 0.0;         // (max_reward + bonus_term + entropy_term) / (1 − γ)
};

/// The largest value bound the operators take: their intermediates reach four times it (x = Q + βI
/// up to twice the bound, and differences of two such x), which must stay a finite double.
inline constexpr double kMaxSoftValueBound = 4.4e307;

/// The bound for (mdp, params) and a bonus whose largest entry is max_bonus (0 without one).
SoftValueBound soft_value_bound(const SparseMdp& mdp, double max_bonus, SoftParams params);

/// "" when soft_value_bound is at most kMaxSoftValueBound, else why the soft values would
/// overflow a double: the bound, each term and γ (the caller names the input it came from).
std::string soft_value_overflow(const SparseMdp& mdp, double max_bonus, SoftParams params);

/// Throws UsageError unless α and β are finite and ≥ 0, the bonus is empty (I ≡ 0) or S×A with
/// finite entries ≥ 0, and the soft values fit a double (soft_value_overflow is "").
void validate_soft(const SparseMdp& mdp, const QTable& bonus, SoftParams params);

/// V(s) = α log Σ_a exp((Q(s,a) + β I(s,a)) / α), by a max-shifted log-sum-exp (max at α = 0).
Eigen::VectorXd soft_state_value(const QTable& q, const QTable& bonus, SoftParams params);

/// Buffers reused by soft_state_value_into, so repeated sweeps allocate nothing.
struct SoftValueScratch {
  /// Work arrays, resized on use; their contents between calls are meaningless.
  Eigen::ArrayXd exponents, sums;
};

/// soft_state_value written into v (resized to S), reusing the scratch buffers.
void soft_state_value_into(const QTable& q, const QTable& bonus, SoftParams params,
                           Eigen::VectorXd& v, SoftValueScratch& scratch);

/// Soft policy improvement: π(a|s) ∝ exp((Q(s,a) + β I(s,a)) / α); at α = 0 uniform over argmax.
Policy soft_improvement(const QTable& q, const QTable& bonus, SoftParams params);

/// V^π(s) = Σ_a π(a|s) [Q(s,a) − α log π(a|s) + β I(s,a)], with 0 log 0 = 0.
Eigen::VectorXd policy_state_value(const QTable& q, const Policy& policy, const QTable& bonus,
                                   SoftParams params);

/// (B V)(s, a) = r(s, a) + γ Σ_{s'} P(s'|s, a) V(s').
QTable bellman_backup(const SparseMdp& mdp, const Eigen::VectorXd& v);

/// Writes B V into out (resized to S×A) without allocating when out already has the shape.
void bellman_backup_into(const SparseMdp& mdp, const Eigen::VectorXd& v, QTable& out);

/// T* Q = B soft_state_value(Q): the soft optimality operator.
QTable apply_soft_optimality(const SparseMdp& mdp, const QTable& q, const QTable& bonus,
                             SoftParams params);

/// T^π Q = B policy_state_value(Q, π): the soft policy evaluation operator.
QTable apply_soft_evaluation(const SparseMdp& mdp, const QTable& q, const Policy& policy,
                             const QTable& bonus, SoftParams params);

/// ‖x − y‖∞ over every entry (shapes must match).
double sup_distance(const QTable& x, const QTable& y);

/// Stopping rule and limits of the iterative solvers.
struct IterationOptions {
  double tolerance = 1e-10;  // stop once the bound ‖Q_k − Q*‖∞ ≤ γ/(1−γ)·‖Q_k − Q_{k−1}‖∞ is below
  /// The most sweeps (>= 1, else UsageError); stopping there leaves converged false.
  std::int64_t max_iterations = 1'000'000;
  bool keep_history = false;  // keep every iterate Q_k (checks and plots; memory S·A per step)
  /// Polled before every sweep when set; true stops the solver with Interrupted (Ctrl-C).
  std::function<bool()> should_stop;
};

/// An iterative solver's answer: the last iterate, the steps ‖Q_k − Q_{k−1}‖∞ and optionally Q_k.
struct IterationResult {
  /// The last iterate Q_k (S×A).
  QTable q;
  /// The sweeps done, k.
  std::int64_t iterations = 0;
  /// Whether the stopping bound reached tolerance within max_iterations.
  bool converged = false;
  /// ‖Q_j − Q_{j−1}‖∞ for j = 1..k.
  std::vector<double> steps;
  std::vector<QTable> history;  // Q_0, Q_1, ... when keep_history
};

/// Soft value iteration Q_{k+1} = T* Q_k from `initial` (empty = zeros).
/// UsageError on bad α, β or bonus, tolerance ≤ 0, max_iterations < 1 or an initial not S×A.
IterationResult soft_value_iteration(const SparseMdp& mdp, const QTable& bonus, SoftParams params,
                                     const IterationOptions& options = {},
                                     const QTable& initial = QTable());

/// Iterative soft policy evaluation Q_{k+1} = T^π Q_k from zeros.
/// UsageError on bad α, β, bonus or policy, tolerance ≤ 0 or max_iterations < 1.
IterationResult soft_policy_evaluation_iterative(const SparseMdp& mdp, const Policy& policy,
                                                 const QTable& bonus, SoftParams params,
                                                 const IterationOptions& options = {});

/// Exact soft policy evaluation: solves (I − γ P_π) V = c_π by sparse LU, then Q = B V.
/// UsageError on bad α, β, bonus or policy; Error if the sparse LU or the solve fails.
QTable soft_policy_evaluation_exact(const SparseMdp& mdp, const Policy& policy, const QTable& bonus,
                                    SoftParams params);

/// Soft policy iteration's trace: Q^{π_k} for k = 0, 1, ... and the final policy.
struct PolicyIterationResult {
  /// Q^π of the final policy.
  QTable q;
  /// The final policy.
  Policy policy;
  /// The improvement steps done.
  std::int64_t iterations = 0;
  /// Whether the stopping rule was met within max_iterations.
  bool converged = false;
  std::vector<QTable> q_history;  // Q^{π_0}, Q^{π_1}, ...
};

/// Exact evaluation then improvement from `initial` (empty = uniform) until ‖Q^{π_{k+1}} −
/// Q^{π_k}‖∞ ≤ tolerance or the improved policy repeats exactly (in practice the greedy α = 0).
/// q_history is always kept; bad α, β, bonus, initial or max_iterations < 1 throw UsageError.
PolicyIterationResult soft_policy_iteration(const SparseMdp& mdp, const QTable& bonus,
                                            SoftParams params, const IterationOptions& options = {},
                                            const Policy& initial = Policy());

/// Throws UsageError unless the policy is S×A with rows in [0, 1] summing to 1 within 1e-9.
void validate_policy(const SparseMdp& mdp, const Policy& policy);

/// A bonus table I(s, a) from a CSV with header state,action,bonus (a pair not listed gets 0);
/// UsageError naming FILE:LINE for an index out of [0, S) × [0, A), a pair listed twice, or a
/// bonus that is negative or not finite.
QTable load_bonus_csv(const std::filesystem::path& path, Index num_states, Index num_actions);

/// Finite-horizon hard values: V_h(s) = max_a r + Σ P V_{h+1}, undiscounted, V_H = 0; returns V_0.
/// horizon ≥ 0 (else UsageError).
Eigen::VectorXd finite_horizon_optimal_values(const SparseMdp& mdp, std::int64_t horizon);

}  // namespace maxinfo::tabular
