#include "maxinfo/gp/information_gain.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "maxinfo/core/error.hpp"
#include "maxinfo/gp/gaussian_process.hpp"
#include "maxinfo/gp/posterior_cache.hpp"

namespace maxinfo::gp {
double set_information_gain(const Kernel& kernel, double noise_variance, const Eigen::MatrixXd& A) {
  require_noise_variance(noise_variance, "information gain");
  if (A.rows() == 0) return 0.0;
  if (!A.allFinite()) throw UsageError("information gain: points contain NaN or Inf");
  Eigen::MatrixXd M = kernel.matrix(A) / noise_variance;
  M.diagonal().array() += 1.0;
  Eigen::LLT<Eigen::MatrixXd> llt(M);
  if (llt.info() != Eigen::Success) throw Error("information gain: I + K/σ² not positive definite");
  return llt.matrixLLT().diagonal().array().log().sum();  // ½ log det = Σ log L_ii
}

std::vector<double> cumulative_information_gain(const Kernel& kernel, double noise_variance,
                                                const Eigen::MatrixXd& X) {
  require_noise_variance(noise_variance, "information gain");
  GaussianProcess gp(kernel, noise_variance);
  gp.reserve(X.rows());
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(X.rows()));
  double total = 0.0;
  for (Eigen::Index t = 0; t < X.rows(); ++t) {
    const double var = gp.predict(X.row(t)).latent_variance[0];
    total += core::gaussian_information_gain(var, noise_variance);
    out.push_back(total);
    gp.add(X.row(t).transpose(), 0.0);  // the gain does not depend on y
  }
  return out;
}

double GreedyGain::upper_bound(std::size_t t) const {
  return gain.at(t - 1) / (1.0 - 1.0 / std::numbers::e);
}

GreedyGain greedy_information_gain(const Kernel& kernel, double noise_variance,
                                   const Eigen::MatrixXd& candidates, int T) {
  require_noise_variance(noise_variance, "information gain");
  if (candidates.rows() == 0)
    throw UsageError("greedy information gain: the candidate set is empty");
  if (T < 1) throw UsageError("greedy information gain: T must be >= 1, got " + std::to_string(T));
  GaussianProcess gp(kernel, noise_variance);
  gp.reserve(T);
  PosteriorCache cache(gp, candidates);
  cache.reserve(T);
  GreedyGain out;
  double total = 0.0;
  for (int t = 0; t < T; ++t) {
    Eigen::Index best = 0;
    const double var = cache.latent_variance().maxCoeff(&best);
    total += core::gaussian_information_gain(var, noise_variance);
    out.chosen.push_back(best);
    out.gain.push_back(total);
    gp.add(candidates.row(best).transpose(), 0.0);
    cache.sync(gp);
  }
  return out;
}

}  // namespace maxinfo::gp
