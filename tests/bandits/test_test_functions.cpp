#include "maxinfo/bandits/test_functions.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/rng.hpp"

namespace maxinfo::bandits {
namespace {

using ::testing::HasSubstr;

// Unit coordinates of a point given in a function's standard domain [lo, hi]^d.
Eigen::VectorXd to_unit(const Eigen::VectorXd& x, const Eigen::VectorXd& lo,
                        const Eigen::VectorXd& hi) {
  return ((x - lo).array() / (hi - lo).array()).matrix();
}

TEST(TestFunctions, BraninGoldenAtItsThreeMinimisers) {
  const Eigen::Vector2d lo(-5.0, 0.0), hi(10.0, 15.0);
  const double pi = std::numbers::pi;
  // Published: the minimum 0.397887 is reached at (−π, 12.275), (π, 2.275), (9.42478, 2.475).
  for (const Eigen::Vector2d& x :
       {Eigen::Vector2d(-pi, 12.275), Eigen::Vector2d(pi, 2.275), Eigen::Vector2d(9.42478, 2.475)})
    EXPECT_NEAR(branin(to_unit(x, lo, hi)), -0.397887, 1e-6) << x.transpose();
  // Off the minimisers the negated value is lower; a golden value away from the optimum:
  // f(0, 0) = 36 + 10(1 − 1/(8π)) + 10 = 55.602112642270262.
  EXPECT_NEAR(branin(to_unit(Eigen::Vector2d(0.0, 0.0), lo, hi)), -55.602112642270262, 1e-10);
  const TestFunction f = test_function("branin");
  EXPECT_EQ(f.dim, 2);
  EXPECT_NEAR(f.max_value, -0.397887, 1e-6);
  EXPECT_NEAR(f.value(f.maximiser()), f.max_value, 1e-12);
}

TEST(TestFunctions, HartmannGoldenAtPublishedMinimisers) {
  const TestFunction h3 = test_function("hartmann3");
  EXPECT_EQ(h3.dim, 3);
  EXPECT_NEAR(h3.value(h3.maximiser()), 3.86278, 1e-5);
  EXPECT_NEAR(h3.max_value, 3.86278, 1e-5);
  EXPECT_LE(h3.value(h3.maximiser()), h3.max_value);

  const TestFunction h6 = test_function("hartmann6");
  EXPECT_EQ(h6.dim, 6);
  Eigen::VectorXd x6(6);
  x6 << 0.20169, 0.150011, 0.476874, 0.275332, 0.311652, 0.6573;
  EXPECT_NEAR(hartmann6(x6), 3.32237, 1e-5);
  EXPECT_NEAR(h6.max_value, 3.32237, 1e-5);
  EXPECT_LE(h6.value(h6.maximiser()), h6.max_value);
}

TEST(TestFunctions, AckleyZeroAtTheOriginInAnyDimension) {
  const TestFunction f = test_function("ackley");
  EXPECT_EQ(f.dim, 0);
  for (int d : {1, 2, 5, 10}) {
    const Eigen::VectorXd x = f.maximiser(d);
    ASSERT_EQ(x.size(), d);
    EXPECT_NEAR(f.value(x), 0.0, 1e-12);
  }
  // Golden value off the optimum: at x = (1, 1) (unit u = (1 + 32.768)/65.536), cos(2π) = 1, so
  // f = 20(1 − exp(−0.2)) = 3.6253849384403627 and the negated value is its opposite.
  const double u = (1.0 + 32.768) / 65.536;
  EXPECT_NEAR(ackley(Eigen::Vector2d(u, u)), -20.0 * (1.0 - std::exp(-0.2)), 1e-10);
}

TEST(TestFunctions, RandomPointsNeverExceedTheStatedMaximum) {
  core::Rng rng = core::make_rng(7, {1});
  for (const std::string& name : test_function_names()) {
    const TestFunction f = test_function(name);
    const int d = f.dim == 0 ? 3 : f.dim;
    double best = -INFINITY;
    for (int i = 0; i < 20000; ++i) {
      Eigen::VectorXd u(d);
      for (int j = 0; j < d; ++j) u[j] = core::uniform01(rng);
      const double v = f.value(u);
      ASSERT_TRUE(std::isfinite(v)) << name;
      ASSERT_LE(v, f.max_value + 1e-12) << name << " at " << u.transpose();
      best = std::max(best, v);
    }
    // The cube's corners and the maximiser's neighbours stay below too.
    EXPECT_LE(f.value(Eigen::VectorXd::Zero(d)), f.max_value) << name;
    EXPECT_LE(f.value(Eigen::VectorXd::Ones(d)), f.max_value) << name;
    for (int j = 0; j < d; ++j) {
      for (double h : {-1e-3, 1e-3}) {
        Eigen::VectorXd u = f.maximiser(f.dim == 0 ? d : 0);
        u[j] = std::clamp(u[j] + h, 0.0, 1.0);
        EXPECT_LE(f.value(u), f.max_value + 1e-12) << name;
      }
    }
    EXPECT_LT(best, f.max_value) << name;
  }
}

TEST(TestFunctions, RegistryRejectsBadNamesAndDimensions) {
  try {
    test_function("rosenbrock");
    FAIL() << "no throw";
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown test function 'rosenbrock'; known: branin, "
                                    "hartmann3, hartmann6, ackley"));
  }
  try {
    test_function("hartman3");
    FAIL() << "no throw";
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown test function 'hartman3'; did you mean "
                                    "'hartmann3'? known: branin, hartmann3"));
  }
  EXPECT_EQ(find_test_function("rosenbrock"), nullptr);
  ASSERT_NE(find_test_function("ackley"), nullptr);
  EXPECT_EQ(find_test_function("ackley")->dim, 0);
  try {
    test_function("hartmann6").value(Eigen::VectorXd::Constant(3, 0.5));
    FAIL() << "no throw";
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("dimension 6"));
    EXPECT_THAT(e.what(), HasSubstr("got dimension 3"));
  }
  try {
    branin(Eigen::Vector2d(0.5, 1.5));
    FAIL() << "no throw";
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("coordinate 1 is 1.5"));
    EXPECT_THAT(e.what(), HasSubstr("[0, 1]"));
  }
  EXPECT_THROW(ackley(Eigen::VectorXd(0)), UsageError);
  EXPECT_THROW(ackley(Eigen::Vector2d(NAN, 0.5)), UsageError);
  EXPECT_THROW(test_function("ackley").maximiser(), UsageError);
  EXPECT_THROW(test_function("branin").maximiser(3), UsageError);
  EXPECT_EQ(test_function("branin").maximiser(2).size(), 2);
}

