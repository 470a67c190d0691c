#include "maxinfo/gp/gaussian_process.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/rng.hpp"

namespace maxinfo::gp {

void require_noise_variance(double noise_variance, const std::string& context) {
  if (!(noise_variance > 0.0) || !std::isfinite(noise_variance)) {
    std::ostringstream msg;
    msg << context << ": noise variance must be positive and finite, got " << noise_variance;
    throw UsageError(msg.str());
  }
}

double posterior_mean_reach(double outputscale, double noise_variance, double n,
                            double residual_sum_sq) {
  return outputscale * std::sqrt(n) * std::sqrt(residual_sum_sq) / noise_variance;
}

namespace {

// A pivot this small relative to the diagonal is round-off, not information.
bool pivot_ok(double d2, double diag) {
  return std::isfinite(d2) && d2 > 1e-14 * diag;
}

}  // namespace

GaussianProcess::GaussianProcess(Kernel kernel, double noise_variance, double prior_mean)
    : kernel_(std::move(kernel)), noise_variance_(noise_variance), prior_mean_(prior_mean) {
  require_noise_variance(noise_variance_, "GP");
  if (!std::isfinite(prior_mean_)) throw UsageError("GP prior mean must be finite");
  grow(16);
}

GaussianProcess::GaussianProcess(const Hyperparameters& hp)
    : GaussianProcess(hp.kernel, hp.noise_variance, hp.prior_mean) {}

void GaussianProcess::grow(Eigen::Index capacity) {
  if (capacity <= X_.rows()) return;
  Eigen::MatrixXd X(capacity, kernel_.dim());
  Eigen::VectorXd y(capacity), w(capacity), jitter(capacity);
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(capacity, capacity);  // upper triangle stays 0
  if (n_ > 0) {
    X.topRows(n_) = X_.topRows(n_);
    y.head(n_) = y_.head(n_);
    w.head(n_) = w_.head(n_);
    jitter.head(n_) = jitter_.head(n_);
    L.topLeftCorner(n_, n_) = L_.topLeftCorner(n_, n_);
  }
  X_.swap(X);
  y_.swap(y);
  w_.swap(w);
  jitter_.swap(jitter);
  L_.swap(L);
}

void GaussianProcess::reserve(Eigen::Index n) {
  grow(n);
}

void GaussianProcess::check_point(const Eigen::Ref<const Eigen::VectorXd>& x, double y) const {
  if (x.size() != kernel_.dim()) {
    throw UsageError("GP of dimension " + std::to_string(kernel_.dim()) +
                     " got a point of dimension " + std::to_string(x.size()));
  }
  if (!x.allFinite()) throw UsageError("GP input x contains NaN or Inf");
  if (!std::isfinite(y)) throw UsageError("GP observation y is NaN or Inf");
}

void GaussianProcess::add(const Eigen::Ref<const Eigen::VectorXd>& x, double y) {
  check_point(x, y);
  {
    // refused before anything changes: an observation whose posterior could leave the doubles
    const double r = y - prior_mean_;
    const double sum_sq = (y_.head(n_).array() - prior_mean_).square().sum() + r * r;
    const double reach = posterior_mean_reach(kernel_.diagonal(), noise_variance_,
                                              static_cast<double>(n_ + 1), sum_sq);
    if (!(reach <= kMaxPosteriorReach)) {
      std::ostringstream msg;
      msg << "GP add: observation " << n_ + 1 << ", y = " << y
          << ", overflows the posterior: its mean can reach m + s^2 sqrt(n) |y - m| / noise = "
          << reach << " with m = " << prior_mean_ << ", s^2 = " << kernel_.diagonal()
          << ", noise = " << noise_variance_ << " (at most " << kMaxPosteriorReach
          << "); rescale the observations";
      throw Error(msg.str());
    }
  }
  if (n_ == X_.rows()) grow(2 * X_.rows());
  const Eigen::Index n = n_;
  X_.row(n) = x.transpose();
  y_[n] = y;
  // New row of L: l = L⁻¹ k(X, x), pivot d = sqrt(k(x,x) + σ² − lᵀl).
  auto l = L_.row(n).head(n).transpose();
  if (n > 0) {
    Eigen::VectorXd k(n);
    kernel_.column(X_.topRows(n), x, k);
    L_.topLeftCorner(n, n).triangularView<Eigen::Lower>().solveInPlace(k);
    l = k;
  }
  const double diag = kernel_.diagonal() + noise_variance_;
  const double ll = n > 0 ? l.squaredNorm() : 0.0;
  double jitter = 0.0;
  double d2 = diag - ll;
  if (!pivot_ok(d2, diag)) {
    for (jitter = kMinJitter; jitter <= kMaxJitter * 1.0000001; jitter *= 10.0) {
      d2 = diag + jitter - ll;
      if (pivot_ok(d2, diag)) break;
    }
    if (!pivot_ok(d2, diag)) {
      X_.row(n).setZero();
      throw Error("GP add: Cholesky pivot not positive even with jitter 1e-4 (observation " +
                  std::to_string(n + 1) + ")");
    }
    ++jitter_events_;
  }
  const double d = std::sqrt(d2);
  L_(n, n) = d;
  jitter_[n] = jitter;
  w_[n] = (y - prior_mean_ - (n > 0 ? l.dot(w_.head(n)) : 0.0)) / d;
  ++n_;
}

void GaussianProcess::fit(const Eigen::MatrixXd& X, const Eigen::VectorXd& y) {
  if (X.rows() != y.size()) {
    throw UsageError("GP fit: " + std::to_string(X.rows()) + " inputs but " +
                     std::to_string(y.size()) + " targets");
  }
  if (X.cols() != kernel_.dim()) {
    throw UsageError("GP of dimension " + std::to_string(kernel_.dim()) +
                     " got inputs of dimension " + std::to_string(X.cols()));
  }
  if (!X.allFinite()) throw UsageError("GP fit: inputs contain NaN or Inf");
  if (!y.allFinite()) throw UsageError("GP fit: targets contain NaN or Inf");
  n_ = 0;
  grow(std::max<Eigen::Index>(X.rows(), 16));
  n_ = X.rows();
  X_.topRows(n_) = X;
  y_.head(n_) = y;
  refactor();
}

void GaussianProcess::set_hyperparameters(const Hyperparameters& hp) {
  if (hp.kernel.dim() != kernel_.dim()) {
    throw UsageError("GP hyperparameters: kernel dimension " + std::to_string(hp.kernel.dim()) +
                     " does not match the GP's " + std::to_string(kernel_.dim()));
  }
  require_noise_variance(hp.noise_variance, "GP");
  kernel_ = hp.kernel;
  noise_variance_ = hp.noise_variance;
  prior_mean_ = hp.prior_mean;
  refactor();
}

void GaussianProcess::refactor() {
  ++generation_;
  jitter_.head(n_).setZero();
  if (n_ == 0) return;
  Eigen::MatrixXd K;
  const double diag = kernel_.diagonal() + noise_variance_;
  double jitter = 0.0;
  for (;;) {
    kernel_.lower_matrix(X_.topRows(n_), K);
    K.diagonal().array() += noise_variance_ + jitter;
    const Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>, Eigen::Lower> llt(K);  // in place
    const bool ok =
        llt.info() == Eigen::Success && (K.diagonal().array().square() > 1e-14 * diag).all();
    if (ok) {
      L_.topLeftCorner(n_, n_).triangularView<Eigen::Lower>() = K;
      break;
    }
    jitter = jitter == 0.0 ? kMinJitter : jitter * 10.0;
    if (jitter > kMaxJitter * 1.0000001) {
      throw Error("GP fit: kernel matrix not positive definite even with jitter 1e-4");
    }
  }
  if (jitter > 0.0) {
    jitter_.head(n_).setConstant(jitter);
    jitter_events_ += static_cast<int>(n_);
  }
  w_.head(n_) = y_.head(n_).array() - prior_mean_;
  L_.topLeftCorner(n_, n_).triangularView<Eigen::Lower>().solveInPlace(w_.head(n_));
}

Eigen::VectorXd GaussianProcess::alpha() const {
  Eigen::VectorXd a = w_.head(n_);
  cholesky().triangularView<Eigen::Lower>().adjoint().solveInPlace(a);
  return a;
}

Prediction GaussianProcess::predict(const Eigen::MatrixXd& Xs) const {
  if (Xs.cols() != kernel_.dim()) {
    throw UsageError("GP predict: points of dimension " + std::to_string(Xs.cols()) +
                     ", GP dimension " + std::to_string(kernel_.dim()));
  }
  if (!Xs.allFinite()) throw UsageError("GP predict: points contain NaN or Inf");
  const Eigen::Index m = Xs.rows();
  Prediction p;
  p.mean = Eigen::VectorXd::Constant(m, prior_mean_);
  p.latent_variance = Eigen::VectorXd::Constant(m, kernel_.diagonal());
  if (n_ > 0) {
    Eigen::MatrixXd V = kernel_.matrix(inputs(), Xs);
    cholesky().triangularView<Eigen::Lower>().solveInPlace(V);
    p.mean.noalias() += V.transpose() * whitened_targets();
    p.latent_variance -= V.colwise().squaredNorm().transpose();
  }
  p.latent_variance = p.latent_variance.cwiseMax(0.0);  // round-off can dip below 0
  p.predictive_variance = p.latent_variance.array() + noise_variance_;
  return p;
}

PointPosterior GaussianProcess::predict_point(const Eigen::Ref<const Eigen::VectorXd>& x,
                                              bool want_gradient) const {
  if (x.size() != kernel_.dim()) {
    throw UsageError("GP predict_point: point of dimension " + std::to_string(x.size()) +
                     ", GP dimension " + std::to_string(kernel_.dim()));
  }
  if (!x.allFinite()) throw UsageError("GP predict_point: x contains NaN or Inf");
  const int d = kernel_.dim();
  PointPosterior p;
  p.mean = prior_mean_;
  p.latent_variance = kernel_.diagonal();
  if (want_gradient) {
    p.mean_gradient = Eigen::VectorXd::Zero(d);
    p.variance_gradient = Eigen::VectorXd::Zero(d);
  }
  if (n_ == 0) return p;
  const Eigen::MatrixXd X = inputs();
  Eigen::VectorXd v(n_);
  kernel_.column(X, x, v);
  // Keep the Ref alive: a triangular view of the temporary cholesky() would dangle.
  const Eigen::Ref<const Eigen::MatrixXd> chol = cholesky();
  const auto L = chol.triangularView<Eigen::Lower>();
  L.solveInPlace(v);  // v = L⁻¹ k
  p.mean += v.dot(whitened_targets());
  p.latent_variance = std::max(p.latent_variance - v.squaredNorm(), 0.0);
  if (want_gradient) {
    Eigen::MatrixXd J;
    kernel_.input_gradient(x, X, J);
    // μ = m + kᵀ α with α = L⁻ᵀ w; σ² = s² − kᵀ (K + σ_n² I)⁻¹ k, and ∂k(x, x)/∂x = 0 here.
    p.mean_gradient.noalias() = J * alpha();
    L.adjoint().solveInPlace(v);  // now v = L⁻ᵀ L⁻¹ k
    p.variance_gradient.noalias() = -2.0 * (J * v);
  }
  return p;
}

Eigen::MatrixXd GaussianProcess::posterior_covariance(const Eigen::MatrixXd& Xs) const {
  if (Xs.cols() != kernel_.dim()) {
    throw UsageError("GP posterior_covariance: points of dimension " + std::to_string(Xs.cols()) +
                     ", GP dimension " + std::to_string(kernel_.dim()));
  }
  Eigen::MatrixXd S = kernel_.matrix(Xs);
  if (n_ > 0) {
    Eigen::MatrixXd V = kernel_.matrix(inputs(), Xs);
    cholesky().triangularView<Eigen::Lower>().solveInPlace(V);
    S.noalias() -= V.transpose() * V;
  }
  return 0.5 * (S + S.transpose());
}

Eigen::MatrixXd GaussianProcess::sample(const Eigen::MatrixXd& Xs, int num_samples,
                                        std::mt19937_64& rng) const {
  if (num_samples < 1) throw UsageError("GP sample: num_samples must be >= 1");
  const Eigen::MatrixXd S = posterior_covariance(Xs);
  const Eigen::VectorXd mean = predict(Xs).mean;
  const Eigen::Index m = Xs.rows();
  // Posterior covariances are often numerically singular: escalate jitter relative to the scale.
  const double scale = std::max(S.diagonal().maxCoeff(), 1e-300);
  Eigen::MatrixXd Ls;
  for (double jitter = 0.0;; jitter = jitter == 0.0 ? 1e-12 * scale : jitter * 10.0) {
    if (jitter > 1e-4 * scale)
      throw Error("GP sample: posterior covariance not positive semidefinite");
    Eigen::LLT<Eigen::MatrixXd> llt(S + jitter * Eigen::MatrixXd::Identity(m, m));
    if (llt.info() == Eigen::Success) {
      Ls = llt.matrixL();
      break;
    }
  }
  Eigen::MatrixXd Z(m, num_samples);
  for (Eigen::Index j = 0; j < num_samples; ++j)
    for (Eigen::Index i = 0; i < m; ++i) Z(i, j) = core::standard_normal(rng);
  Eigen::MatrixXd F = Ls * Z;
  F.colwise() += mean;
  return F;
}

double GaussianProcess::log_marginal_likelihood() const {
  if (n_ == 0) return 0.0;
  return -0.5 * whitened_targets().squaredNorm() - cholesky().diagonal().array().log().sum() -
         0.5 * static_cast<double>(n_) * std::log(2.0 * std::numbers::pi);
}

}  // namespace maxinfo::gp
