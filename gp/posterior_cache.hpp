// Posterior mean and variance over a fixed arm set, updated in O(nK) per observation.
#pragma once

#include <Eigen/Dense>
#include <cstdint>

#include "maxinfo/gp/gaussian_process.hpp"

namespace maxinfo::gp {

/// μ(X) and latent σ²(X) for a fixed set X of K arms, kept in step with a GaussianProcess.
/// Keeps V = L⁻¹ K(X_n, X) as K × n (one contiguous column per observation): each new observation
/// appends v = (k(X, x_new) − V l) / d, then μ += v w_new and σ² −= v², both O(nK).
/// Memory: O(nK) doubles for V here plus the GP's O(n²) factor; capacity grows by doubling.
/// A change of hyperparameters (GP generation) triggers a full O(n²K) rebuild.
class PosteriorCache {
 public:
  /// A cache over the rows of arms (K × d); throws UsageError on an empty set or a dimension
  /// mismatch or a non-finite coordinate.
  PosteriorCache(const GaussianProcess& gp, Eigen::MatrixXd arms);

  /// Brings μ and σ² up to date with the GP (appends new observations, or rebuilds after a refit).
  /// Pass the GP the cache was built on (only new rows are appended); a new dimension: UsageError.
  void sync(const GaussianProcess& gp);
  /// Reserves room for n observations.
  void reserve(Eigen::Index n);

  /// The arm set X (K × d).
  const Eigen::MatrixXd& arms() const { return arms_; }
  /// The number of arms K.
  Eigen::Index num_arms() const { return arms_.rows(); }
  /// Posterior mean at each arm.
  const Eigen::VectorXd& mean() const { return mean_; }
  /// Latent posterior variance at each arm (clamped at 0 against round-off).
  const Eigen::VectorXd& latent_variance() const { return var_; }
  /// Observations folded in so far.
  Eigen::Index size() const { return n_; }
  /// About the bytes one update streams: V read (K·n doubles), its new column, μ and σ²
  /// (benchmarks).
  std::size_t bytes_per_update() const;

 private:
  void rebuild(const GaussianProcess& gp);
  void append(const GaussianProcess& gp, Eigen::Index i);

  Eigen::MatrixXd arms_;
  Eigen::MatrixXd V_;  // K × capacity
  Eigen::VectorXd mean_;
  Eigen::VectorXd var_;
  Eigen::VectorXd scratch_;
  Eigen::Index n_ = 0;
  std::uint64_t generation_ = 0;
};

}  // namespace maxinfo::gp
