// What a bandit policy believes about the arm values: the posterior mean, latent variance and
// one-point information gain of every arm, and joint posterior samples. One interface for the GP
// model of kernel problems and for the per-arm posteriors of independent arms, so that the
// generic rules (greedy, ε-MaxInfo, Boltzmann-MaxInfo, ...) are written once.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <vector>

#include "maxinfo/bandits/problem.hpp"
#include "maxinfo/core/config.hpp"
#include "maxinfo/core/rng.hpp"
#include "maxinfo/core/ziggurat.hpp"
#include "maxinfo/gp/gaussian_process.hpp"
#include "maxinfo/gp/posterior_cache.hpp"

namespace maxinfo::bandits {

/// Posterior over the values of a fixed set of K arms.
class ArmBelief {
 public:
  virtual ~ArmBelief() = default;
  /// Folds in the observation y of an arm.
  virtual void observe(Eigen::Index arm, double y) = 0;
  /// Posterior mean of each arm's value.
  virtual const Eigen::VectorXd& mean() const = 0;
  /// Latent posterior variance of each arm's value (not including the observation noise).
  virtual const Eigen::VectorXd& variance() const = 0;
  /// I(y_x; f | data) for one more observation of each arm (docs/theory.md §1).
  virtual const Eigen::VectorXd& information_gain() const = 0;
  /// One JOINT posterior draw of every arm's value into out (size K).
  virtual void sample(core::Rng& rng, Eigen::VectorXd& out) = 0;
  /// Observations folded in so far.
  virtual std::int64_t observations() const = 0;
  /// How often each arm has been observed.
  const std::vector<std::int64_t>& counts() const { return counts_; }
  /// The number of arms K.
  Eigen::Index num_arms() const { return static_cast<Eigen::Index>(counts_.size()); }

 protected:
  explicit ArmBelief(Eigen::Index num_arms) : counts_(static_cast<std::size_t>(num_arms), 0) {}
  std::vector<std::int64_t> counts_;
};

/// The learner's model: GP hyperparameters for kernel problems, priors for independent arms.
struct ModelSettings {
  /// The GP's kernel, noise variance and prior mean (kernel problems).
  gp::Hyperparameters gp{gp::Kernel::isotropic(gp::KernelType::rbf, 2, 0.2, 1.0), 0.01, 0.0};
  std::int64_t refit_every = 0;  // refit the GP's hyperparameters every k observations; 0 = never
  std::string representation = "auto";  // auto | arms | data (see use_arm_space)
  /// Random L-BFGS starts per refit, beside the current hyperparameters (>= 0).
  int refit_restarts = 2;
  double arm_prior_mean = 0.5;   // independent Gaussian arms: prior N(m0, σ²/κ)
  double arm_prior_count = 1.0;  // κ
  double arm_noise_sd = 0.1;     // σ the independent Gaussian posterior assumes
};

/// The config keys of `model`, dotted from the config's root ("model.noise_sd"), each declared
/// once: parse_model reads them through the same declaration.
std::vector<core::OptionDoc> model_keys();
/// The config keys of `model` with their defaults.
YAML::Node model_defaults();
/// Reads `model`; "problem" values take the problem's kernel and noise (the theory's setting).
ModelSettings parse_model(const core::Config& cfg, const ProblemSettings& problem);

/// GP posterior over a fixed arm set in DATA form: an incremental GaussianProcess plus its
/// PosteriorCache (O(nK + n²) per observation); joint samples by pathwise conditioning (Matheron's
/// rule, Wilson et al. 2020): f = m + f₀ + K(X, X_n)(K_n + σ²I)⁻¹(y − m − f₀(X_n) − ε) with the
/// prior draw f₀ = L_X z from a Cholesky factor of K(X, X) computed once per hyperparameter
/// setting, so a draw costs O(K² + n²) instead of a K × K posterior factorisation.
class GpBelief final : public ArmBelief {
 public:
  /// A belief over the rows of arms; seed drives hyperparameter refits' random starts.
  /// arms (K × d) is held by reference and must outlive the belief; horizon reserves room.
  GpBelief(const Eigen::MatrixXd& arms, const ModelSettings& model, std::uint64_t seed,
           std::int64_t horizon);
  void observe(Eigen::Index arm, double y) override;
  const Eigen::VectorXd& mean() const override { return cache_.mean(); }
  const Eigen::VectorXd& variance() const override { return cache_.latent_variance(); }
  const Eigen::VectorXd& information_gain() const override { return gain_; }
  void sample(core::Rng& rng, Eigen::VectorXd& out) override;
  std::int64_t observations() const override { return gp_.size(); }
  /// The incremental GP over the observations so far.
  const gp::GaussianProcess& gp() const { return gp_; }
  /// Arms' largest count for which joint sampling is allowed (K × K factor memory).
  static constexpr Eigen::Index kMaxSampledArms = 6000;

 private:
  void refresh_gain();
  void refit();

