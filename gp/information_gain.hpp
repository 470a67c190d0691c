// Information gain of GP observations: one point, a set, a sequence (chain rule), greedy γ_T.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "maxinfo/core/information_gain.hpp"
#include "maxinfo/gp/kernel.hpp"

namespace maxinfo::gp {

/// I(y_A; f) = ½ log det(I + σ_n⁻² K_A) for the rows of A (prior gain of observing the set).
/// Throws UsageError on bad noise or non-finite points, Error if the matrix is not PD; 0 if empty.
double set_information_gain(const Kernel& kernel, double noise_variance, const Eigen::MatrixXd& A);

/// Running sums Σ_{t≤s} ½ log(1 + σ²_{t−1}(x_t)/σ_n²) for s = 1..T over the rows of X, with one
/// incremental GP (O(T³) total); by the chain rule the last entry equals set_information_gain.
std::vector<double> cumulative_information_gain(const Kernel& kernel, double noise_variance,
                                                const Eigen::MatrixXd& X);

/// The greedy max-variance sequence over a candidate set and the bounds it gives on γ_t.
struct GreedyGain {
  std::vector<Eigen::Index> chosen;  // candidate index picked at each step
  std::vector<double> gain;          // cumulative gain G_t of the greedy set, t = 1..T
  /// γ_t lies in [G_t, G_t / (1 − 1/e)] by submodularity (Nemhauser et al. 1978).
  double lower_bound(std::size_t t) const { return gain.at(t - 1); }
  /// G_t / (1 − 1/e); t in [1, T] (else std::out_of_range, as lower_bound).
  double upper_bound(std::size_t t) const;
};

/// Greedily picks T candidates by maximum posterior variance (= maximum gain), O(T·n·K) with a
/// PosteriorCache. Throws UsageError on an empty candidate set, T < 1 or bad noise.
GreedyGain greedy_information_gain(const Kernel& kernel, double noise_variance,
                                   const Eigen::MatrixXd& candidates, int T);

}  // namespace maxinfo::gp
