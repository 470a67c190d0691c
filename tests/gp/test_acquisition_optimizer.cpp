#include "maxinfo/gp/acquisition_optimizer.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "maxinfo/core/error.hpp"

namespace maxinfo::gp {
namespace {

using ::testing::HasSubstr;

// Two Gaussian bumps on [0,1]²: the global one (height 1, width 0.05) at c and a broader decoy
// (height 0.6, width 0.1) at c2 that traps a purely local search started near it. The decoy adds
// about 0.6 e^{-22} at c, so the maximum is 1 at c to ~1e-10.
const Eigen::Vector2d kPeak(0.6137, 0.2719), kDecoy(0.2, 0.8);

double bump(const Eigen::VectorXd& x, const Eigen::Vector2d& c, double height, double width,
            Eigen::VectorXd* grad) {
  const double v = height * std::exp(-(x - c).squaredNorm() / (2 * width * width));
  if (grad != nullptr) *grad += -v * (x - c) / (width * width);
  return v;
}

const Objective kTwoBumps = [](const Eigen::VectorXd& x, Eigen::VectorXd* grad) {
  if (grad != nullptr) grad->setZero(2);
  return bump(x, kPeak, 1.0, 0.05, grad) + bump(x, kDecoy, 0.6, 0.1, grad);
};

TEST(AcquisitionOptimizer, FindsTheGlobalInteriorMaximumAndPolishesIt) {
  const AcquisitionResult r =
      maximize_in_box(kTwoBumps, Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1));
  EXPECT_TRUE(r.global.ok()) << r.global.status;
  EXPECT_TRUE(r.local.ok()) << r.local.status;
  EXPECT_LE(r.global.evaluations, 2 * 200 + 10);  // default budget 200·d (DIRECT may overshoot)
  EXPECT_LT((r.x - kPeak).norm(), 1e-6);
  EXPECT_NEAR(r.value, 1.0, 1e-9);  // a minimiser (value ~0) or the decoy (0.6) would fail
  // The polish is what reaches 1e-6: DIRECT-L alone stops on its grid.
  EXPECT_GT((r.global.x - kPeak).norm(), (r.x - kPeak).norm());
  EXPECT_GE(r.local.value, r.global.value);
  EXPECT_NEAR(r.global.value, kTwoBumps(r.global.x, nullptr), 1e-15);  // sign flipped back
  // A local search alone from near the decoy would stay on it: the global stage matters.
  const OptimizerResult trapped = minimize(
      Algorithm::lbfgs,
      [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
        const double v = kTwoBumps(x, g);
        if (g != nullptr) *g = -*g;
        return -v;
      },
      Eigen::Vector2d(0.25, 0.75), Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1));
  EXPECT_NEAR(-trapped.value, 0.6, 1e-6);
}

TEST(AcquisitionOptimizer, FindsAMaximumOnTheBound) {
  // f = −(x0 − 1.3)² − (x1 − 4.2)² on [−2, 1] × [3, 5]: the maximum −0.09 sits at (1, 4.2).
  const Objective f = [](const Eigen::VectorXd& x, Eigen::VectorXd* grad) {
    const Eigen::Vector2d c(1.3, 4.2);
    if (grad != nullptr) *grad = -2.0 * (x - c);
    return -(x - c).squaredNorm();
  };
  AcquisitionOptions opts;
  opts.global_evaluations = 300;
  const AcquisitionResult r =
      maximize_in_box(f, Eigen::Vector2d(-2, 3), Eigen::Vector2d(1, 5), opts);
  EXPECT_TRUE(r.local.ok()) << r.local.status;
  EXPECT_EQ(r.x[0], 1.0);
  EXPECT_NEAR(r.x[1], 4.2, 1e-6);
  EXPECT_NEAR(r.value, -0.09, 1e-10);
  EXPECT_LE(r.global.evaluations, 300 + 10);
}

TEST(AcquisitionOptimizer, FailuresOfBothStagesThrowWithBothStatuses) {
  const Objective throws = [](const Eigen::VectorXd&, Eigen::VectorXd*) -> double {
    throw Error("acquisition exploded");
  };
  EXPECT_THAT([&] { maximize_in_box(throws, Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1)); },
              ::testing::ThrowsMessage<Error>(::testing::AllOf(
                  HasSubstr("DIRECT-L: failure: objective threw: acquisition exploded"),
                  HasSubstr("L-BFGS: failure: objective threw"))));
}

TEST(AcquisitionOptimizer, BadBoxesAndBudgetsNameTheProblem) {
  const Eigen::Vector2d lo(0, 0), hi(1, 1);
  EXPECT_THAT([&] { maximize_in_box(kTwoBumps, Eigen::Vector2d(0, 2), hi); },
              ::testing::ThrowsMessage<UsageError>(
                  HasSubstr("coordinate 1 needs finite lower < upper, got lower=2 upper=1")));
  EXPECT_THAT([&] { maximize_in_box(kTwoBumps, Eigen::VectorXd::Zero(3), hi); },
              ::testing::ThrowsMessage<UsageError>(HasSubstr("got 3 and 2")));
  AcquisitionOptions bad;
  bad.global_evaluations = -1;
  EXPECT_THAT([&] { maximize_in_box(kTwoBumps, lo, hi, bad); },
              ::testing::ThrowsMessage<UsageError>(HasSubstr("global_evaluations must be >= 0")));
  bad = {};
  bad.local_evaluations = 0;
  EXPECT_THAT(
      [&] { maximize_in_box(kTwoBumps, lo, hi, bad); },
      ::testing::ThrowsMessage<UsageError>(HasSubstr("local_evaluations must be >= 1, got 0")));
}

}  // namespace
}  // namespace maxinfo::gp