// register_test_function refuses a name that a test function or a problem family already has, and
// an entry without a value function: the program's mistake, so Error (exit 1) and never UsageError
// (exit 2), as core::Registry refuses a duplicate. The built-in four keep their order.
TEST(TestFunctions, RegistrationRefusesTakenNamesAndEntriesWithoutAFunction) {
  const auto program_error = [](TestFunction f) {
    try {
      register_test_function(std::move(f));
    } catch (const UsageError& e) {
      return std::string("a UsageError: ") + e.what();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const auto entry = [](const char* name, int dim, TestFunction::ValueFn fn) {
    return TestFunction{.name = name,
                        .dim = dim,
                        .max_value = 0.0,
                        .fn = fn,
                        .argmax = nullptr,
                        .description = "again"};
  };
  EXPECT_EQ(program_error(entry("branin", 2, &branin)),
            "registering a test function: a test function named 'branin' is already registered");
  for (const char* family : {"gp-sample", "rkhs", "gaussian-arms", "bernoulli-arms"}) {
    EXPECT_EQ(program_error(entry(family, 2, &branin)),
              "registering a test function: a problem family named '" + std::string(family) +
                  "' is already registered");
  }
  EXPECT_EQ(program_error(entry("no-fn", 2, nullptr)),
            "registering a test function: 'no-fn' has no fn");
  EXPECT_EQ(program_error(entry("bad-dim", -1, &branin)),
            "registering a test function: 'bad-dim' has dim < 0");
  EXPECT_EQ(program_error(entry("", 2, &branin)),
            "registering a test function: the entry has no name");
  const std::vector<std::string> names = test_function_names();
  ASSERT_GE(names.size(), 4u);
  EXPECT_EQ(std::vector<std::string>(names.begin(), names.begin() + 4),
            (std::vector<std::string>{"branin", "hartmann3", "hartmann6", "ackley"}));
  EXPECT_THROW(test_function("hartmann3").maximiser(2), UsageError);  // the wrong dimension
}

}  // namespace
}  // namespace maxinfo::bandits
