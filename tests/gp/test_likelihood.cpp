#include "maxinfo/gp/likelihood.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <mutex>
#include <numbers>

#include "maxinfo/core/error.hpp"
#include "test_helpers.hpp"

namespace maxinfo::gp {
namespace {

using ::testing::HasSubstr;

TEST(Likelihood, MatchesGaussianDensityAndIncrementalGp) {
  core::Rng rng = core::make_rng(21, {1});
  const Eigen::MatrixXd X = testing::uniform_points(15, 2, rng);
  const Eigen::VectorXd y = testing::normals(15, rng);
  const Hyperparameters hp{Kernel::isotropic(KernelType::matern32, 2, 0.4, 1.5), 0.1, 0.2};
  Eigen::MatrixXd Ky = hp.kernel.matrix(X);
  Ky.diagonal().array() += hp.noise_variance;
  const Eigen::VectorXd r = y.array() - 0.2;
  const double direct = -0.5 * r.dot(Ky.inverse() * r) - 0.5 * std::log(Ky.determinant()) -
                        7.5 * std::log(2 * std::numbers::pi);
  EXPECT_NEAR(log_marginal_likelihood(hp, X, y), direct, 1e-10);
  GaussianProcess gp(hp);
  for (int i = 0; i < 15; ++i) gp.add(X.row(i).transpose(), y[i]);
  EXPECT_NEAR(gp.log_marginal_likelihood(), direct, 1e-10);
}

TEST(Likelihood, GradientMatchesCentralFiniteDifferencesForEveryKernel) {
  core::Rng rng = core::make_rng(22, {1});
  for (const auto& name : kernel_type_names()) {
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::MatrixXd X = testing::uniform_points(30, 2, rng);
      Eigen::VectorXd y(30);
      for (int i = 0; i < 30; ++i)
        y[i] = std::sin(5 * X(i, 0)) * X(i, 1) + 0.1 * core::standard_normal(rng);
      Eigen::VectorXd ls(2);
      ls << 0.1 + core::uniform01(rng), 0.1 + core::uniform01(rng);
      const Hyperparameters hp{Kernel(parse_kernel_type(name), ls, 0.3 + core::uniform01(rng)),
                               0.01 + 0.1 * core::uniform01(rng), 0.0};
      Eigen::VectorXd grad;
      log_marginal_likelihood(hp, X, y, &grad);
      const Eigen::VectorXd theta = pack_log_params(hp);
      for (int j = 0; j < theta.size(); ++j) {
        const double h = 1e-5;
        Eigen::VectorXd tp = theta, tm = theta;
        tp[j] += h;
        tm[j] -= h;
        const double fd = (log_marginal_likelihood(unpack_log_params(hp, tp), X, y) -
                           log_marginal_likelihood(unpack_log_params(hp, tm), X, y)) /
                          (2 * h);
        EXPECT_NEAR(grad[j], fd, 1e-5 * std::abs(fd) + 1e-8) << name << " param " << j;
      }
    }
  }
}

TEST(Likelihood, FitRecoversAKnownLengthscale) {
  // 500 points from a GP with ℓ = 0.2 (fixed seed); the fitted ℓ must be within 20%.
  core::Rng rng = core::make_rng(23, {1});
  const double true_l = 0.2, noise = 0.01;
  const Kernel truth = Kernel::isotropic(KernelType::rbf, 1, true_l, 1.0);
  const Eigen::MatrixXd X = testing::uniform_points(500, 1, rng) * 4.0;
  GaussianProcess prior(truth, noise);
  Eigen::VectorXd y = prior.sample(X, 1, rng).col(0);
  for (Eigen::Index i = 0; i < y.size(); ++i) y[i] += std::sqrt(noise) * core::standard_normal(rng);

  const Hyperparameters start{Kernel::isotropic(KernelType::rbf, 1, 1.0, 0.5), 0.1, 0.0};
  FitOptions options;
  options.restarts = 1;
  options.optimizer.max_evaluations = 80;
  const FitResult fit = fit_hyperparameters(start, X, y, options);
  const double l = fit.hyperparameters.kernel.lengthscales()[0];
  EXPECT_NEAR(l, true_l, 0.2 * true_l);
  EXPECT_NEAR(fit.hyperparameters.noise_variance, noise, 0.5 * noise);
  EXPECT_GT(fit.log_likelihood, log_marginal_likelihood(start, X, y));
  ASSERT_EQ(fit.starts.size(), 2u);
  EXPECT_TRUE(fit.starts[static_cast<std::size_t>(fit.best_start)].ok);
  EXPECT_FALSE(fit.starts[0].status.empty());
}

TEST(Likelihood, FitIsIdenticalForAnyThreadCount) {
  core::Rng rng = core::make_rng(24, {1});
  const Eigen::MatrixXd X = testing::uniform_points(80, 2, rng);
  Eigen::VectorXd y(80);
  for (int i = 0; i < 80; ++i)
    y[i] = std::cos(4 * X(i, 0)) + X(i, 1) * X(i, 1) + 0.05 * core::standard_normal(rng);
  const Hyperparameters start{Kernel::isotropic(KernelType::matern32, 2, 0.5, 1.0), 0.1, 0.0};
  FitOptions one, two;
  one.restarts = two.restarts = 4;
  one.threads = 1;
  two.threads = 2;
  int calls = 0;
  std::mutex m;  // the hook is called from worker threads
  two.on_start_done = [&](int, int total) {
    const std::lock_guard<std::mutex> lock(m);
    EXPECT_EQ(total, 5);
    ++calls;
  };
  const FitResult a = fit_hyperparameters(start, X, y, one);
  const FitResult b = fit_hyperparameters(start, X, y, two);
  EXPECT_EQ(calls, 5);
  EXPECT_EQ(a.best_start, b.best_start);
  EXPECT_EQ(pack_log_params(a.hyperparameters),
            pack_log_params(b.hyperparameters));  // bit-identical
  ASSERT_EQ(a.starts.size(), b.starts.size());
  for (std::size_t i = 0; i < a.starts.size(); ++i) {
    EXPECT_EQ(a.starts[i].status, b.starts[i].status);
    EXPECT_EQ(a.starts[i].log_likelihood, b.starts[i].log_likelihood);
  }
}

TEST(Likelihood, WorkspaceReuseGivesTheSameValueAndGradient) {
  core::Rng rng = core::make_rng(25, {1});
  const Hyperparameters hp{Kernel::isotropic(KernelType::rbf, 2, 0.3, 1.0), 0.05, 0.0};
  LikelihoodWorkspace ws;
  for (int n : {40, 25, 40}) {  // shrinking and growing the buffers
    const Eigen::MatrixXd X = testing::uniform_points(n, 2, rng);
    const Eigen::VectorXd y = testing::normals(n, rng);
    Eigen::VectorXd g1, g2;
    const double v1 = log_marginal_likelihood(hp, X, y, &g1);
    const double v2 = log_marginal_likelihood(hp, X, y, &g2, &ws);
    EXPECT_EQ(v1, v2);
    EXPECT_EQ(g1, g2);
  }
}

TEST(Likelihood, FitFailuresAreReportedNotSwallowed) {
  const Eigen::MatrixXd X = Eigen::MatrixXd::Zero(4, 1);
  const Eigen::VectorXd y = Eigen::VectorXd::Zero(4);
  const Hyperparameters hp{Kernel::isotropic(KernelType::rbf, 1, 1.0, 1.0), 0.1, 0.0};
  FitOptions bad;
  bad.lengthscale_min = 2.0;
  bad.lengthscale_max = 1.0;
  EXPECT_THAT([&] { fit_hyperparameters(hp, X, y, bad); },
              ::testing::ThrowsMessage<UsageError>(HasSubstr("fit bounds 'lengthscale'")));
  EXPECT_THAT([&] { fit_hyperparameters(hp, X.topRows(1), y.head(1)); },
              ::testing::ThrowsMessage<UsageError>(HasSubstr("at least 2 observations")));
  Eigen::VectorXd ynan = y;
  ynan[2] = std::nan("");
  EXPECT_THAT([&] { fit_hyperparameters(hp, X, ynan); },
              ::testing::ThrowsMessage<UsageError>(HasSubstr("NaN or Inf")));
}

TEST(Likelihood, AFailedFitSaysWhatFailedNotSuccess) {
  // finite data whose quadratic form overflows: -log p is +inf at every point, so each start
  // stops at once (the sentinel's gradient is zero) with NLopt's own status "success"
  Eigen::MatrixXd X(5, 1);
  X << 0.0, 0.25, 0.5, 0.75, 1.0;
  Eigen::VectorXd y(5);
  y << 1e170, -1e170, 1e170, -1e170, 1e170;
  const Hyperparameters hp{Kernel::isotropic(KernelType::rbf, 1, 0.3, 1.0), 0.1, 0.0};
  FitOptions o;
  o.restarts = 0;  // the initial guess alone (random restarts scale with var(y), which overflows)
  try {
    fit_hyperparameters(hp, X, y, o);
    FAIL() << "the fit succeeded";
  } catch (const UsageError& e) {
    FAIL() << "a numerical failure is a runtime Error, not bad usage: " << e.what();
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_THAT(msg, ::testing::Not(HasSubstr("succeeded")));
    EXPECT_THAT(msg, ::testing::Not(HasSubstr("start 0: success")));
    EXPECT_THAT(msg, HasSubstr("start 0: the log marginal likelihood is not finite"));
    EXPECT_THAT(msg, HasSubstr("NLopt status"));
  }
}

}  // namespace
}  // namespace maxinfo::gp
