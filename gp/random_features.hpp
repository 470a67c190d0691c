// Random Fourier features (Rahimi & Recht 2007): a finite basis whose inner products approximate a
// stationary kernel, so that prior draws of f are cheap functions on a continuous domain.
#pragma once

#include <Eigen/Dense>

#include "maxinfo/core/rng.hpp"
#include "maxinfo/gp/kernel.hpp"

namespace maxinfo::gp {

/// φ(x) = sqrt(2 s² / M) cos(Ω x + b) with M frequencies ω_j (rows of Ω) drawn from the kernel's
/// spectral density and phases b_j ~ U[0, 2π), so that E[φ(x)ᵀ φ(x')] = k(x, x').
/// RBF: ω = z / ℓ, z ~ N(0, I). Matérn ν: ω = z / ℓ · sqrt(2ν / u), u ~ χ²_{2ν} (a multivariate
/// Student-t with 2ν degrees of freedom). Division by ℓ is elementwise (ARD).
/// Draw order, fixed for reproducibility: for each feature j, the d normals of z, then the 2ν
/// normals whose squares sum to u (Matérn only), then the phase.
class RandomFourierFeatures {
 public:
  /// Draws num_features (>= 1) features for kernel from rng; throws UsageError otherwise.
  RandomFourierFeatures(const Kernel& kernel, int num_features, core::Rng& rng);

  /// The kernel the features approximate (its hyperparameters when they were drawn).
  const Kernel& kernel() const { return kernel_; }
  /// Input dimension d.
  int dim() const { return kernel_.dim(); }
  /// Number of features M.
  int num_features() const { return static_cast<int>(phases_.size()); }
  /// Frequencies Ω (M × d, one ω_j per row).
  const Eigen::MatrixXd& frequencies() const { return frequencies_; }
  /// Phases b (length M).
  const Eigen::VectorXd& phases() const { return phases_; }
  /// The common amplitude sqrt(2 s² / M).
  double amplitude() const { return amplitude_; }

  /// φ(x), length M.
  Eigen::VectorXd features(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  /// Φ (n × M): φ(x_i)ᵀ in row i, for the rows of X.
  Eigen::MatrixXd feature_matrix(const Eigen::MatrixXd& X) const;
  /// ∂φ_j(x)/∂x_k in (k, j): d × M.
  Eigen::MatrixXd jacobian(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  /// φ(x)ᵀ w in O(M d), and its gradient w.r.t. x into *grad (resized to d) when grad is not null.
  double weighted_sum(const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& w, Eigen::VectorXd* grad) const;

 private:
  void check_point(const Eigen::Ref<const Eigen::VectorXd>& x, const char* where) const;

  Kernel kernel_;
  Eigen::MatrixXd frequencies_;  // M × d
  Eigen::VectorXd phases_;       // M
  double amplitude_;
};

}  // namespace maxinfo::gp
