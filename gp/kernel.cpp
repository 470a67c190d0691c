#include "maxinfo/gp/kernel.hpp"

#include <cmath>
#include <sstream>

#include "maxinfo/core/error.hpp"

namespace maxinfo::gp {
namespace {

constexpr double kSqrt3 = 1.7320508075688772;
constexpr double kSqrt5 = 2.2360679774997896;

void require_positive(const char* what, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    std::ostringstream msg;
    msg << "kernel " << what << " must be positive and finite, got " << v;
    throw UsageError(msg.str());
  }
}

}  // namespace

KernelType parse_kernel_type(const std::string& name) {
  if (name == "rbf" || name == "se") return KernelType::rbf;
  if (name == "matern12") return KernelType::matern12;
  if (name == "matern32") return KernelType::matern32;
  if (name == "matern52") return KernelType::matern52;
  throw UsageError("unknown kernel '" + name +
                   "'; valid kernels: rbf, matern12, matern32, matern52");
}

std::string kernel_type_name(KernelType type) {
  switch (type) {
    case KernelType::rbf:
      return "rbf";
    case KernelType::matern12:
      return "matern12";
    case KernelType::matern32:
      return "matern32";
    case KernelType::matern52:
      return "matern52";
  }
  return "unknown";
}

std::vector<std::string> kernel_type_names() {
  return {"rbf", "matern12", "matern32", "matern52"};
}

Kernel::Kernel(KernelType type, Eigen::VectorXd lengthscales, double outputscale)
    : type_(type), lengthscales_(std::move(lengthscales)), outputscale_(outputscale) {
  if (lengthscales_.size() == 0)
    throw UsageError("kernel needs at least one lengthscale (dimension >= 1)");
  for (Eigen::Index k = 0; k < lengthscales_.size(); ++k)
    require_positive("lengthscale", lengthscales_[k]);
  require_positive("outputscale", outputscale_);
  inv_lengthscales_ = lengthscales_.cwiseInverse();
}

Kernel Kernel::isotropic(KernelType type, int dim, double lengthscale, double outputscale) {
  if (dim < 1) throw UsageError("kernel dimension must be >= 1, got " + std::to_string(dim));
  return Kernel(type, Eigen::VectorXd::Constant(dim, lengthscale), outputscale);
}

Eigen::VectorXd Kernel::log_params() const {
  Eigen::VectorXd p(num_params());
  p.head(dim()) = lengthscales_.array().log();
  p[dim()] = std::log(outputscale_);
  return p;
}

void Kernel::set_log_params(const Eigen::VectorXd& log_params) {
  if (log_params.size() != num_params()) {
    throw UsageError("kernel expects " + std::to_string(num_params()) + " log-parameters, got " +
                     std::to_string(log_params.size()));
  }
  if (!log_params.allFinite()) throw UsageError("kernel log-parameters must be finite");
  lengthscales_ = log_params.head(dim()).array().exp();
  inv_lengthscales_ = lengthscales_.cwiseInverse();
  outputscale_ = std::exp(log_params[dim()]);
}

double Kernel::shape(double r2) const {
  switch (type_) {
    case KernelType::rbf:
      return std::exp(-0.5 * r2);
    case KernelType::matern12:
      return std::exp(-std::sqrt(r2));
    case KernelType::matern32: {
      const double a = kSqrt3 * std::sqrt(r2);
      return (1.0 + a) * std::exp(-a);
    }
    case KernelType::matern52: {
      const double a = kSqrt5 * std::sqrt(r2);
      return (1.0 + a + a * a / 3.0) * std::exp(-a);
    }
  }
  return 0.0;
}

