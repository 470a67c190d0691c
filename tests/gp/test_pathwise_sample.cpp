#include "maxinfo/gp/pathwise_sample.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "maxinfo/core/error.hpp"
#include "test_helpers.hpp"

namespace maxinfo::gp {
namespace {

using ::testing::HasSubstr;

// Sample mean and (unbiased) variance of each column.
void column_moments(const Eigen::MatrixXd& F, Eigen::VectorXd& mean, Eigen::VectorXd& var) {
  const double N = static_cast<double>(F.rows());
  mean = F.colwise().mean().transpose();
  var = (F.rowwise() - mean.transpose()).colwise().squaredNorm().transpose() / (N - 1.0);
}

class PathwiseMoments : public ::testing::TestWithParam<KernelType> {};

// Over many draws at a few points, the samples have the posterior mean of predict() and its latent
// variance up to the features' approximation of k. Conditional on the features the draw is exactly
// Gaussian with mean μ(x) and variance
//   V(x) = ‖φ(x) − Φ_nᵀ a‖² + σ_n² ‖a‖²,  a = (K_n + σ_n² I)⁻¹ k(X_n, x),
// so the Monte-Carlo tolerances are those of a Gaussian sample (4 sd): 4 sqrt(V/N) on the mean and
// 4 V sqrt(2/(N − 1)) on the variance; and V − σ²(x) is the error of an M-feature average (bound
// derived below, 4 sd). The check against (μ, V) is the one that catches the bugs; the check
// against σ²(x) adds the feature tolerance.
// The same draws, recomputed by hand without ε or without the correction term, must fail.
TEST_P(PathwiseMoments, MatchThePosteriorAndClassicBugsFail) {
  const double s2 = 1.0, noise = 0.05, m = 0.3;
  const Kernel k(GetParam(), Eigen::Vector2d(0.25, 0.35), s2);
  core::Rng data_rng = core::make_rng(31, {1});
  const Eigen::MatrixXd X = testing::uniform_points(12, 2, data_rng);
  Eigen::VectorXd y(12);
  for (int i = 0; i < 12; ++i)
    y[i] =
        std::sin(6.0 * X(i, 0)) + std::cos(4.0 * X(i, 1)) + 0.2 * core::standard_normal(data_rng);
  GaussianProcess gp(k, noise, m);
  gp.fit(X, y);
  ASSERT_EQ(gp.jitter_events(), 0);  // the hand-made reference below uses no jitter

  // Two data inputs (where ε matters most) and two fresh points.
  Eigen::MatrixXd T(4, 2);
  T.row(0) = X.row(0);
  T.row(1) = X.row(5);
  T.bottomRows(2) = testing::uniform_points(2, 2, data_rng);
  const Prediction pred = gp.predict(T);

  constexpr int M = 1500, N = 2000;
  core::Rng feature_rng = core::make_rng(32, {1});
  const RandomFourierFeatures rff(k, M, feature_rng);
  const Eigen::MatrixXd Phi_n = rff.feature_matrix(X), Phi_t = rff.feature_matrix(T);
  Eigen::MatrixXd Ky = k.matrix(X);
  Ky.diagonal().array() += noise;
  const Eigen::LLT<Eigen::MatrixXd> Ky_llt(Ky);
  const Eigen::MatrixXd Kt = k.matrix(X, T);   // n × 4
  const Eigen::MatrixXd A = Ky_llt.solve(Kt);  // column j: a for test point j

  Eigen::MatrixXd F(N, 4), F_no_eps(N, 4), F_no_correction(N, 4);
  core::Rng rng = core::make_rng(33, {1});
  for (int s = 0; s < N; ++s) {
    core::Rng replay = rng;  // the same stream, to rebuild this draw by hand
    const PathwiseSample sample(gp, rff, rng);
    for (int j = 0; j < 4; ++j) F(s, j) = sample.value(T.row(j).transpose());
    const Eigen::VectorXd w = testing::normals(M, replay);
    const Eigen::VectorXd eps = std::sqrt(noise) * testing::normals(12, replay);
    const Eigen::VectorXd prior_at_data = Phi_n * w;
    const Eigen::VectorXd v = Ky_llt.solve((y.array() - m).matrix() - prior_at_data - eps);
    const Eigen::VectorXd v_no_eps = Ky_llt.solve((y.array() - m).matrix() - prior_at_data);
    const Eigen::VectorXd prior_at_t = (Phi_t * w).array() + m;
    if (s < 20) {
      const Eigen::VectorXd reference = prior_at_t + Kt.transpose() * v;
      for (int j = 0; j < 4; ++j) ASSERT_NEAR(F(s, j), reference[j], 1e-9) << "draw " << s;
    }
    F_no_eps.row(s) = (prior_at_t + Kt.transpose() * v_no_eps).transpose();
    F_no_correction.row(s) = prior_at_t.transpose();
  }

  Eigen::VectorXd V(4), rff_tol(4);
  for (int j = 0; j < 4; ++j) {
    const Eigen::VectorXd a = A.col(j);
    V[j] =
        (Phi_t.row(j).transpose() - Phi_n.transpose() * a).squaredNorm() + noise * a.squaredNorm();
    // V is the feature average of g² with g = √2 s [cos(ωᵀx + b) − Σ_i a_i cos(ωᵀx_i + b)], whose
    // expectation is σ²(x) − σ_n²‖a‖² and |g| ≤ √2 s (1 + ‖a‖₁); so Var(g²) ≤ sup g² · E[g²].
    const double mean_g2 = std::max(pred.latent_variance[j] - noise * a.squaredNorm(), 0.0);
    rff_tol[j] = 4.0 * std::sqrt(s2) * (1.0 + a.lpNorm<1>()) * std::sqrt(2.0 * mean_g2 / M) + 1e-12;
  }
  // Does a set of draws match (μ, V) within the Gaussian Monte-Carlo tolerance at every point?
  const auto matches = [&](const Eigen::MatrixXd& draws, bool report) {
    Eigen::VectorXd mean, var;
    column_moments(draws, mean, var);
    bool ok = true;
    for (int j = 0; j < 4; ++j) {
      const double mean_tol = 4.0 * std::sqrt(V[j] / N);
      const double var_tol = 4.0 * V[j] * std::sqrt(2.0 / (N - 1));
      const bool mean_ok = std::abs(mean[j] - pred.mean[j]) <= mean_tol;
      const bool var_ok = std::abs(var[j] - V[j]) <= var_tol;
      // Against predict() directly: Monte-Carlo plus feature-approximation tolerance.
      const bool exact_ok = std::abs(var[j] - pred.latent_variance[j]) <= var_tol + rff_tol[j];
      ok = ok && mean_ok && var_ok && exact_ok;
      if (report) {
        EXPECT_TRUE(mean_ok) << "point " << j << ": mean " << mean[j] << " vs " << pred.mean[j]
                             << " ± " << mean_tol;
        EXPECT_TRUE(var_ok) << "point " << j << ": variance " << var[j] << " vs " << V[j] << " ± "
                            << var_tol;
        EXPECT_TRUE(exact_ok) << "point " << j << ": variance " << var[j] << " vs σ² "
                              << pred.latent_variance[j] << " ± " << var_tol + rff_tol[j];
      }
    }
    return ok;
  };
  for (int j = 0; j < 4; ++j)
    EXPECT_LE(std::abs(V[j] - pred.latent_variance[j]), rff_tol[j]) << "features at point " << j;
  EXPECT_TRUE(matches(F, true));
  EXPECT_FALSE(matches(F_no_eps, false)) << "dropping ε must be caught";
  EXPECT_FALSE(matches(F_no_correction, false)) << "dropping the correction must be caught";
}

INSTANTIATE_TEST_SUITE_P(Kernels, PathwiseMoments,
                         ::testing::Values(KernelType::rbf, KernelType::matern52,
                                           KernelType::matern12),
                         [](const auto& info) { return kernel_type_name(info.param); });

TEST(PathwiseSample, GradientMatchesCentralDifferences) {
  core::Rng rng = core::make_rng(34, {1});
  for (const auto& name : kernel_type_names()) {
    const Kernel k(parse_kernel_type(name), Eigen::Vector3d(0.3, 0.5, 0.8), 1.4);
    GaussianProcess gp(k, 0.02, -0.1);
    gp.fit(testing::uniform_points(10, 3, rng), testing::normals(10, rng));
    const RandomFourierFeatures rff(k, 400, rng);
    const PathwiseSample sample(gp, rff, rng);
    for (int trial = 0; trial < 3; ++trial) {
      const Eigen::VectorXd x = testing::uniform_points(1, 3, rng).row(0).transpose();
      Eigen::VectorXd g;
      const double v = sample.value_and_gradient(x, &g);
      EXPECT_EQ(v, sample.value(x));
      ASSERT_EQ(g.size(), 3);
      for (int c = 0; c < 3; ++c) {
        const double h = 1e-6;
        Eigen::VectorXd xp = x, xm = x;
        xp[c] += h;
        xm[c] -= h;
        const double fd = (sample.value(xp) - sample.value(xm)) / (2 * h);
        EXPECT_NEAR(g[c], fd, 1e-7 + 1e-5 * std::abs(fd)) << name << " c=" << c;
      }
    }
  }
}

TEST(PathwiseSample, WithoutDataItIsThePriorDraw) {
  const Kernel k = Kernel::isotropic(KernelType::matern32, 2, 0.4, 0.9);
  const GaussianProcess gp(k, 0.1, 0.7);
  core::Rng rng = core::make_rng(35, {1});
  const RandomFourierFeatures rff(k, 50, rng);
  core::Rng replay = rng;
  const PathwiseSample sample(gp, rff, rng);
  EXPECT_EQ(sample.correction_weights().size(), 0);
  EXPECT_EQ(sample.prior_weights(), testing::normals(50, replay));  // documented draw order
  const Eigen::Vector2d x(0.2, 0.9);
  EXPECT_NEAR(sample.value(x), 0.7 + rff.features(x).dot(sample.prior_weights()), 1e-14);
}

TEST(PathwiseSample, BadInputsNameTheProblem) {
  const Kernel k = Kernel::isotropic(KernelType::rbf, 2, 0.4, 1.0);
  GaussianProcess gp(k, 0.1);
  gp.add(Eigen::Vector2d(0.1, 0.2), 1.0);
  core::Rng rng = core::make_rng(36, {1});
  const RandomFourierFeatures stale(Kernel::isotropic(KernelType::rbf, 2, 0.5, 1.0), 20, rng);
  EXPECT_THAT([&] { PathwiseSample(gp, stale, rng); },
              ::testing::ThrowsMessage<UsageError>(HasSubstr("features were drawn for rbf")));
  const RandomFourierFeatures rff(k, 20, rng);
  const PathwiseSample sample(gp, rff, rng);
  EXPECT_THAT([&] { sample.value(Eigen::VectorXd::Zero(3)); },
              ::testing::ThrowsMessage<UsageError>(HasSubstr("point of dimension 3")));
}

}  // namespace
}  // namespace maxinfo::gp
