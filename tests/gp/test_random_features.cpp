#include "maxinfo/gp/random_features.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "maxinfo/core/error.hpp"
#include "test_helpers.hpp"

namespace maxinfo::gp {
namespace {

using ::testing::HasSubstr;

// Largest |φ(x)ᵀφ(x') − k(x, x')| over the pairs (rows of X1, X2): the features may come from a
// different ("wrong") kernel than the one compared against, to show the check discriminates.
double max_kernel_error(const RandomFourierFeatures& rff, const Kernel& k,
                        const Eigen::MatrixXd& X1, const Eigen::MatrixXd& X2) {
  const Eigen::MatrixXd P1 = rff.feature_matrix(X1), P2 = rff.feature_matrix(X2);
  double worst = 0.0;
  for (Eigen::Index i = 0; i < X1.rows(); ++i) {
    const double approx = P1.row(i).dot(P2.row(i));
    worst = std::max(worst, std::abs(approx - k(X1.row(i).transpose(), X2.row(i).transpose())));
  }
  return worst;
}

class RffKernel : public ::testing::Test {
 protected:
  static constexpr int kFeatures = 100000;
  static constexpr double kOutputscale = 1.5;
  // Each product 2s² cos(ωᵀx + b) cos(ωᵀx' + b) has variance at most 1.5 s⁴ (its mean square),
  // so the M-average has sd ≤ s² sqrt(2/M); 4 such sd is 0.027 here.
  static double tolerance() { return 4.0 * kOutputscale * std::sqrt(2.0 / kFeatures); }

  void SetUp() override {
    core::Rng rng = core::make_rng(21, {1});
    ls_ = Eigen::Vector2d(0.3, 0.6);
    // Pairs at scaled distances from 0 to about 3 lengthscales, plus x = x'.
    X1_ = testing::uniform_points(12, 2, rng);
    X2_ = X1_;
    for (Eigen::Index i = 1; i < X1_.rows(); ++i) {
      const double t = 0.25 * static_cast<double>(i);
      X2_.row(i) +=
          Eigen::RowVector2d(t * ls_[0] * std::cos(1.3 * i), t * ls_[1] * std::sin(1.3 * i));
    }
  }