double Kernel::lengthscale_factor(double r2) const {
  switch (type_) {
    case KernelType::rbf:
      return std::exp(-0.5 * r2);
    case KernelType::matern12: {
      if (r2 <= 0.0) return 0.0;  // every (Δ_k/ℓ_k)² is 0 there, so the product is 0
      const double r = std::sqrt(r2);
      return std::exp(-r) / r;
    }
    case KernelType::matern32:
      return 3.0 * std::exp(-kSqrt3 * std::sqrt(r2));
    case KernelType::matern52: {
      const double a = kSqrt5 * std::sqrt(r2);
      return (5.0 / 3.0) * (1.0 + a) * std::exp(-a);
    }
  }
  return 0.0;
}

double Kernel::operator()(const Eigen::Ref<const Eigen::VectorXd>& x,
                          const Eigen::Ref<const Eigen::VectorXd>& y) const {
  if (x.size() != dim() || y.size() != dim()) {
    throw UsageError("kernel of dimension " + std::to_string(dim()) + " got points of dimension " +
                     std::to_string(x.size()) + " and " + std::to_string(y.size()));
  }
  const double r2 = ((x - y).cwiseProduct(inv_lengthscales_)).squaredNorm();
  return outputscale_ * shape(r2);
}

Eigen::MatrixXd Kernel::matrix(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) const {
  if (A.cols() != dim() || B.cols() != dim()) {
    throw UsageError("kernel of dimension " + std::to_string(dim()) +
                     " got point sets of dimension " + std::to_string(A.cols()) + " and " +
                     std::to_string(B.cols()));
  }
  // Scaled, transposed copies so that each point's coordinates are contiguous.
  const Eigen::MatrixXd As = (A * inv_lengthscales_.asDiagonal()).transpose();
  const Eigen::MatrixXd Bs = (B * inv_lengthscales_.asDiagonal()).transpose();
  Eigen::MatrixXd K(A.rows(), B.rows());
  for (Eigen::Index j = 0; j < Bs.cols(); ++j) {
    for (Eigen::Index i = 0; i < As.cols(); ++i) {
      K(i, j) = outputscale_ * shape((As.col(i) - Bs.col(j)).squaredNorm());
    }
  }
  return K;
}

void Kernel::lower_matrix(const Eigen::MatrixXd& A, Eigen::MatrixXd& out) const {
  if (A.cols() != dim()) {
    throw UsageError("kernel of dimension " + std::to_string(dim()) + " got points of dimension " +
                     std::to_string(A.cols()));
  }
  const Eigen::MatrixXd As = (A * inv_lengthscales_.asDiagonal()).transpose();
  const Eigen::Index n = A.rows();
  if (out.rows() != n || out.cols() != n) out.resize(n, n);
  // Column by column down the lower triangle: contiguous writes in column-major storage.
  for (Eigen::Index j = 0; j < n; ++j) {
    out(j, j) = outputscale_;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      out(i, j) = outputscale_ * shape((As.col(i) - As.col(j)).squaredNorm());
    }
  }
}

Eigen::MatrixXd Kernel::matrix(const Eigen::MatrixXd& A) const {
  Eigen::MatrixXd K;
  lower_matrix(A, K);
  K.triangularView<Eigen::StrictlyUpper>() = K.transpose();
  return K;
}

void Kernel::column(const Eigen::MatrixXd& A, const Eigen::Ref<const Eigen::VectorXd>& x,
                    Eigen::Ref<Eigen::VectorXd> out) const {
  if (A.cols() != dim() || x.size() != dim() || out.size() != A.rows()) {
    throw UsageError("kernel column: dimension mismatch (kernel " + std::to_string(dim()) +
                     ", points " + std::to_string(A.cols()) + ", x " + std::to_string(x.size()) +
                     ")");
  }
  const Eigen::Index n = A.rows();
  const int d = dim();
  if (d == 1) {
    const double s = inv_lengthscales_[0];
    for (Eigen::Index i = 0; i < n; ++i) {
      const double u = (A(i, 0) - x[0]) * s;
      out[i] = outputscale_ * shape(u * u);
    }
    return;
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    double r2 = 0.0;
    for (int k = 0; k < d; ++k) {
      const double u = (A(i, k) - x[k]) * inv_lengthscales_[k];
      r2 += u * u;
    }
    out[i] = outputscale_ * shape(r2);
  }
}

