// Bandit policies behind one interface: each rule a class with typed options, choosing from a
// Domain (arms or the box), and one runtime registry entry per policy (names in configs).
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "maxinfo/bandits/belief.hpp"
#include "maxinfo/bandits/domain.hpp"
#include "maxinfo/bandits/problem.hpp"
#include "maxinfo/core/config.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/option_schema.hpp"
#include "maxinfo/core/options.hpp"
#include "maxinfo/core/rng.hpp"
#include "maxinfo/core/schedule.hpp"
#include "maxinfo/core/temperature.hpp"

namespace maxinfo::bandits {

/// What a policy did at its last step, for the tidy CSV: whether it explored (left the greedy
/// arm, or took the exploration branch) and its current ε, τ and λ (NaN when it has none).
struct StepInfo {
  bool explored = false;
  double epsilon = std::numeric_limits<double>::quiet_NaN();
  double tau = std::numeric_limits<double>::quiet_NaN();
  double lambda = std::numeric_limits<double>::quiet_NaN();
};

/// A bandit rule: it chooses from a Domain (a fixed arm set or the box) and keeps only its own
/// state (tuned temperatures); the belief lives in the Domain, which the caller updates.
class Policy {
 public:
  virtual ~Policy() = default;
  /// The choice at step t (1-based) of a run of `horizon` steps.
  virtual Choice select(Domain& domain, std::int64_t t, std::int64_t horizon, core::Rng& rng) = 0;
  /// What the last select() did.
  const StepInfo& step_info() const { return info_; }

 protected:
  StepInfo info_;
};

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

// ---------------------------------------------------------------------------- the options

/// Base of every policy's typed options (what a registry entry parses once from YAML).
struct PolicyOptions {
  virtual ~PolicyOptions() = default;
};
/// A policy without options.
struct NoOptions final : PolicyOptions {};

/// ε-greedy and ε-MaxInfo: the exploration probability ε_t (default t^(−1/3), docs/theory.md §2).
struct EpsilonOptions final : PolicyOptions {
  std::shared_ptr<const core::Schedule> epsilon =
      core::power_schedule(1.0, 1.0 / 3.0);  // in [0, 1]
};

/// The policies' dual-descent defaults: T₀ = 1, Adam at learning rate 0.01.
inline core::DualTemperatureOptions policy_tuner_defaults() {
  core::DualTemperatureOptions o;
  o.initial = 1.0;
  o.learning_rate = 0.01;
  o.optimizer = core::DualOptimizer::adam;
  return o;
}

/// Boltzmann: the temperature τ_t, a schedule, or tuned by dual descent (tau == nullptr) to the
/// entropy log(K) · entropy_target_t.
struct BoltzmannOptions : PolicyOptions {
  std::shared_ptr<const core::Schedule> tau = core::power_schedule(1.0, 0.5);  // nullptr: auto
  std::shared_ptr<const core::Schedule> entropy_target =
      core::power_schedule(1.0, 1.0 / 3.0);                          // with tau auto
  core::DualTemperatureOptions tau_tuner = policy_tuner_defaults();  // with tau auto
};

/// How Boltzmann-MaxInfo weighs the information gain: λ_t = τ_t (paper eq. 7), a schedule, or
/// dual descent against a Polyak-averaged target policy.
enum class LambdaRule { same, schedule, tuned };

/// Boltzmann-MaxInfo: Boltzmann's options and the information weight λ_t.
struct BoltzmannMaxInfoOptions final : BoltzmannOptions {
  LambdaRule lambda_rule = LambdaRule::same;
  std::shared_ptr<const core::Schedule> lambda;                         // with LambdaRule::schedule
  core::DualTemperatureOptions lambda_tuner = policy_tuner_defaults();  // with LambdaRule::tuned
  double polyak = 0.005;  // with LambdaRule::tuned, in (0, 1]
};

/// GP-UCB and IDS: β_t fixed, or Srinivas et al.'s 2 log(|D| t² π² / (6δ)) when beta is NaN.
struct ConfidenceOptions final : PolicyOptions {
  double beta = std::numeric_limits<double>::quiet_NaN();  // > 0, or NaN: srinivas
  double delta = 0.1;                                      // in (0, 1)
};

/// UCB1's bonus scale (NaN: auto, 1 for Bernoulli arms, the noise sd for Gaussian arms).
struct Ucb1Options final : PolicyOptions {
  double scale = std::numeric_limits<double>::quiet_NaN();
};

/// KL-UCB's exploration bound log t + c log log t, c ≥ 0.
struct KlUcbOptions final : PolicyOptions {
  double c = 0.0;
};

/// Boltzmann-Gumbel's perturbation scale C (NaN: auto, the noise sd; 0.5 for Bernoulli arms).
struct BoltzmannGumbelOptions final : PolicyOptions {
  double C = std::numeric_limits<double>::quiet_NaN();
};

// ---------------------------------------------------------------------------- the policies

/// argmax μ_{t−1}(x).
class Greedy final : public Policy {
 public:
  Choice select(Domain& domain, std::int64_t t, std::int64_t horizon, core::Rng& rng) override;
};

/// With probability ε_t a uniformly random choice, else greedy (Auer et al. 2002).
class EpsGreedy final : public Policy {
 public:
  explicit EpsGreedy(EpsilonOptions options) : options_(std::move(options)) {}
  Choice select(Domain& domain, std::int64_t t, std::int64_t horizon, core::Rng& rng) override;