  const Eigen::MatrixXd& arms_;
  ModelSettings model_;
  gp::GaussianProcess gp_;
  gp::PosteriorCache cache_;
  Eigen::VectorXd gain_;
  std::vector<Eigen::Index> pulled_;  // the arm of each observation
  std::uint64_t seed_;
  // Pathwise sampling state, rebuilt when the GP's hyperparameters change.
  Eigen::MatrixXd prior_cov_, prior_factor_;
  std::uint64_t factor_generation_ = ~std::uint64_t{0};
  Eigen::VectorXd z_, residual_, per_arm_;
};

/// Hyperparameters refitted by marginal likelihood from `current` on (X, y), with the model's
/// restarts, one thread (replicates already run in parallel) and a seed derived from (seed, n).
gp::Hyperparameters refit_hyperparameters(const gp::Hyperparameters& current,
                                          const Eigen::Ref<const Eigen::MatrixXd>& X,
                                          const Eigen::Ref<const Eigen::VectorXd>& y,
                                          const ModelSettings& model, std::uint64_t seed);

/// The GP posterior of a fixed arm set held in ARM space: the K × K posterior covariance Σ and
/// mean μ of f(X), updated by the rank-one (Kalman) step Σ ← Σ − s sᵀ / (σ² + s_a), s = Σ e_a,
/// in O(K²) per observation whatever the number of observations n (the data form costs
/// O(nK + n²)). Joint samples by Matheron's rule in its Kalman-gain form: with f₀ = L_X z,
/// f = m + f₀ + Σ Hᵀ (y − m − H f₀ − ε) / σ², and Hᵀ(·) summed per arm, so a draw is O(K²).
/// Memory: two K × K matrices. A hyperparameter refit rebuilds Σ exactly from the per-arm sums.
class ArmSpaceGpBelief final : public ArmBelief {
 public:
  /// A belief over the rows of arms (K × d, K ≤ 6000, else UsageError), held by reference: arms
  /// must outlive the belief. seed drives refits' random starts; horizon reserves room.
  ArmSpaceGpBelief(const Eigen::MatrixXd& arms, const ModelSettings& model, std::uint64_t seed,
                   std::int64_t horizon);
  void observe(Eigen::Index arm, double y) override;
  const Eigen::VectorXd& mean() const override { return mean_; }
  const Eigen::VectorXd& variance() const override { return var_; }
  const Eigen::VectorXd& information_gain() const override { return gain_; }
  void sample(core::Rng& rng, Eigen::VectorXd& out) override;
  std::int64_t observations() const override { return static_cast<std::int64_t>(y_.size()); }
  /// The current hyperparameters (refitted every model.refit_every observations, if set).
  const gp::Hyperparameters& hyperparameters() const { return hp_; }

 private:
  void rebuild();  // Σ and μ exactly from the per-arm counts and sums (after a refit)
  void refit();

  const Eigen::MatrixXd& arms_;
  ModelSettings model_;
  gp::Hyperparameters hp_;
  Eigen::MatrixXd cov_;  // Σ, lower triangle (with the diagonal) kept
  Eigen::VectorXd mean_, var_, gain_, sums_, column_;
  std::vector<Eigen::Index> pulled_;
  std::vector<double> y_;
  double residual_sq_ = 0.0;  // Σ (y − m)², for the overflow check of observe
  std::uint64_t seed_;
  Eigen::MatrixXd prior_factor_;  // L_X, built on the first sample() per hyperparameter setting
  bool factor_ready_ = false;
  Eigen::VectorXd z_, c_;
};

/// Which GP representation a kernel problem uses: O(K²) per step in arm space, or
/// O(nK + n²) over the data; auto picks the cheaper for K arms and horizon T (arm space when
/// K² ≤ K·T/2 + T²/6 and K ≤ 6000).
bool use_arm_space(Eigen::Index num_arms, std::int64_t horizon, const std::string& representation);

/// Independent arms: Gaussian N(m0, σ²/κ) prior (posterior var σ²/(κ + N)) or Beta(1, 1) prior
/// for Bernoulli rewards; the gain is ½ log(1 + 1/(κ + N)) (docs/theory.md §1, κ = 2 for
/// Beta(1,1)).
class IndependentBelief final : public ArmBelief {
 public:
  /// num_arms arms under model's prior; Bernoulli arms use Beta(1, 1) (κ = 2) whatever model says.
  IndependentBelief(Eigen::Index num_arms, RewardNoise noise, const ModelSettings& model);
  void observe(Eigen::Index arm, double y) override;
  const Eigen::VectorXd& mean() const override { return mean_; }
  const Eigen::VectorXd& variance() const override { return var_; }
  const Eigen::VectorXd& information_gain() const override;
  void sample(core::Rng& rng, Eigen::VectorXd& out) override;
  std::int64_t observations() const override { return n_; }
  /// Sum of the observations of each arm (empirical means are sums / counts).
  const Eigen::VectorXd& sums() const { return sums_; }
  /// The reward noise the posterior assumes.
  RewardNoise noise() const { return noise_; }
  /// σ, the noise sd the Gaussian posterior assumes (model.arm_noise_sd).
  double noise_sd() const { return sigma_; }

 private:
  void update_arm(Eigen::Index arm);

  RewardNoise noise_;
  double m0_, kappa_, sigma_;
  Eigen::VectorXd sums_, mean_, var_;
  // The gains are brought up to date when read, for the arms observed since (a log1p per
  // observation that Thompson sampling and the index policies never read).
  mutable Eigen::VectorXd gain_;
  mutable std::vector<Eigen::Index> stale_gain_;  // each arm at most once
  mutable std::vector<char> gain_is_stale_;
  // What sample() draws from, brought up to date there for the arms observed since: sqrt(var_)
  // of Gaussian arms; each Bernoulli arm's Beta(a, b) and its gamma constants.
  Eigen::VectorXd sd_, beta_a_, beta_b_;
  std::vector<core::BetaShape> shape_;
  std::vector<Eigen::Index> stale_draw_;  // each arm at most once
  std::vector<char> draw_is_stale_;
  std::int64_t n_ = 0;
};

/// The belief a policy starts from for this instance (GP for kernel problems, else independent).
std::unique_ptr<ArmBelief> make_belief(const BanditInstance& instance, const ModelSettings& model,
                                       std::uint64_t seed, std::int64_t horizon);

}  // namespace maxinfo::bandits
