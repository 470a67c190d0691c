// One posterior draw of f on a continuous domain by pathwise conditioning (Matheron's rule).
#pragma once

#include <Eigen/Dense>

#include "maxinfo/core/rng.hpp"
#include "maxinfo/gp/gaussian_process.hpp"
#include "maxinfo/gp/kernel.hpp"
#include "maxinfo/gp/random_features.hpp"

namespace maxinfo::gp {

/// Decoupled sampling (Wilson et al. 2020): f̃(x) = m + φ(x)ᵀw + k(x, X_n)ᵀ v, with prior weights
/// w ~ N(0, I_M) for the random-feature prior draw and the data-space correction
/// v = (K_n + σ_n² I)⁻¹ (y − m − Φ_n w − ε), ε ~ N(0, σ_n² I), solved with the GP's Cholesky
/// factor in O(n²) (plus O(nMd) for Φ_n w). Conditional on the features, f̃(x) is Gaussian with
/// exactly the posterior mean; its variance differs from the exact one only by the features'
/// approximation of k. Where the GP added jitter to observation i, ε_i has variance σ_n² + jitter_i
/// so that the rule is exact for the factor actually used.
/// Draw order, fixed for reproducibility: the M entries of w, then the n entries of ε.
/// The sample copies what it needs, so it outlives gp and prior_features.
class PathwiseSample {
 public:
  /// Draws one sample from gp's posterior; throws UsageError unless prior_features were drawn for
  /// the GP's kernel (same family, lengthscales and outputscale).
  PathwiseSample(const GaussianProcess& gp, const RandomFourierFeatures& prior_features,
                 core::Rng& rng);

  /// f̃(x).
  double value(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  /// f̃(x), and ∇f̃(x) = ∇(φ(x)ᵀw) + J v (J = ∂k(x, X_n)/∂x) into *grad when grad is not null.
  double value_and_gradient(const Eigen::Ref<const Eigen::VectorXd>& x,
                            Eigen::VectorXd* grad) const;

  /// Input dimension d.
  int dim() const { return features_.dim(); }
  /// The prior weights w (length M).
  const Eigen::VectorXd& prior_weights() const { return w_; }
  /// The correction weights v (length n).
  const Eigen::VectorXd& correction_weights() const { return v_; }

 private:
  RandomFourierFeatures features_;
  Kernel kernel_;
  Eigen::MatrixXd X_;  // n × d
  Eigen::VectorXd w_;
  Eigen::VectorXd v_;
  double prior_mean_;
};

}  // namespace maxinfo::gp
