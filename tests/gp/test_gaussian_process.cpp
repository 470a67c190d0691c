#include "maxinfo/gp/gaussian_process.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "maxinfo/core/error.hpp"
#include "maxinfo/gp/posterior_cache.hpp"
#include "test_helpers.hpp"

namespace maxinfo::gp {
namespace {

using ::testing::HasSubstr;

Kernel random_kernel(KernelType type, int d, core::Rng& rng) {
  Eigen::VectorXd ls(d);
  for (int j = 0; j < d; ++j) ls[j] = 0.2 + 0.8 * core::uniform01(rng);
  return Kernel(type, ls, 0.5 + core::uniform01(rng));
}

// Posterior by a direct dense solve, the textbook formulas.
void dense_posterior(const Kernel& k, double noise, double m, const Eigen::MatrixXd& X,
                     const Eigen::VectorXd& y, const Eigen::MatrixXd& Xs, Eigen::VectorXd& mean,
                     Eigen::VectorXd& var) {
  Eigen::MatrixXd Ky = k.matrix(X);
  Ky.diagonal().array() += noise;
  const Eigen::MatrixXd Ks = k.matrix(X, Xs);
  const Eigen::MatrixXd Kinv = Ky.inverse();
  mean = (Ks.transpose() * Kinv * (y.array() - m).matrix()).array() + m;
  var = (k.matrix(Xs) - Ks.transpose() * Kinv * Ks).diagonal();
}

TEST(GaussianProcess, PosteriorEqualsDenseSolve) {
  core::Rng rng = core::make_rng(11, {1});
  for (const auto& name : kernel_type_names()) {
    for (int trial = 0; trial < 3; ++trial) {
      const int d = 1 + trial;
      const Kernel k = random_kernel(parse_kernel_type(name), d, rng);
      const double noise = 0.01 + 0.1 * core::uniform01(rng);
      const Eigen::MatrixXd X = testing::uniform_points(40, d, rng);
      const Eigen::VectorXd y = testing::normals(40, rng);
      const Eigen::MatrixXd Xs = testing::uniform_points(25, d, rng);
      GaussianProcess gp(k, noise, 0.3);
      gp.fit(X, y);
      const Prediction p = gp.predict(Xs);
      Eigen::VectorXd mean, var;
      dense_posterior(k, noise, 0.3, X, y, Xs, mean, var);
      EXPECT_LT((p.mean - mean).cwiseAbs().maxCoeff(), 1e-10) << name;
      EXPECT_LT((p.latent_variance - var.cwiseMax(0.0)).cwiseAbs().maxCoeff(), 1e-10) << name;
      EXPECT_LT((p.predictive_variance - p.latent_variance).array().abs().maxCoeff() - noise,
                1e-15);
      const Eigen::MatrixXd S = gp.posterior_covariance(Xs);
      EXPECT_LT((S.diagonal() - var).cwiseAbs().maxCoeff(), 1e-10) << name;
    }
  }
}

TEST(GaussianProcess, SequentialAddsEqualBatchFitForGpAndCache) {
  core::Rng rng = core::make_rng(12, {1});
  const Kernel k = Kernel::isotropic(KernelType::matern52, 2, 0.3, 1.0);
  const double noise = 0.01;
  const int n = 500;
  const Eigen::MatrixXd X = testing::uniform_points(n, 2, rng);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i)
    y[i] = std::sin(6 * X(i, 0)) + X(i, 1) + 0.1 * core::standard_normal(rng);
  const Eigen::MatrixXd arms = testing::uniform_points(300, 2, rng);

