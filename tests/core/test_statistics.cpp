#include "maxinfo/core/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/rng.hpp"

namespace {

using namespace maxinfo::core;

TEST(Statistics, StudentTQuantilesMatchTables) {
  EXPECT_NEAR(student_t_quantile(0.975, 1), 12.706204736, 1e-7);
  EXPECT_NEAR(student_t_quantile(0.975, 9), 2.262157163, 1e-8);
  EXPECT_NEAR(student_t_quantile(0.975, 19), 2.093024054, 1e-8);
  EXPECT_NEAR(student_t_quantile(0.95, 4), 2.131846786, 1e-8);
  EXPECT_NEAR(student_t_quantile(0.025, 9), -2.262157163, 1e-8);
  EXPECT_NEAR(student_t_cdf(0.0, 3), 0.5, 1e-14);
  // df = 2 has the closed form F(t) = 1/2 + t / (2 sqrt(t² + 2)).
  for (double t : {-3.0, -0.5, 0.7, 4.0})
    EXPECT_NEAR(student_t_cdf(t, 2), 0.5 + t / (2 * std::sqrt(t * t + 2)), 1e-12);
  EXPECT_THROW(student_t_quantile(1.0, 3), maxinfo::Error);
  EXPECT_THROW(student_t_cdf(1.0, 0.0), maxinfo::Error);
}

TEST(Statistics, MeanIntervalAndStandardError) {
  const std::vector<double> x = {1, 2, 3, 4, 5};
  const MeanInterval m = mean_interval(x);
  EXPECT_DOUBLE_EQ(m.mean, 3.0);
  EXPECT_NEAR(m.se, std::sqrt(2.5 / 5), 1e-14);
  EXPECT_NEAR(m.upper - m.mean, 2.776445105 * m.se, 1e-8);
  EXPECT_DOUBLE_EQ(standard_error(std::vector<double>{7.0}), 0.0);
}

TEST(Statistics, PairedTestDetectsAShiftAndNotNoise) {
  Rng rng = make_rng(3, {1});
  std::vector<double> a(30), b(30), c(30);
  for (int i = 0; i < 30; ++i) {
    const double common = 5 * standard_normal(rng);  // shared between pairs: pairing removes it
    a[i] = common + 0.0 + 0.3 * standard_normal(rng);
    b[i] = common + 0.5 + 0.3 * standard_normal(rng);
    c[i] = common + 0.0 + 0.3 * standard_normal(rng);
  }
  EXPECT_LT(paired_t_test_less(a, b), 1e-4);
  EXPECT_GT(paired_t_test_less(a, c), 0.01);
  EXPECT_GT(paired_t_test_less(b, a), 0.99);
}

TEST(Statistics, PowerLawFitRecoversExponent) {
  std::vector<double> t, y;
  for (int i = 1; i <= 1000; ++i) {
    t.push_back(i);
    y.push_back(3.0 * std::pow(i, 0.6));
  }
  const PowerLawFit f = fit_power_law(t, y, 100, 1000);
  EXPECT_NEAR(f.exponent, 0.6, 1e-12);
  EXPECT_NEAR(f.coefficient, 3.0, 1e-10);
  EXPECT_NEAR(f.r_squared, 1.0, 1e-12);
  EXPECT_THROW(fit_power_law(t, std::vector<double>(1000, 0.0), 100, 1000), maxinfo::Error);
}

TEST(Statistics, BootstrapExponentIntervalCoversTruthAndIsDeterministic) {
  Rng rng = make_rng(5, {2});
  std::vector<double> t;
  for (int i = 1; i <= 500; ++i) t.push_back(i);
  std::vector<std::vector<double>> curves(15);
  for (auto& c : curves) {
    const double scale = std::exp(0.3 * standard_normal(rng));  // replicate-level variation
    for (double ti : t) c.push_back(scale * std::pow(ti, 0.7) * (1 + 0.02 * standard_normal(rng)));
  }
  const ExponentEstimate e = fit_exponent_over_replicates(t, curves, 50, 500, 11);
  EXPECT_NEAR(e.exponent, 0.7, 0.01);
  EXPECT_LE(e.lower, e.exponent);
  EXPECT_GE(e.upper, e.exponent);
  EXPECT_LT(e.upper - e.lower, 0.05);
  const ExponentEstimate again = fit_exponent_over_replicates(t, curves, 50, 500, 11);
  EXPECT_EQ(e.lower, again.lower);
  EXPECT_EQ(e.upper, again.upper);
}

}  // namespace
