#include "maxinfo/gp/kernel.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "maxinfo/core/error.hpp"
#include "test_helpers.hpp"

namespace maxinfo::gp {
namespace {

using ::testing::HasSubstr;

TEST(Kernel, ClosedFormsAtUnitScaledDistance) {
  Eigen::VectorXd x(2), y(2);
  x << 0.0, 0.0;
  y << 0.6, 0.8;  // ‖x − y‖ = 1, so r = 1 / ℓ
  const double s2 = 2.5, l = 0.5, r = 2.0;
  const Eigen::VectorXd ls = Eigen::VectorXd::Constant(2, l);
  EXPECT_NEAR(Kernel(KernelType::rbf, ls, s2)(x, y), s2 * std::exp(-0.5 * r * r), 1e-14);
  EXPECT_NEAR(Kernel(KernelType::matern12, ls, s2)(x, y), s2 * std::exp(-r), 1e-14);
  EXPECT_NEAR(Kernel(KernelType::matern32, ls, s2)(x, y),
              s2 * (1 + std::sqrt(3.0) * r) * std::exp(-std::sqrt(3.0) * r), 1e-14);
  EXPECT_NEAR(Kernel(KernelType::matern52, ls, s2)(x, y),
              s2 * (1 + std::sqrt(5.0) * r + 5.0 * r * r / 3.0) * std::exp(-std::sqrt(5.0) * r),
              1e-14);
}

TEST(Kernel, ArdScalesEachDimension) {
  Eigen::VectorXd ls(2);
  ls << 0.1, 10.0;
  const Kernel k(KernelType::rbf, ls, 1.0);
  Eigen::VectorXd a(2), b(2), c(2);
  a << 0.0, 0.0;
  b << 0.1, 0.0;   // one lengthscale along the short axis
  c << 0.0, 10.0;  // one lengthscale along the long axis
  EXPECT_NEAR(k(a, b), k(a, c), 1e-14);
  EXPECT_NEAR(k(a, b), std::exp(-0.5), 1e-14);
}

TEST(Kernel, MatrixColumnAndPointwiseAgree) {
  core::Rng rng = core::make_rng(1, {1});
  const Eigen::MatrixXd A = testing::uniform_points(7, 3, rng);
  const Eigen::MatrixXd B = testing::uniform_points(5, 3, rng);
  for (const auto& name : kernel_type_names()) {
    Eigen::VectorXd ls(3);
    ls << 0.3, 0.7, 1.1;
    const Kernel k(parse_kernel_type(name), ls, 1.7);
    const Eigen::MatrixXd K = k.matrix(A, B);
    const Eigen::MatrixXd KA = k.matrix(A);
    Eigen::VectorXd col(7);
    for (int j = 0; j < 5; ++j) {
      k.column(A, B.row(j).transpose(), col);
      for (int i = 0; i < 7; ++i) {
        EXPECT_NEAR(K(i, j), k(A.row(i).transpose(), B.row(j).transpose()), 1e-15) << name;
        EXPECT_NEAR(col[i], K(i, j), 1e-15) << name;
      }
    }
    EXPECT_NEAR((KA - k.matrix(A, A)).cwiseAbs().maxCoeff(), 0.0, 1e-15) << name;
    const Eigen::LLT<Eigen::MatrixXd> llt(KA + 1e-9 * Eigen::MatrixXd::Identity(7, 7));
    EXPECT_EQ(llt.info(), Eigen::Success) << name;
  }
}

TEST(Kernel, GradientMatricesMatchFiniteDifferencesAndAccumulate) {
  core::Rng rng = core::make_rng(2, {1});
  const Eigen::MatrixXd X = testing::uniform_points(9, 2, rng);
  Eigen::MatrixXd W = Eigen::MatrixXd::Random(9, 9);
  W = (W + W.transpose()).eval();  // the contract: W symmetric
  for (const auto& name : kernel_type_names()) {
    Eigen::VectorXd ls(2);
    ls << 0.4, 0.9;
    Kernel k(parse_kernel_type(name), ls, 1.3);
    const auto grads = k.gradient_matrices(X);
    const Eigen::VectorXd theta = k.log_params();
    Eigen::VectorXd acc = Eigen::VectorXd::Zero(k.num_params());
    k.accumulate_gradient(X, W, acc);
    for (int j = 0; j < k.num_params(); ++j) {
      const double h = 1e-6;
      Kernel kp = k, km = k;
      Eigen::VectorXd tp = theta, tm = theta;
      tp[j] += h;
      tm[j] -= h;
      kp.set_log_params(tp);
      km.set_log_params(tm);
      const Eigen::MatrixXd fd = (kp.matrix(X) - km.matrix(X)) / (2 * h);
      EXPECT_LT((fd - grads[j]).cwiseAbs().maxCoeff(), 1e-7) << name << " param " << j;
      EXPECT_NEAR(acc[j], (W.array() * grads[j].array()).sum(), 1e-10) << name << " param " << j;
    }
  }
}

TEST(Kernel, InputGradientMatchesCentralDifferencesForEveryFamily) {
  core::Rng rng = core::make_rng(3, {1});
  const Eigen::MatrixXd A = testing::uniform_points(8, 3, rng);
  Eigen::VectorXd ls(3);
  ls << 0.3, 0.8, 1.5;  // ARD: a wrong ℓ_k² factor on any one axis would show
  for (const auto& name : kernel_type_names()) {
    const Kernel k(parse_kernel_type(name), ls, 1.7);
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::VectorXd x = testing::uniform_points(1, 3, rng).row(0).transpose();
      Eigen::MatrixXd J;
      k.input_gradient(x, A, J);
      ASSERT_EQ(J.rows(), 3);
      ASSERT_EQ(J.cols(), 8);
      for (int i = 0; i < 8; ++i) {
        for (int c = 0; c < 3; ++c) {
          const double h = 1e-6;
          Eigen::VectorXd xp = x, xm = x;
          xp[c] += h;
          xm[c] -= h;
          const double fd = (k(xp, A.row(i).transpose()) - k(xm, A.row(i).transpose())) / (2 * h);
          EXPECT_NEAR(J(c, i), fd, 1e-7 + 1e-5 * std::abs(fd)) << name << " i=" << i << " c=" << c;
        }
      }
    }
  }
}

TEST(Kernel, InputGradientClosedFormsAndTheMatern12Cusp) {
  // 1-D RBF: ∂/∂x s² exp(−(x − a)²/(2ℓ²)) = −s² (x − a)/ℓ² exp(−(x − a)²/(2ℓ²)).
  const double s2 = 2.0, l = 0.4, x = 0.9, a = 0.3;
  Eigen::MatrixXd J;
  Kernel::isotropic(KernelType::rbf, 1, l, s2)
      .input_gradient(Eigen::VectorXd::Constant(1, x), Eigen::MatrixXd::Constant(1, 1, a), J);
  EXPECT_NEAR(J(0, 0), -s2 * (x - a) / (l * l) * std::exp(-(x - a) * (x - a) / (2 * l * l)), 1e-14);
  // At r = 0 the smooth kernels have a zero gradient; Matérn ½ has a cusp (one-sided slopes
  // ∓s²/ℓ) and input_gradient defines its value there as 0.
  const Eigen::MatrixXd same = Eigen::MatrixXd::Constant(1, 2, 0.5);
  for (const auto& name : kernel_type_names()) {
    const Kernel k(parse_kernel_type(name), Eigen::VectorXd::Constant(2, l), s2);
    k.input_gradient(Eigen::VectorXd::Constant(2, 0.5), same, J);
    EXPECT_EQ(J.cwiseAbs().maxCoeff(), 0.0) << name;
  }
  const Kernel m12 = Kernel::isotropic(KernelType::matern12, 1, l, s2);
  const Eigen::VectorXd at = Eigen::VectorXd::Constant(1, 0.5);
  const double h = 1e-7;
  const double right = (m12((at.array() + h).matrix(), at) - m12(at, at)) / h;
  const double left = (m12(at, at) - m12((at.array() - h).matrix(), at)) / h;
  EXPECT_NEAR(right, -s2 / l, 1e-5);
  EXPECT_NEAR(left, s2 / l, 1e-5);
  EXPECT_THAT([&] { m12.input_gradient(Eigen::VectorXd::Zero(2), same.leftCols(1), J); },
              ::testing::ThrowsMessage<UsageError>(HasSubstr("x of dimension 2")));
}

TEST(Kernel, BadInputsNameTheProblem) {
  EXPECT_THAT([] { parse_kernel_type("cubic"); },
              ::testing::ThrowsMessage<UsageError>(HasSubstr("valid kernels: rbf, matern12")));
  EXPECT_THAT([] { Kernel(KernelType::rbf, Eigen::VectorXd::Constant(2, -1.0), 1.0); },
              ::testing::ThrowsMessage<UsageError>(HasSubstr("lengthscale must be positive")));
  EXPECT_THAT([] { Kernel(KernelType::rbf, Eigen::VectorXd::Constant(2, 1.0), 0.0); },
              ::testing::ThrowsMessage<UsageError>(HasSubstr("outputscale must be positive")));
  const Kernel k = Kernel::isotropic(KernelType::rbf, 2, 1.0, 1.0);
  EXPECT_THAT([&] { k.matrix(Eigen::MatrixXd::Zero(3, 3)); },
              ::testing::ThrowsMessage<UsageError>(HasSubstr("dimension 2")));
}

}  // namespace
}  // namespace maxinfo::gp