  Eigen::VectorXd ls_;
  Eigen::MatrixXd X1_, X2_;
};

TEST_F(RffKernel, InnerProductsApproachTheKernelForEveryFamily) {
  for (const auto& name : kernel_type_names()) {
    const Kernel k(parse_kernel_type(name), ls_, kOutputscale);
    core::Rng rng = core::make_rng(22, {1});
    const RandomFourierFeatures rff(k, kFeatures, rng);
    EXPECT_LT(max_kernel_error(rff, k, X1_, X2_), tolerance()) << name;
  }
}

TEST_F(RffKernel, WrongSpectralDensitiesFailTheSameCheck) {
  for (const auto& name : kernel_type_names()) {
    const Kernel k(parse_kernel_type(name), ls_, kOutputscale);
    core::Rng rng = core::make_rng(22, {1});
    // Lengthscale doubled in the spectral density.
    const RandomFourierFeatures wide(Kernel(k.type(), 2.0 * ls_, kOutputscale), kFeatures, rng);
    EXPECT_GT(max_kernel_error(wide, k, X1_, X2_), tolerance()) << name;
  }
  // A Matérn kernel with Gaussian (RBF) frequencies, and with a neighbour's degrees of freedom.
  const std::pair<KernelType, KernelType> wrong[] = {{KernelType::matern12, KernelType::rbf},
                                                     {KernelType::matern52, KernelType::rbf},
                                                     {KernelType::matern12, KernelType::matern32},
                                                     {KernelType::matern52, KernelType::matern32}};
  for (const auto& [truth, used] : wrong) {
    const Kernel k(truth, ls_, kOutputscale);
    core::Rng rng = core::make_rng(22, {1});
    const RandomFourierFeatures rff(Kernel(used, ls_, kOutputscale), kFeatures, rng);
    EXPECT_GT(max_kernel_error(rff, k, X1_, X2_), tolerance())
        << kernel_type_name(truth) << " with " << kernel_type_name(used) << " frequencies";
  }
}

TEST(RandomFourierFeatures, GradientsMatchCentralDifferences) {
  core::Rng rng = core::make_rng(23, {1});
  Eigen::VectorXd ls(3);
  ls << 0.2, 0.5, 0.9;
  for (const auto& name : kernel_type_names()) {
    const RandomFourierFeatures rff(Kernel(parse_kernel_type(name), ls, 0.8), 300, rng);
    const Eigen::VectorXd w = testing::normals(300, rng);
    const Eigen::VectorXd x = testing::uniform_points(1, 3, rng).row(0).transpose();
    const Eigen::MatrixXd J = rff.jacobian(x);
    ASSERT_EQ(J.rows(), 3);
    ASSERT_EQ(J.cols(), 300);
    Eigen::VectorXd g;
    const double v = rff.weighted_sum(x, w, &g);
    EXPECT_NEAR(v, rff.features(x).dot(w), 1e-12) << name;
    EXPECT_NEAR(rff.weighted_sum(x, w, nullptr), v, 0.0);
    const double h = 1e-6;
    for (int c = 0; c < 3; ++c) {
      Eigen::VectorXd xp = x, xm = x;
      xp[c] += h;
      xm[c] -= h;
      const Eigen::VectorXd fd = (rff.features(xp) - rff.features(xm)) / (2 * h);
      for (int j = 0; j < 300; ++j)
        ASSERT_NEAR(J(c, j), fd[j], 1e-7 + 1e-5 * std::abs(fd[j])) << name << " " << c << " " << j;
      const double fd_sum =
          (rff.weighted_sum(xp, w, nullptr) - rff.weighted_sum(xm, w, nullptr)) / (2 * h);
      EXPECT_NEAR(g[c], fd_sum, 1e-7 + 1e-5 * std::abs(fd_sum)) << name;
    }
  }
}

TEST(RandomFourierFeatures, ReproducibleAndRowsMatchPointwise) {
  const Kernel k(KernelType::matern32, Eigen::Vector2d(0.4, 0.7), 1.2);
  core::Rng a = core::make_rng(24, {1}), b = core::make_rng(24, {1});
  const RandomFourierFeatures f1(k, 50, a), f2(k, 50, b);
  EXPECT_EQ(f1.frequencies(), f2.frequencies());
  EXPECT_EQ(f1.phases(), f2.phases());
  EXPECT_NEAR(f1.amplitude(), std::sqrt(2.0 * 1.2 / 50), 1e-15);
  EXPECT_GE(f1.phases().minCoeff(), 0.0);
  EXPECT_LT(f1.phases().maxCoeff(), 2.0 * std::numbers::pi);
  core::Rng rng = core::make_rng(25, {1});
  const Eigen::MatrixXd X = testing::uniform_points(4, 2, rng);
  const Eigen::MatrixXd P = f1.feature_matrix(X);
  for (int i = 0; i < 4; ++i)
    EXPECT_LT((P.row(i).transpose() - f1.features(X.row(i).transpose())).cwiseAbs().maxCoeff(),
              1e-14);
}

TEST(RandomFourierFeatures, BadInputsNameTheProblem) {
  const Kernel k = Kernel::isotropic(KernelType::rbf, 2, 0.5, 1.0);
  core::Rng rng = core::make_rng(26, {1});
  EXPECT_THAT([&] { RandomFourierFeatures(k, 0, rng); },
              ::testing::ThrowsMessage<UsageError>(HasSubstr("num_features must be >= 1, got 0")));
  const RandomFourierFeatures rff(k, 10, rng);
  EXPECT_THAT([&] { rff.features(Eigen::VectorXd::Zero(3)); },
              ::testing::ThrowsMessage<UsageError>(HasSubstr("point of dimension 3")));
  EXPECT_THAT(
      [&] { rff.weighted_sum(Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(9), nullptr); },
      ::testing::ThrowsMessage<UsageError>(HasSubstr("9 weights for 10 features")));
  EXPECT_THAT([&] { rff.feature_matrix(Eigen::MatrixXd::Zero(2, 1)); },
              ::testing::ThrowsMessage<UsageError>(HasSubstr("points of dimension 1")));
}

}  // namespace
}  // namespace maxinfo::gp