void Kernel::input_gradient(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::MatrixXd& A,
                            Eigen::MatrixXd& out) const {
  if (A.cols() != dim() || x.size() != dim()) {
    throw UsageError("kernel input_gradient: kernel of dimension " + std::to_string(dim()) +
                     " got x of dimension " + std::to_string(x.size()) +
                     " and points of dimension " + std::to_string(A.cols()));
  }
  const Eigen::Index n = A.rows();
  const int d = dim();
  if (out.rows() != d || out.cols() != n) out.resize(d, n);
  // ∂r²/∂x_k = 2 Δ_k / ℓ_k² and dk/dr² = −s² h(r) / 2, with Δ = x − A_i.
  for (Eigen::Index i = 0; i < n; ++i) {
    double r2 = 0.0;
    for (int k = 0; k < d; ++k) {
      const double u = (x[k] - A(i, k)) * inv_lengthscales_[k];
      r2 += u * u;
    }
    const double c = -outputscale_ * lengthscale_factor(r2);  // Matérn ½: h(0) = 0 by definition
    for (int k = 0; k < d; ++k)
      out(k, i) = c * (x[k] - A(i, k)) * inv_lengthscales_[k] * inv_lengthscales_[k];
  }
}

std::vector<Eigen::MatrixXd> Kernel::gradient_matrices(const Eigen::MatrixXd& X) const {
  const Eigen::Index n = X.rows();
  std::vector<Eigen::MatrixXd> grads(num_params(), Eigen::MatrixXd::Zero(n, n));
  const Eigen::MatrixXd Xs = (X * inv_lengthscales_.asDiagonal()).transpose();
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::VectorXd diff = Xs.col(i) - Xs.col(j);
      const double r2 = diff.squaredNorm();
      const double h = outputscale_ * lengthscale_factor(r2);
      for (int k = 0; k < dim(); ++k) grads[k](i, j) = h * diff[k] * diff[k];
      grads[dim()](i, j) = outputscale_ * shape(r2);
    }
  }
  return grads;
}

void Kernel::accumulate_gradient(const Eigen::MatrixXd& X, const Eigen::MatrixXd& W,
                                 Eigen::Ref<Eigen::VectorXd> grad) const {
  const Eigen::Index n = X.rows();
  if (W.rows() != n || W.cols() != n || grad.size() != num_params()) {
    throw UsageError("kernel gradient: size mismatch");
  }
  const Eigen::MatrixXd Xs = (X * inv_lengthscales_.asDiagonal()).transpose();
  const int d = dim();
  Eigen::VectorXd acc = Eigen::VectorXd::Zero(num_params());
  Eigen::VectorXd diff(d);
  for (Eigen::Index j = 0; j < n; ++j) {
    acc[d] += W(j, j) * outputscale_;  // diagonal: r = 0, only the outputscale term
    for (Eigen::Index i = j + 1; i < n; ++i) {
      diff = Xs.col(i) - Xs.col(j);
      const double r2 = diff.squaredNorm();
      const double w = 2.0 * W(i, j);  // the pair (i, j) and (j, i) at once, W symmetric
      const double h = w * outputscale_ * lengthscale_factor(r2);
      for (int k = 0; k < d; ++k) acc[k] += h * diff[k] * diff[k];
      acc[d] += w * outputscale_ * shape(r2);
    }
  }
  grad += acc;
}

std::string Kernel::describe() const {
  std::ostringstream s;
  s << kernel_type_name(type_) << "(lengthscales=[";
  for (int k = 0; k < dim(); ++k) s << (k ? ", " : "") << lengthscales_[k];
  s << "], outputscale=" << outputscale_ << ")";
  return s.str();
}

}  // namespace maxinfo::gp
