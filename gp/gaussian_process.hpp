// Exact GP regression whose Cholesky factor grows by one row per observation (O(n²) per add).
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <random>
#include <string>

#include "maxinfo/gp/kernel.hpp"

namespace maxinfo::gp {

/// Posterior at a batch of points: mean, LATENT variance σ²(x) and predictive σ²(x) + σ_n².
struct Prediction {
  /// μ at each point (size m).
  Eigen::VectorXd mean;
  /// σ² at each point, clamped at 0 against round-off (size m).
  Eigen::VectorXd latent_variance;
  /// σ² + σ_n² at each point (size m).
  Eigen::VectorXd predictive_variance;
};

/// Posterior at one point with optional gradients w.r.t. the input (for continuous acquisition).
struct PointPosterior {
  /// μ(x).
  double mean = 0.0;
  double latent_variance = 0.0;   // σ²(x), clamped at 0 against round-off like predict()
  Eigen::VectorXd mean_gradient;  // ∇μ(x) = J α (empty unless asked for)
  Eigen::VectorXd variance_gradient;  // ∇σ²(x) = −2 J (K + σ_n² I)⁻¹ k (empty unless asked for)
};

/// Hyperparameters of a GP: the kernel, the observation-noise variance σ_n² and a constant prior
/// mean.
struct Hyperparameters {
  /// The covariance kernel k.
  Kernel kernel;
  /// The observation-noise variance σ_n² (> 0 and finite).
  double noise_variance;
  /// The constant prior mean m (finite).
  double prior_mean = 0.0;
};

/// GP regression y = f(x) + ε, ε ~ N(0, σ_n²), f ~ GP(m, k).
/// Keeps the lower Cholesky factor L of K + σ_n² I (+ per-point jitter, recorded) and w = L⁻¹(y −
/// m), so that add() costs O(n²) and predict() at m points O(n² m). Memory: O(n²) for L (capacity
/// grows by doubling) and O(n d) for the inputs.
class GaussianProcess {
 public:
  /// An empty GP; throws UsageError on a non-positive/non-finite noise variance or prior mean.
  GaussianProcess(Kernel kernel, double noise_variance, double prior_mean = 0.0);
  /// An empty GP with hp's kernel, noise variance and prior mean (the same checks).
  explicit GaussianProcess(const Hyperparameters& hp);

  /// Appends one observation in O(n²); escalates jitter 1e-10·10^k (to 1e-4) if the new pivot is
  /// not positive.
  /// A wrong dimension or non-finite x, y: UsageError; a pivot not positive at jitter 1e-4, or a
  /// finite y whose posterior could overflow (posterior_mean_reach above kMaxPosteriorReach):
  /// Error naming y, the GP unchanged.
  void add(const Eigen::Ref<const Eigen::VectorXd>& x, double y);
  /// Replaces all data with (X, y) and factorises once in O(n³).
  /// Mismatched sizes or non-finite data: UsageError; not factorisable at jitter 1e-4: Error.
  void fit(const Eigen::MatrixXd& X, const Eigen::VectorXd& y);
  /// Changes the hyperparameters and refactorises the data already held (O(n³)).
  /// A different kernel dimension or a bad noise variance throws UsageError.
  void set_hyperparameters(const Hyperparameters& hp);
  /// Reserves room for n observations so that add() never reallocates below n.
  void reserve(Eigen::Index n);

  /// Posterior mean and variances at the rows of Xs (m × d); a wrong d or NaN/Inf: UsageError.
  Prediction predict(const Eigen::MatrixXd& Xs) const;
  /// Posterior mean and latent variance at one point in O(n²), with their gradients w.r.t. x
  /// when want_gradient (J = ∂k(x, X_n)/∂x, d × n, from Kernel::input_gradient). The variance
  /// gradient is that of the unclamped σ²(x).
  PointPosterior predict_point(const Eigen::Ref<const Eigen::VectorXd>& x,
                               bool want_gradient) const;
  /// Posterior (latent) covariance matrix of f at the rows of Xs.
  Eigen::MatrixXd posterior_covariance(const Eigen::MatrixXd& Xs) const;
  /// num_samples joint posterior draws of f at the rows of Xs (|Xs| × num_samples);
  /// num_samples < 1: UsageError; a covariance not PSD even with jitter: Error.
  Eigen::MatrixXd sample(const Eigen::MatrixXd& Xs, int num_samples, std::mt19937_64& rng) const;