 private:
  EpsilonOptions options_;
};

/// With probability ε_t the most informative choice argmax I(y_x; f | D), else greedy
/// (MaxInfoRL's ε-MaxInfo, docs/theory.md §2).
class EpsMaxInfo final : public Policy {
 public:
  explicit EpsMaxInfo(EpsilonOptions options) : options_(std::move(options)) {}
  Choice select(Domain& domain, std::int64_t t, std::int64_t horizon, core::Rng& rng) override;

 private:
  EpsilonOptions options_;
};

/// Samples x with probability ∝ exp((μ(x) + λ_t I(x)) / τ_t) over the domain's candidates
/// (λ = 0: Boltzmann; MaxInfoRL's Boltzmann-MaxInfo, eq. 7); τ and λ scheduled or tuned (the dual
/// rule, docs/theory.md §2.3). Tuned temperatures need a fixed arm set.
class Boltzmann final : public Policy {
 public:
  /// Plain Boltzmann exploration (Cesa-Bianchi et al. 2017).
  explicit Boltzmann(const BoltzmannOptions& options);
  /// Boltzmann-MaxInfo.
  explicit Boltzmann(const BoltzmannMaxInfoOptions& options);
  Choice select(Domain& domain, std::int64_t t, std::int64_t horizon, core::Rng& rng) override;

 private:
  bool maxinfo_;
  BoltzmannMaxInfoOptions options_;  // the plain rule leaves the λ part unused
  std::unique_ptr<core::DualTemperature> tau_tuner_, lambda_tuner_;
  Eigen::VectorXd logits_, prob_, target_logits_, target_prob_;
};

/// argmax μ + √β_t σ (Srinivas et al. 2010).
class GpUcb final : public Policy {
 public:
  explicit GpUcb(const ConfidenceOptions& options) : options_(options) {}
  Choice select(Domain& domain, std::int64_t t, std::int64_t horizon, core::Rng& rng) override;

 private:
  ConfidenceOptions options_;
};

/// argmax of one joint posterior draw (Thompson 1933; GP draws by pathwise conditioning).
class Thompson final : public Policy {
 public:
  Choice select(Domain& domain, std::int64_t t, std::int64_t horizon, core::Rng& rng) override;
};

/// argmax σ²_{t−1}(x): pure information, linear regret (a reference).
class MaxVariance final : public Policy {
 public:
  Choice select(Domain& domain, std::int64_t t, std::int64_t horizon, core::Rng& rng) override;
};

/// Information-directed sampling on a fixed arm set (Russo & Van Roy 2014; Kirschner & Krause
/// 2018): gaps from the bounds μ ± √β σ, the two-arm mixture minimising (gap)² / gain, one arm
/// fixed at the smallest gap (O(K) per step).
class InformationDirected final : public Policy {
 public:
  explicit InformationDirected(const ConfidenceOptions& options) : options_(options) {}
  Choice select(Domain& domain, std::int64_t t, std::int64_t horizon, core::Rng& rng) override;

 private:
  ConfidenceOptions options_;
  Eigen::ArrayXd gap_;
};

/// Pull every arm once, then argmax mean_i + scale √(2 ln t / N_i) (Auer et al. 2002);
/// independent arms only. options.scale must be resolved (not NaN).
class Ucb1 final : public Policy {
 public:
  explicit Ucb1(const Ucb1Options& options) : options_(options) {}
  Choice select(Domain& domain, std::int64_t t, std::int64_t horizon, core::Rng& rng) override;

 private:
  Ucb1Options options_;
};

/// Pull every arm once, then argmax max{q : N_i kl(mean_i, q) ≤ ln t + c ln ln t} (Garivier &
/// Cappé 2011): closed form for Gaussian arms, KlUcbArgmax for Bernoulli arms.
class KlUcb final : public Policy {
 public:
  explicit KlUcb(const KlUcbOptions& options) : options_(options) {}
  Choice select(Domain& domain, std::int64_t t, std::int64_t horizon, core::Rng& rng) override;

 private:
  KlUcbOptions options_;
  bool all_pulled_ = false;
  KlUcbArgmax indices_;
};

/// Pull every arm once, then argmax mean_i + C / √N_i Z_i, Z_i ~ Gumbel(0, 1) (Cesa-Bianchi et
/// al. 2017); independent arms only. options.C must be resolved (not NaN).
class BoltzmannGumbel final : public Policy {
 public:
  explicit BoltzmannGumbel(const BoltzmannGumbelOptions& options) : options_(options) {}
  Choice select(Domain& domain, std::int64_t t, std::int64_t horizon, core::Rng& rng) override;

