// Bandit policies behind one interface, built by name from a runtime registry.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "maxinfo/bandits/belief.hpp"
#include "maxinfo/bandits/problem.hpp"
#include "maxinfo/core/config.hpp"
#include "maxinfo/core/rng.hpp"

namespace maxinfo::bandits {

/// What a policy did at its last step, for the tidy CSV: whether it explored (left the greedy
/// arm, or took the exploration branch) and its current ε, τ and λ (NaN when it has none).
struct StepInfo {
  bool explored = false;
  double epsilon = std::numeric_limits<double>::quiet_NaN();
  double tau = std::numeric_limits<double>::quiet_NaN();
  double lambda = std::numeric_limits<double>::quiet_NaN();
};

/// A bandit policy over a fixed arm set; it owns its belief about the arms.
class Policy {
 public:
  virtual ~Policy() = default;
  /// The arm to play at step t (1-based) of a run of `horizon` steps.
  virtual Eigen::Index select(std::int64_t t, std::int64_t horizon, core::Rng& rng) = 0;
  /// Folds in the observation y of the arm just played.
  void observe(Eigen::Index arm, double y) { belief_->observe(arm, y); }
  /// The arm recommended now (argmax of the posterior mean): simple regret is measured there.
  Eigen::Index recommend() const;
  /// What the last select() did.
  const StepInfo& step_info() const { return info_; }
  const ArmBelief& belief() const { return *belief_; }

 protected:
  explicit Policy(std::unique_ptr<ArmBelief> belief) : belief_(std::move(belief)) {}
  std::unique_ptr<ArmBelief> belief_;
  StepInfo info_;
};

/// One tunable parameter of a policy: its name, default (YAML text) and meaning.
struct PolicyParam {
  std::string name, default_yaml, description;
};

/// A registry entry, printed by `maxinfo list policies`.
struct PolicyInfo {
  std::string name, rule, citation;
  bool kernel_problems = true;       // runs on gp-sample, rkhs and the test functions
  bool independent_problems = true;  // runs on gaussian-arms and bernoulli-arms
  std::vector<PolicyParam> params;
};

/// Every policy, in a stable order.
const std::vector<PolicyInfo>& policy_registry();
/// `policy: {NAME: {PARAM: default}}` for every policy (schedules as !open nodes), and the
/// default `policies` list; part of `maxinfo bandit`'s config.
YAML::Node policy_defaults();

/// The policies `policies: default` runs: the seven for kernel problems; the MaxInfo
/// rules, the index policies and the classic baselines for independent arms.
std::vector<std::string> default_policies(ProblemKind kind);

/// A policy chosen for a run: its registry name, its label in outputs, and its resolved params.
struct PolicySpec {
  std::string name, label;
  YAML::Node params;  // policy.<name> with the list entry's overrides applied
};

/// Reads `policies` (each entry a name, or {name, label, params...}) against `policy.<name>`;
/// unknown names and parameters, duplicate labels, invalid values and policies that do not apply
/// to the problem kind throw UsageError naming them and what is valid.
std::vector<PolicySpec> parse_policies(const core::Config& cfg, ProblemKind kind);

/// Builds a policy for one run on an instance; the spec must come from parse_policies.
std::unique_ptr<Policy> make_policy(const PolicySpec& spec, std::unique_ptr<ArmBelief> belief,
                                    const BanditInstance& instance);

/// argmax of scores with ties broken uniformly at random (exact ties happen at the start).
Eigen::Index argmax_random_tie(const Eigen::Ref<const Eigen::VectorXd>& scores, core::Rng& rng);

/// Draws an index with probability softmax(logits) (shifted by the max for stability) and fills
/// prob with those probabilities.
Eigen::Index sample_softmax(const Eigen::VectorXd& logits, Eigen::VectorXd& prob, core::Rng& rng);

/// GP-UCB's β_t = 2 log(K t² π² / (6δ)) (Srinivas et al. 2010, Theorem 1; t starts at 1).
inline double srinivas_beta(double num_arms, double t, double delta) {
  return 2.0 * std::log(num_arms * t * t * M_PI * M_PI / (6.0 * delta));
}

/// The Bernoulli KL-UCB index max{q ≥ p : n·kl(p, q) ≤ bound} (Garivier & Cappé 2011), by
/// Newton's method from the Pinsker upper bound (monotone convergence from above).
double bernoulli_kl_ucb_index(double p, double n, double bound);
/// The root q of kl(p, q) = level in the bracket [lo, hi] (lo ≤ q* ≤ hi), or hi's end when
/// kl(p, hi) ≤ level; safeguarded Newton.
double bernoulli_kl_ucb_solve(double p, double level, double lo, double hi);
/// IDS on two arms: the p in [0, 1] minimising (p Δ_a + (1−p) Δ_b)² / (p I_a + (1−p) I_b), and
/// that minimum (closed form: the endpoints and the stationary point).
std::pair<double, double> ids_mixture(double gap_a, double gain_a, double gap_b, double gain_b);
/// kl(p, q) between Bernoulli(p) and Bernoulli(q).
double bernoulli_kl(double p, double q);

/// kl-ucb's arm on Bernoulli arms: argmax_i of q_i = max{q ≥ p_i : n_i kl(p_i, q) ≤ bound}
/// (p_i = sums_i / n_i, every n_i ≥ 1), first arm on ties, incremental across calls. Each arm
/// keeps one point q_ref where kl(p_i, ·) was evaluated; kl(p_i, ·) is convex and increasing on
/// [p_i, 1), so its tangent there brackets the root at any level ℓ: q_ref ≤ q_i when
/// kl(q_ref) ≤ ℓ, and q_i ≤ q_ref − (kl(q_ref) − ℓ)/kl'(q_ref) either way (one Newton step). An
/// arm whose counts changed gets log-free caps (Pinsker; kl ≥ (q − p)²/(2 max x(1 − x)) on
/// [p, q]), and its old q_ref as a warm start (one evaluation gives a tight bracket). Branch and
/// bound: the arm with the highest cap is refined or solved (bernoulli_kl_ucb_solve's Newton and
/// tolerance, from its bracket) until the best solved index, or one arm's lower bound, beats
/// every other cap by 1e-9, so most steps need one or two kl evaluations instead of K solves.
class KlUcbArgmax {
 public:
  /// The arm; counts and sums are the arms' pull counts and reward sums, bound e.g. log t
  /// (bounds that grow from call to call keep the brackets valid; a smaller one resets them).
  Eigen::Index select(const std::vector<std::int64_t>& counts, const Eigen::VectorXd& sums,
                      double bound);
  /// The index q_i at the last select's bound, to bernoulli_kl_ucb_solve's tolerance: the
  /// value solved then, or a solve now from the arm's bracket (not stored).
  double index(Eigen::Index arm) const;
  /// The first arm with the largest empirical mean p_i at the last select.
  Eigen::Index best_mean() const;
  /// kl(p, ·) evaluations so far (solves and warm starts), for tests and benchmarks.
  std::int64_t kl_evaluations() const { return evaluations_; }