  GaussianProcess seq(k, noise);
  PosteriorCache cache(seq, arms);
  for (int i = 0; i < n; ++i) {
    seq.add(X.row(i).transpose(), y[i]);
    cache.sync(seq);
  }
  GaussianProcess batch(k, noise);
  batch.fit(X, y);
  EXPECT_EQ(seq.jitter_events(), 0);
  EXPECT_LT((seq.cholesky() - batch.cholesky()).cwiseAbs().maxCoeff(), 1e-8);
  const Prediction pb = batch.predict(arms);
  const Prediction ps = seq.predict(arms);
  EXPECT_LT((ps.mean - pb.mean).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((ps.latent_variance - pb.latent_variance).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((cache.mean() - pb.mean).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((cache.latent_variance() - pb.latent_variance).cwiseAbs().maxCoeff(), 1e-8);
  // A cache built straight from the batch GP agrees too (the rebuild path).
  PosteriorCache rebuilt(batch, arms);
  EXPECT_LT((rebuilt.mean() - pb.mean).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((rebuilt.latent_variance() - pb.latent_variance).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(GaussianProcess, CacheRebuildsAfterNewHyperparameters) {
  core::Rng rng = core::make_rng(13, {1});
  const Eigen::MatrixXd X = testing::uniform_points(30, 2, rng);
  const Eigen::VectorXd y = testing::normals(30, rng);
  const Eigen::MatrixXd arms = testing::uniform_points(50, 2, rng);
  GaussianProcess gp(Kernel::isotropic(KernelType::rbf, 2, 0.3, 1.0), 0.05);
  gp.fit(X, y);
  PosteriorCache cache(gp, arms);
  gp.set_hyperparameters({Kernel::isotropic(KernelType::rbf, 2, 0.8, 2.0), 0.02, 0.0});
  gp.add(arms.row(0).transpose(), 1.0);
  cache.sync(gp);
  const Prediction p = gp.predict(arms);
  EXPECT_LT((cache.mean() - p.mean).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((cache.latent_variance() - p.latent_variance).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(GaussianProcess, VarianceNeverIncreasesWhenAPointIsAdded) {
  core::Rng rng = core::make_rng(14, {1});
  for (const auto& name : kernel_type_names()) {
    const Kernel k = random_kernel(parse_kernel_type(name), 2, rng);
    GaussianProcess gp(k, 0.05);
    const Eigen::MatrixXd Xs = testing::uniform_points(200, 2, rng);
    Eigen::VectorXd before = gp.predict(Xs).latent_variance;
    for (int t = 0; t < 60; ++t) {
      gp.add(testing::uniform_points(1, 2, rng).row(0).transpose(), core::standard_normal(rng));
      const Eigen::VectorXd after = gp.predict(Xs).latent_variance;
      EXPECT_LE((after - before).maxCoeff(), 1e-12) << name << " step " << t;
      before = after;
    }
  }
}

TEST(GaussianProcess, JointSamplesHaveThePosteriorCovariance) {
  core::Rng rng = core::make_rng(15, {1});
  GaussianProcess gp(Kernel::isotropic(KernelType::rbf, 1, 0.3, 1.0), 0.01);
  const Eigen::MatrixXd X = testing::uniform_points(20, 1, rng);
  gp.fit(X, testing::normals(20, rng));
  Eigen::MatrixXd Xs(5, 1);
  Xs << 0.05, 0.1, 0.5, 0.52, 1.3;  // close pairs are strongly correlated
  const int N = 40000;
  const Eigen::MatrixXd F = gp.sample(Xs, N, rng);
  const Eigen::VectorXd mean = F.rowwise().mean();
  const Eigen::MatrixXd C = (F.colwise() - mean) * (F.colwise() - mean).transpose() / (N - 1);
  const Eigen::MatrixXd S = gp.posterior_covariance(Xs);
  const Prediction p = gp.predict(Xs);
  // Monte Carlo: the standard error of a covariance entry is at most sqrt(2/N)·max σ² ≈ 0.007·max
  // σ².
  const double tol = 5.0 * std::sqrt(2.0 / N) * S.diagonal().maxCoeff();
  EXPECT_LT((C - S).cwiseAbs().maxCoeff(), tol);
  EXPECT_LT((mean - p.mean).cwiseAbs().maxCoeff(), 5.0 * std::sqrt(S.diagonal().maxCoeff() / N));
  EXPECT_GT(S(2, 3), 0.5 * std::sqrt(S(2, 2) * S(3, 3)));  // the test set really is correlated
}

TEST(GaussianProcess, DuplicateAndNearDuplicateInputsStayFinite) {
  GaussianProcess gp(Kernel::isotropic(KernelType::rbf, 2, 0.5, 1.0), 1e-15);
  Eigen::VectorXd x(2);
  x << 0.3, 0.4;
  for (int i = 0; i < 20; ++i) {
    Eigen::VectorXd xi = x;
    xi[0] += (i % 2) * 1e-13;
    gp.add(xi, 1.0 + 1e-3 * i);
  }
  EXPECT_GT(gp.jitter_events(), 0);  // the guard fired and was recorded
  EXPECT_LE(gp.jitter().maxCoeff(), kMaxJitter);
  const Prediction p = gp.predict(x.transpose());
  EXPECT_TRUE(p.mean.allFinite());
  EXPECT_TRUE(p.latent_variance.allFinite());
  EXPECT_NEAR(p.mean[0], 1.0095, 0.01);
  GaussianProcess batch(Kernel::isotropic(KernelType::rbf, 2, 0.5, 1.0), 1e-15);
  batch.fit(gp.inputs(), gp.targets());
  EXPECT_TRUE(batch.predict(x.transpose()).mean.allFinite());
}

TEST(GaussianProcess, PredictPointMatchesPredictAndCentralDifferences) {
  core::Rng rng = core::make_rng(12, {1});
  for (const auto& name : kernel_type_names()) {
    const int d = 3;
    const Kernel k = random_kernel(parse_kernel_type(name), d, rng);
    GaussianProcess gp(k, 0.05, -0.2);
    gp.fit(testing::uniform_points(30, d, rng), testing::normals(30, rng));
    const Eigen::MatrixXd Xs = testing::uniform_points(6, d, rng);
    const Prediction batch = gp.predict(Xs);
    for (int i = 0; i < Xs.rows(); ++i) {
      const Eigen::VectorXd x = Xs.row(i).transpose();
      const PointPosterior p = gp.predict_point(x, true);
      EXPECT_NEAR(p.mean, batch.mean[i], 1e-12) << name;
      EXPECT_NEAR(p.latent_variance, batch.latent_variance[i], 1e-12) << name;
      const PointPosterior no_grad = gp.predict_point(x, false);
      EXPECT_EQ(no_grad.mean, p.mean);
      EXPECT_EQ(no_grad.mean_gradient.size(), 0);
      for (int c = 0; c < d; ++c) {
        const double h = 1e-6;
        Eigen::VectorXd xp = x, xm = x;
        xp[c] += h;
        xm[c] -= h;
        const PointPosterior pp = gp.predict_point(xp, false), pm = gp.predict_point(xm, false);
        const double fd_mean = (pp.mean - pm.mean) / (2 * h);
        const double fd_var = (pp.latent_variance - pm.latent_variance) / (2 * h);
        EXPECT_NEAR(p.mean_gradient[c], fd_mean, 1e-7 + 1e-5 * std::abs(fd_mean)) << name << c;
        EXPECT_NEAR(p.variance_gradient[c], fd_var, 1e-7 + 1e-5 * std::abs(fd_var)) << name << c;
      }
    }
  }
}

TEST(GaussianProcess, PredictPointWithoutDataIsThePrior) {
  const GaussianProcess gp(Kernel::isotropic(KernelType::matern52, 2, 0.5, 1.7), 0.1, 0.4);
  const PointPosterior p = gp.predict_point(Eigen::Vector2d(0.3, 0.6), true);
  EXPECT_EQ(p.mean, 0.4);
  EXPECT_EQ(p.latent_variance, 1.7);
  EXPECT_EQ(p.mean_gradient, Eigen::VectorXd::Zero(2));
  EXPECT_EQ(p.variance_gradient, Eigen::VectorXd::Zero(2));
  EXPECT_THAT([&] { gp.predict_point(Eigen::VectorXd::Zero(3), true); },
              ::testing::ThrowsMessage<UsageError>(HasSubstr("point of dimension 3")));
}

TEST(GaussianProcess, BadInputsNameTheProblem) {
  GaussianProcess gp(Kernel::isotropic(KernelType::rbf, 2, 0.5, 1.0), 0.1);
  Eigen::VectorXd x(2);
  x << std::nan(""), 0.0;
  EXPECT_THAT([&] { gp.add(x, 1.0); },
              ::testing::ThrowsMessage<UsageError>(HasSubstr("NaN or Inf")));
  EXPECT_THAT([&] { gp.add(Eigen::VectorXd::Zero(3), 1.0); },
              ::testing::ThrowsMessage<UsageError>(HasSubstr("dimension 3")));
  EXPECT_THAT([&] { gp.add(Eigen::VectorXd::Zero(2), INFINITY); },
              ::testing::ThrowsMessage<UsageError>(HasSubstr("y is NaN or Inf")));
  EXPECT_THAT([&] { GaussianProcess(Kernel::isotropic(KernelType::rbf, 2, 0.5, 1.0), 0.0); },
              ::testing::ThrowsMessage<UsageError>(HasSubstr("noise variance must be positive")));
  EXPECT_THAT([&] { gp.fit(Eigen::MatrixXd::Zero(3, 2), Eigen::VectorXd::Zero(2)); },
              ::testing::ThrowsMessage<UsageError>(HasSubstr("3 inputs but 2 targets")));
  EXPECT_THAT([&] { PosteriorCache(gp, Eigen::MatrixXd(0, 2)); },
              ::testing::ThrowsMessage<UsageError>(HasSubstr("arm set is empty")));
  EXPECT_EQ(gp.size(), 0);  // failed adds leave no trace
}

}  // namespace
}  // namespace maxinfo::gp