 private:
  BoltzmannGumbelOptions options_;
  Eigen::ArrayXd gumbel_;
};

// ---------------------------------------------------------------------------- the registry

/// A registry entry's description, printed by `maxinfo list policies`. Written with designated
/// initialisers; the `{}` initialisers let an entry leave out a citation or its parameters.
struct PolicyInfo {
  std::string name{}, rule{}, citation{};
  bool kernel_problems = true;       // runs on gp-sample, rkhs and the test functions
  bool independent_problems = true;  // runs on gaussian-arms and bernoulli-arms
  bool continuous = true;            // runs on the box (arms.type: continuous)
  /// Its parameters (`policy.NAME.KEY`): key, what it accepts, default YAML and meaning; an
  /// entry made from a core::OptionSchema has its docs() here.
  std::vector<core::OptionDoc> params{};
};

/// Where a policy is about to run, for parse-time checks.
struct PolicyContext {
  ProblemKind kind = ProblemKind::kernel;
  bool continuous = false;
};

/// A policy's registry entry: its description, one parse of `policy.<name>` into typed options
/// (UsageErrors name the key, the value and what is allowed), and a maker for one run.
struct PolicyEntry {
  PolicyInfo info;
  std::function<std::shared_ptr<const PolicyOptions>(const core::OptionsReader&,
                                                     const PolicyContext&)>
      parse;
  std::function<std::unique_ptr<Policy>(const PolicyOptions&, const BanditInstance&)> make;
};

/// An entry from typed functions: parse(reader, context) -> Options, make(options, instance).
template <class Options, class Parse, class Make>
PolicyEntry policy_entry(PolicyInfo info, Parse parse, Make make) {
  return {
      std::move(info),
      [parse](const core::OptionsReader& r,
              const PolicyContext& c) -> std::shared_ptr<const PolicyOptions> {
        return std::make_shared<const Options>(parse(r, c));
      },
      [make](const PolicyOptions& o, const BanditInstance& instance) -> std::unique_ptr<Policy> {
        return make(static_cast<const Options&>(o), instance);
      }};
}

/// An entry whose parameters are one declaration: info.params becomes schema.docs() and the
/// parse reads `policy.NAME` through the schema (its keys undotted, each a key of that map),
/// after check(reader, context) (context-dependent refusals; may be empty).
template <class Options, class Make>
PolicyEntry policy_entry(
    PolicyInfo info, core::OptionSchema<Options> schema, Make make,
    std::function<void(const core::OptionsReader&, const PolicyContext&)> check = {}) {
  info.params = schema.docs();
  for (const core::OptionDoc& d : info.params)
    if (d.key.find('.') != std::string::npos)
      fail("policy '" + info.name + "': parameter '" + d.key + "' is dotted");
  return policy_entry<Options>(
      std::move(info),
      [schema = std::move(schema), check = std::move(check)](const core::OptionsReader& r,
                                                             const PolicyContext& c) {
        if (check) check(r, c);
        Options o;
        for (const auto& row : schema.rows()) row.read(r, row.doc.key, o);
        return o;
      },
      std::move(make));
}

/// Adds a policy to the registry (e.g. from a program's or a test's start-up); a name already
/// registered, or an entry without a parse or make function, throws Error (the program's
/// mistake: exit 1). Returns true, so `static const bool r = register_policy(...)` works.
bool register_policy(PolicyEntry entry);
/// Every registered policy, built-in ones first, in a stable order.
const std::deque<PolicyEntry>& policy_entries();
/// The entry of a policy name, or nullptr.
const PolicyEntry* find_policy(const std::string& name);
/// Every policy's description, in registry order.
std::vector<PolicyInfo> policy_registry();
/// The `policies` key: what it accepts and its default (`default`), for the config's key table.
core::OptionDoc policies_key();
/// `policy: {NAME: {PARAM: default}}` for every policy (schedules as !open nodes), and the
/// default `policies` list; part of `maxinfo bandit`'s config.
YAML::Node policy_defaults();

/// The policies `policies: default` runs: seven for kernel problems; the MaxInfo
/// rules, the index policies and the classic baselines for independent arms.
std::vector<std::string> default_policies(ProblemKind kind);

/// A policy chosen for a run: its registry name, its label in outputs, its resolved params (as
/// written to config.yaml) and the typed options parsed from them once.
struct PolicySpec {
  std::string name, label;
  YAML::Node params;  // policy.<name> with the list entry's overrides applied
  std::shared_ptr<const PolicyOptions> options;
  const PolicyEntry* entry = nullptr;
  /// The typed options, or nullptr when they are of another type.
  template <class Options>
  const Options* options_as() const {
    return dynamic_cast<const Options*>(options.get());
  }
};

/// Reads `policies` (each entry a name, or {name, label, params...}) against `policy.<name>`;
/// unknown names and parameters (the registry's wording), duplicate labels, invalid values and
/// policies that do not apply to the problem (kind, or the continuous box) throw UsageError.
std::vector<PolicySpec> parse_policies(const core::Config& cfg, ProblemKind kind,
                                       bool continuous = false);

/// Builds a policy for one run on an instance from a spec of parse_policies.
std::unique_ptr<Policy> make_policy(const PolicySpec& spec, const BanditInstance& instance);

}  // namespace maxinfo::bandits
