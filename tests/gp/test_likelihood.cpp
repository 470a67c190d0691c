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

// The fit runs on standardised targets, so it is equivariant in the scale of y: 1000·y (with the
// initial guess scaled alike) gives the same lengthscale, 10^6 times the outputscale and noise,
// and log p lower by n log 1000. Fitted on y itself, the outputscale of such data once stopped
// at the box's 1e4 and the fit reported success.
TEST(Likelihood, ScalingTheTargetsScalesTheFitAndKeepsTheLengthscales) {
  core::Rng rng = core::make_rng(26, {1});
  const Eigen::MatrixXd X = testing::uniform_points(40, 1, rng) * 4.0;
  Eigen::VectorXd y(40);
  for (int i = 0; i < 40; ++i)
    y[i] = std::sin(3 * X(i, 0)) + 0.3 * X(i, 0) + 0.2 * core::standard_normal(rng);
  const double mean = y.mean(), var = (y.array() - mean).square().mean();
  FitOptions o;
  o.restarts = 2;
  const double k = 1000.0;
  const FitResult a = fit_hyperparameters(
      {Kernel::isotropic(KernelType::matern52, 1, 1.2, var), 0.1 * var, mean}, X, y, o);
  const Eigen::VectorXd ky = k * y;
  const FitResult b = fit_hyperparameters(
      {Kernel::isotropic(KernelType::matern52, 1, 1.2, k * k * var), 0.1 * k * k * var, k * mean},
      X, ky, o);
  EXPECT_TRUE(a.at_bounds.empty()) << describe_bound_hits(a.at_bounds);
  EXPECT_TRUE(b.at_bounds.empty()) << describe_bound_hits(b.at_bounds);
  const double la = a.hyperparameters.kernel.lengthscales()[0];
  EXPECT_NEAR(b.hyperparameters.kernel.lengthscales()[0], la, 1e-4 * la);
  const double sa = a.hyperparameters.kernel.outputscale();
  EXPECT_NEAR(b.hyperparameters.kernel.outputscale(), k * k * sa, 1e-4 * k * k * sa);
  const double na = a.hyperparameters.noise_variance;
  EXPECT_NEAR(b.hyperparameters.noise_variance, k * k * na, 1e-4 * k * k * na);
  EXPECT_NEAR(b.log_likelihood, a.log_likelihood - 40 * std::log(k), 1e-6);
  EXPECT_EQ(b.hyperparameters.prior_mean, k * mean);  // the prior mean is kept, not fitted
  // the reported log p is that of the natural-unit hyperparameters on the data
  EXPECT_NEAR(b.log_likelihood, log_marginal_likelihood(b.hyperparameters, X, ky), 1e-8);
}

// A best fit that ends on a bound of the box says so: the parameter, its value and the bound.
TEST(Likelihood, AFitThatEndsOnABoundSaysSo) {
  core::Rng rng = core::make_rng(27, {1});
  const Eigen::MatrixXd X = testing::uniform_points(30, 1, rng) * 4.0;
  Eigen::VectorXd y(30);
  for (int i = 0; i < 30; ++i) y[i] = std::sin(X(i, 0)) + 0.05 * core::standard_normal(rng);
  const Hyperparameters start{Kernel::isotropic(KernelType::rbf, 1, 0.005, 1.0), 0.01, 0.0};
  FitOptions o;
  o.restarts = 1;
  o.lengthscale_max = 0.01;  // far below the data's smoothness (about 1)
  const FitResult fit = fit_hyperparameters(start, X, y, o);
  // (interpolating at that lengthscale, the noise goes to its lower bound as well)
  ASSERT_GE(fit.at_bounds.size(), 1u);
  EXPECT_EQ(fit.at_bounds[0].parameter, "lengthscale[0]") << describe_bound_hits(fit.at_bounds);
  EXPECT_TRUE(fit.at_bounds[0].upper);
  EXPECT_NEAR(fit.at_bounds[0].bound, 0.01, 1e-12);
  EXPECT_NEAR(fit.at_bounds[0].value, 0.01, 1e-5);
  EXPECT_THAT(describe_bound_hits(fit.at_bounds),
              HasSubstr("lengthscale[0] = 0.01 at its upper bound 0.01"));
  // in the default box the same data fits inside it
  EXPECT_TRUE(fit_hyperparameters(start, X, y).at_bounds.empty());
}

TEST(Likelihood, AFailedFitSaysWhatFailedNotSuccess) {
  // inputs 1e300 apart: every off-diagonal matern32 entry is inf · 0 at any lengthscale of the
  // box, so log p is not finite anywhere and each start stops at once (the sentinel's gradient
  // is zero) with NLopt's own status "success"
  Eigen::MatrixXd X(5, 1);
  X << 0.0, 1e300, 2e300, 3e300, 4e300;
  Eigen::VectorXd y(5);
  y << 1.0, -1.0, 1.0, -1.0, 1.0;
  const Hyperparameters hp{Kernel::isotropic(KernelType::matern32, 1, 0.3, 1.0), 0.1, 0.0};
  FitOptions o;
  o.restarts = 1;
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

// Targets whose scale the box cannot follow within a double (the outputscale up to 1e4 times the
// square of their root mean square) are refused up front as bad input, with that scale.
TEST(Likelihood, TargetsBeyondADoublesScaleAreRefusedUpFront) {
  Eigen::MatrixXd X(5, 1);
  X << 0.0, 0.25, 0.5, 0.75, 1.0;
  const Hyperparameters hp{Kernel::isotropic(KernelType::rbf, 1, 0.3, 1.0), 0.1, 0.0};
  for (double scale : {1e170, 1e-170}) {
    Eigen::VectorXd y(5);
    y << scale, -scale, scale, -scale, scale;
    EXPECT_THAT([&] { fit_hyperparameters(hp, X, y); },
                ::testing::ThrowsMessage<UsageError>(
                    HasSubstr("the targets' root mean square about the prior mean is")))
        << scale;
  }
  EXPECT_NEAR(max_target_scale(), 6.7e151, 1e150);
  EXPECT_NEAR(min_target_scale(), 2.98e-150, 1e-151);
  // y equal to the prior mean everywhere is no scale at all: it fits (c = 1)
  const FitResult flat = fit_hyperparameters(hp, X, Eigen::VectorXd::Zero(5));
  EXPECT_EQ(flat.target_scale, 1.0);
}

}  // namespace
}  // namespace maxinfo::gp