  /// Number of observations.
  Eigen::Index size() const { return n_; }
  /// The input dimension d.
  int dim() const { return kernel_.dim(); }
  /// The covariance kernel.
  const Kernel& kernel() const { return kernel_; }
  /// The observation-noise variance σ_n².
  double noise_variance() const { return noise_variance_; }
  /// The constant prior mean m.
  double prior_mean() const { return prior_mean_; }
  /// The current hyperparameters: kernel, σ_n² and m.
  Hyperparameters hyperparameters() const { return {kernel_, noise_variance_, prior_mean_}; }
  /// The inputs (n × d) and targets held.
  Eigen::Ref<const Eigen::MatrixXd> inputs() const { return X_.topRows(n_); }
  /// The targets y held (size n).
  Eigen::Ref<const Eigen::VectorXd> targets() const { return y_.head(n_); }
  /// The lower Cholesky factor of K + σ_n² I + diag(jitter) (n × n view).
  Eigen::Ref<const Eigen::MatrixXd> cholesky() const { return L_.topLeftCorner(n_, n_); }
  /// w = L⁻¹ (y − m): μ(x) = m + v(x)ᵀ w with v(x) = L⁻¹ k(X, x).
  Eigen::Ref<const Eigen::VectorXd> whitened_targets() const { return w_.head(n_); }
  /// α = (K + σ_n² I)⁻¹ (y − m), solved on demand (O(n²)).
  Eigen::VectorXd alpha() const;
  /// Jitter added to each observation's diagonal (zero unless a pivot needed it).
  Eigen::Ref<const Eigen::VectorXd> jitter() const { return jitter_.head(n_); }
  /// How many observations needed jitter so far.
  int jitter_events() const { return jitter_events_; }
  /// Incremented whenever the factor is rebuilt (fit or new hyperparameters), so caches know to
  /// rebuild.
  std::uint64_t generation() const { return generation_; }
  /// log p(y | X, θ) of the data held.
  double log_marginal_likelihood() const;

 private:
  void grow(Eigen::Index capacity);
  void refactor();
  void check_point(const Eigen::Ref<const Eigen::VectorXd>& x, double y) const;

  Kernel kernel_;
  double noise_variance_;
  double prior_mean_;
  Eigen::Index n_ = 0;
  Eigen::MatrixXd X_;       // capacity × d
  Eigen::VectorXd y_;       // capacity
  Eigen::MatrixXd L_;       // capacity × capacity, lower triangle of the top-left n × n used
  Eigen::VectorXd w_;       // capacity
  Eigen::VectorXd jitter_;  // capacity
  int jitter_events_ = 0;
  std::uint64_t generation_ = 0;
};

/// Throws UsageError "<context>: noise variance must be positive and finite, got V" unless 0 < V <
/// inf.
void require_noise_variance(double noise_variance, const std::string& context);

/// How far from the prior mean m the posterior mean can reach: |μ(x) − m| = |k(x)ᵀ(K + σ_n²I)⁻¹
/// (y − m)| ≤ s² √n ‖y − m‖₂ / σ_n², for n targets whose squared residuals sum to
/// residual_sum_sq (inf when anything overflows).
double posterior_mean_reach(double outputscale, double noise_variance, double n,
                            double residual_sum_sq);

/// The largest reach an observation may give: a posterior within it stays a finite double with
/// room for the policies' scores (μ + √β σ).
inline constexpr double kMaxPosteriorReach = 1e300;

/// The smallest jitter tried on a failing pivot (1e-10·10^k, k = 0..6, up to kMaxJitter).
inline constexpr double kMinJitter = 1e-10;
/// The largest jitter: a pivot still not positive with it throws Error.
inline constexpr double kMaxJitter = 1e-4;

}  // namespace maxinfo::gp
