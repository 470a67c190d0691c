#include "maxinfo/gp/posterior_cache.hpp"

#include "maxinfo/core/error.hpp"

namespace maxinfo::gp {

PosteriorCache::PosteriorCache(const GaussianProcess& gp, Eigen::MatrixXd arms)
    : arms_(std::move(arms)) {
  if (arms_.rows() == 0) throw UsageError("posterior cache: the arm set is empty");
  if (arms_.cols() != gp.dim()) {
    throw UsageError("posterior cache: arms of dimension " + std::to_string(arms_.cols()) +
                     ", GP dimension " + std::to_string(gp.dim()));
  }
  if (!arms_.allFinite()) throw UsageError("posterior cache: arm coordinates contain NaN or Inf");
  scratch_.resize(arms_.rows());
  rebuild(gp);
}

void PosteriorCache::reserve(Eigen::Index n) {
  if (n <= V_.cols()) return;
  Eigen::MatrixXd V(arms_.rows(), n);
  if (n_ > 0) V.leftCols(n_) = V_.leftCols(n_);
  V_.swap(V);
}

void PosteriorCache::rebuild(const GaussianProcess& gp) {
  generation_ = gp.generation();
  n_ = 0;  // nothing of the old V is kept
  reserve(std::max<Eigen::Index>(gp.size(), 16));
  n_ = gp.size();
  mean_ = Eigen::VectorXd::Constant(num_arms(), gp.prior_mean());
  var_ = Eigen::VectorXd::Constant(num_arms(), gp.kernel().diagonal());
  if (n_ == 0) return;
  // Vᵀ = L⁻¹ K(X_n, X): solve once, store transposed so each observation is a column.
  Eigen::MatrixXd Vt = gp.kernel().matrix(gp.inputs(), arms_);
  gp.cholesky().triangularView<Eigen::Lower>().solveInPlace(Vt);
  V_.leftCols(n_) = Vt.transpose();
  mean_.noalias() += V_.leftCols(n_) * gp.whitened_targets();
  var_ -= V_.leftCols(n_).rowwise().squaredNorm();
  var_ = var_.cwiseMax(0.0);
}

void PosteriorCache::append(const GaussianProcess& gp, Eigen::Index i) {
  if (i == V_.cols()) reserve(2 * V_.cols());
  // v = (k(X, x_i) − V l) / d with [lᵀ d] the i-th row of L.
  gp.kernel().column(arms_, gp.inputs().row(i).transpose(), scratch_);
  const Eigen::Ref<const Eigen::MatrixXd> L = gp.cholesky();
  const auto Lrow = L.row(i);
  if (i > 0) scratch_.noalias() -= V_.leftCols(i) * Lrow.head(i).transpose();
  scratch_ /= Lrow(i);
  V_.col(i) = scratch_;
  mean_ += gp.whitened_targets()[i] * scratch_;
  var_ = (var_ - scratch_.cwiseAbs2()).cwiseMax(0.0);
}

void PosteriorCache::sync(const GaussianProcess& gp) {
  if (gp.dim() != arms_.cols()) throw UsageError("posterior cache: GP dimension changed");
  if (gp.generation() != generation_ || gp.size() < n_) {
    rebuild(gp);
    return;
  }
  for (Eigen::Index i = n_; i < gp.size(); ++i) append(gp, i);
  n_ = gp.size();
}

std::size_t PosteriorCache::bytes_per_update() const {
  // Reads K·n doubles of V, writes K doubles of v, reads and writes μ and σ².
  const auto K = static_cast<std::size_t>(num_arms());
  return sizeof(double) * K * (static_cast<std::size_t>(n_) + 1 + 4);
}

}  // namespace maxinfo::gp
