#include "maxinfo/gp/optimizer.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "maxinfo/core/error.hpp"

namespace maxinfo::gp {
namespace {

using ::testing::HasSubstr;

const Objective kQuadratic = [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
  const Eigen::VectorXd c = Eigen::Vector2d(0.3, -0.7);
  if (g) *g = 2.0 * (x - c);
  return (x - c).squaredNorm() + 1.0;
};

TEST(Optimizer, LbfgsAndDirectFindABoxedMinimum) {
  const Eigen::VectorXd lo = Eigen::Vector2d(-1, -1), hi = Eigen::Vector2d(1, 1);
  const OptimizerResult a =
      minimize(Algorithm::lbfgs, kQuadratic, Eigen::Vector2d(0.9, 0.9), lo, hi);
  EXPECT_TRUE(a.ok()) << a.status;
  EXPECT_NEAR(a.x[0], 0.3, 1e-6);
  EXPECT_NEAR(a.x[1], -0.7, 1e-6);
  EXPECT_NEAR(a.value, 1.0, 1e-10);
  OptimizerOptions opts;
  opts.max_evaluations = 2000;
  opts.relative_tolerance = 1e-6;
  const OptimizerResult b =
      minimize(Algorithm::direct_l, kQuadratic, Eigen::Vector2d(0, 0), lo, hi, opts);
  EXPECT_TRUE(b.ok()) << b.status;
  EXPECT_NEAR(b.x[0], 0.3, 1e-2);
  EXPECT_NEAR(b.x[1], -0.7, 1e-2);
  // A minimum outside the box lands on the bound.
  const Eigen::VectorXd hi2 = Eigen::Vector2d(0.1, 1);
  const OptimizerResult c = minimize(Algorithm::lbfgs, kQuadratic, Eigen::Vector2d(0, 0), lo, hi2);
  EXPECT_NEAR(c.x[0], 0.1, 1e-8);
}

TEST(Optimizer, ObjectiveFailuresSurfaceInTheStatus) {
  const Objective throws = [](const Eigen::VectorXd&, Eigen::VectorXd*) -> double {
    throw Error("likelihood exploded");
  };
  const OptimizerResult r = minimize(Algorithm::lbfgs, throws, Eigen::Vector2d(0, 0),
                                     Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1));
  EXPECT_FALSE(r.ok());
  EXPECT_THAT(r.status, HasSubstr("likelihood exploded"));
  EXPECT_THAT(
      [] {
        minimize(Algorithm::lbfgs, kQuadratic, Eigen::Vector2d(2, 0), Eigen::Vector2d(-1, -1),
                 Eigen::Vector2d(1, 1));
      },
      ::testing::ThrowsMessage<UsageError>(HasSubstr("x0 inside")));
}

}  // namespace
}  // namespace maxinfo::gp
