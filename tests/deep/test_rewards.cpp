#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "maxinfo/core/error.hpp"
#include "maxinfo/deep/envs/rewards.hpp"

namespace maxinfo::deep {
namespace {

// Closed forms of every sigmoid at distance d (in margins), written independently of the port:
// gaussian v^(d^2), hyperbolic sech(d acosh(1/v)), long_tail 1/(1+d^2(1/v-1)), reciprocal
// 1/(1+d(1/v-1)), cosine (1+cos(d acos(2v-1)))/2 until it reaches 0, linear 1-d(1-v),
// quadratic 1-d^2(1-v) (both cut at 0), tanh_squared sech^2(d atanh(sqrt(1-v))).
double closed_form(Sigmoid s, double d, double v) {
  switch (s) {
    case Sigmoid::gaussian:
      return std::pow(v, d * d);
    case Sigmoid::hyperbolic:
      return 1.0 / std::cosh(d * std::acosh(1.0 / v));
    case Sigmoid::long_tail:
      return 1.0 / (1.0 + d * d * (1.0 / v - 1.0));
    case Sigmoid::reciprocal:
      return 1.0 / (1.0 + d * (1.0 / v - 1.0));
    case Sigmoid::cosine: {
      const double phase = d * std::acos(2.0 * v - 1.0);
      return phase < std::numbers::pi ? (1.0 + std::cos(phase)) / 2.0 : 0.0;
    }
    case Sigmoid::linear:
      return std::max(0.0, 1.0 - d * (1.0 - v));
    case Sigmoid::quadratic:
      return std::max(0.0, 1.0 - d * d * (1.0 - v));
    case Sigmoid::tanh_squared: {
      const double c = std::cosh(d * std::atanh(std::sqrt(1.0 - v)));
      return 1.0 / (c * c);
    }
  }
  return -1.0;
}

const std::vector<Sigmoid> kAll = {Sigmoid::gaussian,   Sigmoid::hyperbolic,  Sigmoid::long_tail,
                                   Sigmoid::reciprocal, Sigmoid::cosine,      Sigmoid::linear,
                                   Sigmoid::quadratic,  Sigmoid::tanh_squared};

// Inside the bounds 1; value_at_margin at one margin beyond either bound; the closed form at
// several distances (1e-12); non-increasing with distance; symmetric about the bounds.
TEST(Tolerance, EverySigmoidMatchesItsClosedForm) {
  const double lo = -0.3, hi = 0.7, margin = 0.4;
  for (Sigmoid s : kAll) {
    for (double v : {0.1, 0.5, 0.9}) {
      SCOPED_TRACE(sigmoid_name(s) + " v=" + std::to_string(v));
      for (double x : {lo, 0.0, 0.2, hi}) EXPECT_EQ(tolerance(x, lo, hi, margin, s, v), 1.0);
      EXPECT_NEAR(tolerance(hi + margin, lo, hi, margin, s, v), v, 1e-12);
      EXPECT_NEAR(tolerance(lo - margin, lo, hi, margin, s, v), v, 1e-12);
      double previous = 1.0;
      for (double d = 0.0; d <= 4.0; d += 0.05) {
        const double up = tolerance(hi + d * margin, lo, hi, margin, s, v);
        const double down = tolerance(lo - d * margin, lo, hi, margin, s, v);
        EXPECT_NEAR(up, closed_form(s, d, v), 1e-12) << "d=" << d;
        EXPECT_NEAR(up, down, 1e-12) << "d=" << d;
        EXPECT_LE(up, previous + 1e-15) << "d=" << d;
        EXPECT_GE(up, 0.0);
        previous = up;
      }
    }
  }
}

// Zero margin: a hard indicator of the bounds, whatever the sigmoid.
TEST(Tolerance, ZeroMarginIsAnIndicator) {
  for (Sigmoid s : kAll) {
    EXPECT_EQ(tolerance(0.5, 0.0, 1.0, 0.0, s), 1.0);
    EXPECT_EQ(tolerance(1.0 + 1e-12, 0.0, 1.0, 0.0, s), 0.0);
    EXPECT_EQ(tolerance(-1e-12, 0.0, 1.0, 0.0, s), 0.0);
  }
}

// The suite's closed forms: cartpole/point_mass small control 1 - u^2 (|u| < 1, else 0),
// cheetah's clip(v/10, 0, 1) with bounds (10, inf), walker standing exp(-(d^2) ln 10).
TEST(Tolerance, SuiteClosedForms) {
  for (double u = -1.5; u <= 1.5; u += 0.01) {
    const double q = tolerance(u, 0.0, 0.0, 1.0, Sigmoid::quadratic, 0.0);
    EXPECT_NEAR(q, std::abs(u) < 1.0 ? 1.0 - u * u : 0.0, 1e-12) << u;
    EXPECT_NEAR((4.0 + q) / 5.0, std::abs(u) < 1.0 ? (5.0 - u * u) / 5.0 : 0.8, 1e-12);
  }
  const double inf = std::numeric_limits<double>::infinity();
  for (double v = -3.0; v <= 25.0; v += 0.25) {
    EXPECT_NEAR(tolerance(v, 10.0, inf, 10.0, Sigmoid::linear, 0.0), std::clamp(v / 10.0, 0.0, 1.0),
                1e-12)
        << v;
  }
  for (double h = 0.0; h < 1.2; h += 0.05) {
    const double d = (1.2 - h) / 0.6;
    EXPECT_NEAR(tolerance(h, 1.2, inf, 0.6), std::exp(-d * d * std::log(10.0)), 1e-12);
  }
}

// Bad arguments are errors naming the problem.
TEST(Tolerance, RejectsBadArguments) {
  EXPECT_THROW(tolerance(0.0, 1.0, 0.0), UsageError);
  EXPECT_THROW(tolerance(0.0, 0.0, 1.0, -1.0), UsageError);
  EXPECT_THROW(tolerance(2.0, 0.0, 1.0, 1.0, Sigmoid::gaussian, 0.0), UsageError);
  EXPECT_THROW(tolerance(0.5, 0.0, 1.0, 1.0, Sigmoid::gaussian, 1.0), UsageError);
  EXPECT_NO_THROW(tolerance(2.0, 0.0, 1.0, 1.0, Sigmoid::cosine, 0.0));
  EXPECT_EQ(sigmoid_from_name("long_tail"), Sigmoid::long_tail);
  try {
    sigmoid_from_name("logistic");
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("tanh_squared"), std::string::npos);
  }
}

}  // namespace
}  // namespace maxinfo::deep