 private:
  double kl(std::size_t i, double q) const;
  void refresh(std::size_t i, std::int64_t count, double sum);
  void set_reference(std::size_t i, double q, double kl_q);
  void solve(std::size_t i);

  // Per arm, one array per field (the per-step pass over every arm is vectorised):
  std::vector<std::int64_t> count_;         // n_i at which the fields below were set (0: never)
  std::vector<double> inv_n_, p_;           // 1 / n_i and p_i = sums_i / n_i
  std::vector<double> pc_, omp_, entropy_;  // p clamped to [1e-15, 1 − 1e-15], 1 − pc, and
                                            // pc log pc + omp log omp (kl(p, q)'s q-free part)
  // The reference point: kl(p_i, q_ref) = kl_ref, slope_inv = 1 / kl'(p_i, q_ref). Without one,
  // q_ref = p, kl_ref = slope_inv = 0 (the arm is in no_ref_); a saturated arm (index 1 at
  // every higher bound) has q_ref = 1, kl_ref = −1e300, slope_inv = 0, so its bracket is [1, 1].
  std::vector<double> q_ref_, kl_ref_, slope_inv_;
  std::vector<double> known_lo_;  // a lower bound of the index at this count and every higher bound
  std::vector<double> hint_;      // an earlier count's q_ref: a warm start (−1: none)
  std::vector<char> saturated_;
  std::vector<std::size_t> no_ref_;  // the arms without a reference point
  // At the last select: the level bound · (1/n_i), the bracket [lo, hi], and q_i where solved.
  std::vector<double> level_, lo_, hi_, q_;
  std::vector<char> solved_;
  std::vector<std::size_t> candidates_;  // arms whose cap reaches the highest lower bound
  double last_bound_ = 0;
  mutable std::int64_t evaluations_ = 0;
};

}  // namespace maxinfo::bandits
