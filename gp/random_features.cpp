#include "maxinfo/gp/random_features.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "maxinfo/core/error.hpp"

namespace maxinfo::gp {
namespace {

// Degrees of freedom 2ν of the Student-t spectral density; 0 for the Gaussian (RBF) one.
int student_dof(KernelType type) {
  switch (type) {
    case KernelType::rbf:
      return 0;
    case KernelType::matern12:
      return 1;
    case KernelType::matern32:
      return 3;
    case KernelType::matern52:
      return 5;
  }
  return 0;
}

}  // namespace

RandomFourierFeatures::RandomFourierFeatures(const Kernel& kernel, int num_features, core::Rng& rng)
    : kernel_(kernel), amplitude_(0.0) {
  if (num_features < 1) {
    throw UsageError("random Fourier features: num_features must be >= 1, got " +
                     std::to_string(num_features));
  }
  const int d = kernel_.dim();
  const int dof = student_dof(kernel_.type());
  const Eigen::VectorXd& ls = kernel_.lengthscales();
  frequencies_.resize(num_features, d);
  phases_.resize(num_features);
  for (int j = 0; j < num_features; ++j) {
    for (int k = 0; k < d; ++k) frequencies_(j, k) = core::standard_normal(rng) / ls[k];
    if (dof > 0) {
      // χ²_{2ν} as a sum of 2ν squared standard normals (2ν is an integer for ν ∈ {½, 3/2, 5/2}).
      double u = 0.0;
      for (int i = 0; i < dof; ++i) {
        const double z = core::standard_normal(rng);
        u += z * z;
      }
      // u = 0 has probability zero but would divide by zero: it needs dof exact zeros.
      if (!(u > 0.0)) u = 1e-300;
      frequencies_.row(j) *= std::sqrt(static_cast<double>(dof) / u);
    }
    phases_[j] = 2.0 * std::numbers::pi * core::uniform01(rng);
  }
  amplitude_ = std::sqrt(2.0 * kernel_.outputscale() / num_features);
}

void RandomFourierFeatures::check_point(const Eigen::Ref<const Eigen::VectorXd>& x,
                                        const char* where) const {
  if (x.size() != dim()) {
    throw UsageError(std::string("random Fourier features ") + where + ": point of dimension " +
                     std::to_string(x.size()) + ", features of dimension " + std::to_string(dim()));
  }
  if (!x.allFinite())
    throw UsageError(std::string("random Fourier features ") + where + ": x contains NaN or Inf");
}

Eigen::VectorXd RandomFourierFeatures::features(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  check_point(x, "features");
  return amplitude_ * (frequencies_ * x + phases_).array().cos().matrix();
}

Eigen::MatrixXd RandomFourierFeatures::feature_matrix(const Eigen::MatrixXd& X) const {
  if (X.cols() != dim()) {
    throw UsageError("random Fourier features feature_matrix: points of dimension " +
                     std::to_string(X.cols()) + ", features of dimension " + std::to_string(dim()));
  }
  Eigen::MatrixXd P = X * frequencies_.transpose();  // n × M
  P.rowwise() += phases_.transpose();
  return amplitude_ * P.array().cos().matrix();
}

Eigen::MatrixXd RandomFourierFeatures::jacobian(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  check_point(x, "jacobian");
  // ∂/∂x of a cos(ωᵀx + b) is −a sin(ωᵀx + b) ω.
  const Eigen::VectorXd s = -amplitude_ * (frequencies_ * x + phases_).array().sin().matrix();
  return frequencies_.transpose() * s.asDiagonal();
}

double RandomFourierFeatures::weighted_sum(const Eigen::Ref<const Eigen::VectorXd>& x,
                                           const Eigen::Ref<const Eigen::VectorXd>& w,
                                           Eigen::VectorXd* grad) const {
  check_point(x, "weighted_sum");
  if (w.size() != num_features()) {
    throw UsageError("random Fourier features weighted_sum: " + std::to_string(w.size()) +
                     " weights for " + std::to_string(num_features()) + " features");
  }
  const Eigen::ArrayXd arg = (frequencies_ * x + phases_).array();
  const double value = amplitude_ * (arg.cos() * w.array()).sum();
  if (grad != nullptr) {
    const Eigen::VectorXd s = (arg.sin() * w.array()).matrix();
    *grad = -amplitude_ * (frequencies_.transpose() * s);
  }
  return value;
}

}  // namespace maxinfo::gp
