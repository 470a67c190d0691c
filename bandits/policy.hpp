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

#include "bandits/belief.hpp"
#include "bandits/problem.hpp"
#include "core/config.hpp"
#include "core/rng.hpp"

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

}  // namespace maxinfo::bandits
