#include "maxinfo/gp/pathwise_sample.hpp"

#include <cmath>
#include <string>

#include "maxinfo/core/error.hpp"

namespace maxinfo::gp {
namespace {

// Features drawn for other hyperparameters (say, before a refit) give a draw from the wrong
// prior, so the sample refuses them rather than silently mixing two kernels.
void require_same_kernel(const Kernel& gp_kernel, const Kernel& feature_kernel) {
  const bool same = gp_kernel.type() == feature_kernel.type() &&
                    gp_kernel.dim() == feature_kernel.dim() &&
                    gp_kernel.lengthscales() == feature_kernel.lengthscales() &&
                    gp_kernel.outputscale() == feature_kernel.outputscale();
  if (!same) {
    throw UsageError("pathwise sample: the random features were drawn for " +
                     feature_kernel.describe() + " but the GP's kernel is " + gp_kernel.describe() +
                     "; draw new features after changing hyperparameters");
  }
}

}  // namespace

PathwiseSample::PathwiseSample(const GaussianProcess& gp,
                               const RandomFourierFeatures& prior_features, core::Rng& rng)
    : features_(prior_features),
      kernel_(gp.kernel()),
      X_(gp.inputs()),
      prior_mean_(gp.prior_mean()) {
  require_same_kernel(gp.kernel(), prior_features.kernel());
  const int M = features_.num_features();
  const Eigen::Index n = gp.size();
  w_.resize(M);
  for (int j = 0; j < M; ++j) w_[j] = core::standard_normal(rng);
  v_.resize(n);
  if (n == 0) return;
  // r = y − m − f₀(X_n) − ε: the residual of the data against the prior draw plus fresh noise.
  // Row by row rather than through the n × M feature matrix: same O(nMd), no large temporary.
  const Eigen::Ref<const Eigen::VectorXd> y = gp.targets();
  const Eigen::Ref<const Eigen::VectorXd> jitter = gp.jitter();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double f0 = features_.weighted_sum(X_.row(i).transpose(), w_, nullptr);
    const double eps = std::sqrt(gp.noise_variance() + jitter[i]) * core::standard_normal(rng);
    v_[i] = y[i] - prior_mean_ - f0 - eps;
  }
  const Eigen::Ref<const Eigen::MatrixXd> L = gp.cholesky();
  L.triangularView<Eigen::Lower>().solveInPlace(v_);
  L.triangularView<Eigen::Lower>().adjoint().solveInPlace(v_);
}

double PathwiseSample::value(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  return value_and_gradient(x, nullptr);
}

double PathwiseSample::value_and_gradient(const Eigen::Ref<const Eigen::VectorXd>& x,
                                          Eigen::VectorXd* grad) const {
  // weighted_sum checks x's dimension and finiteness for the whole sample.
  double f = prior_mean_ + features_.weighted_sum(x, w_, grad);
  if (v_.size() == 0) return f;
  Eigen::VectorXd k(v_.size());
  kernel_.column(X_, x, k);
  f += k.dot(v_);
  if (grad != nullptr) {
    Eigen::MatrixXd J;
    kernel_.input_gradient(x, X_, J);
    grad->noalias() += J * v_;
  }
  return f;
}

}  // namespace maxinfo::gp
