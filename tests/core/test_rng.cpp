#include "maxinfo/core/rng.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <span>
#include <utility>
#include <vector>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/parallel.hpp"
#include "maxinfo/core/ziggurat.hpp"

namespace {

// Mean and variance of n draws.
template <class Draw>
std::pair<double, double> moments(int n, Draw&& draw) {
  double s = 0, ss = 0;
  for (int i = 0; i < n; ++i) {
    const double x = draw();
    s += x;
    ss += x * x;
  }
  return {s / n, ss / n - (s / n) * (s / n)};
}

// Mean, variance and range of n uniform draws.
struct UniformSample {
  double mean, var, lo, hi;
};
template <class Draw>
UniformSample uniform_sample(int n, Draw&& draw) {
  double lo = 1, hi = 0;
  const auto [mean, var] = moments(n, [&] {
    const double u = draw();
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    return u;
  });
  return {mean, var, lo, hi};
}

using maxinfo::core::derive_seed;
using maxinfo::core::make_rng;
using maxinfo::core::Rng;

TEST(Rng, DeriveSeedIsDeterministic) {
  EXPECT_EQ(derive_seed(42, {1, 2, 3}), derive_seed(42, {1, 2, 3}));
  Rng a = make_rng(7, {3, 5});
  Rng b = make_rng(7, {3, 5});
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a(), b());
}

TEST(Rng, DeriveSeedIsOrderAndLengthSensitive) {
  EXPECT_NE(derive_seed(42, {1, 2}), derive_seed(42, {2, 1}));
  EXPECT_NE(derive_seed(42, {}), derive_seed(42, {0}));
  EXPECT_NE(derive_seed(42, {0}), derive_seed(42, {0, 0}));
  EXPECT_NE(derive_seed(42, {1}), derive_seed(43, {1}));
}

TEST(Rng, DeriveSeedDistinctAcrossTenThousandCombos) {
  std::set<std::uint64_t> seeds;
  for (std::uint64_t rep = 0; rep < 100; ++rep) {
    for (std::uint64_t pol = 0; pol < 20; ++pol) {
      for (std::uint64_t purpose = 1; purpose <= 5; ++purpose) {
        seeds.insert(derive_seed(2024, {rep, pol, purpose}));
      }
    }
  }
  EXPECT_EQ(seeds.size(), 10000u);
}

// Standard error of the mean is sqrt(1/12/n) ~ 2.9e-4 at n = 1e6, so the margins are 5 sigma.
TEST(Rng, Uniform01MeanAndVariance) {
  Rng rng = make_rng(1, {maxinfo::core::stream_id(maxinfo::core::StreamPurpose::noise)});
  const UniformSample u = uniform_sample(1'000'000, [&] { return maxinfo::core::uniform01(rng); });
  EXPECT_NEAR(u.mean, 0.5, 1.5e-3);
  EXPECT_NEAR(u.var, 1.0 / 12.0, 1e-3);
  EXPECT_GE(u.lo, 0.0);
  EXPECT_LT(u.hi, 1.0);
}

// open_uniform01 never returns 0 (so its log is finite) and is uniform: mean 1/2, variance 1/12.
TEST(Rng, OpenUniformStaysInsideTheIntervalWithUniformMoments) {
  Rng rng = make_rng(3, {5});
  const UniformSample u =
      uniform_sample(1'000'000, [&] { return maxinfo::core::open_uniform01(rng); });
  EXPECT_NEAR(u.mean, 0.5, 1.5e-3);
  EXPECT_NEAR(u.var, 1.0 / 12.0, 1e-3);
  EXPECT_GT(u.lo, 0.0);
  EXPECT_LT(u.hi, 1.0);
}

TEST(Rng, StandardNormalMoments) {
  Rng rng = make_rng(2, {5});
  const int n = 1'000'000;
  double sum = 0, sum2 = 0;
  int beyond = 0;
  for (int i = 0; i < n; ++i) {
    const double z = maxinfo::core::standard_normal(rng);
    sum += z;
    sum2 += z * z;
    if (std::abs(z) > 1.96) ++beyond;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  // SE(mean) = 1e-3, SE(var) ~ sqrt(2/n) = 1.4e-3, SE(fraction) = sqrt(.05*.95/n) = 2.2e-4.
  EXPECT_NEAR(mean, 0.0, 5e-3);
  EXPECT_NEAR(var, 1.0, 7e-3);
  EXPECT_NEAR(static_cast<double>(beyond) / n, 0.05, 1.1e-3);
}

TEST(Rng, StandardGumbelMoments) {
  Rng rng = make_rng(3, {1});
  const int n = 400'000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double g = maxinfo::core::standard_gumbel(rng);
    ASSERT_TRUE(std::isfinite(g));
    sum += g;
    sum2 += g * g;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  const double pi = 3.14159265358979323846;
  // Mean is the Euler-Mascheroni constant, variance pi^2/6 (SE(mean) ~ 2e-3).
  EXPECT_NEAR(mean, 0.5772156649, 1e-2);
  EXPECT_NEAR(var, pi * pi / 6.0, 3e-2);
}

TEST(Rng, UniformIndexIsUnbiased) {
  Rng rng = make_rng(4, {2});
  const std::size_t k = 7;
  const int n = 700'000;
  std::vector<int> counts(k, 0);
  for (int i = 0; i < n; ++i) {
    const std::size_t j = maxinfo::core::uniform_index(rng, k);
    ASSERT_LT(j, k);
    ++counts[j];
  }
  double chi2 = 0;
  const double expected = static_cast<double>(n) / k;
  for (int c : counts) chi2 += (c - expected) * (c - expected) / expected;
  // 6 degrees of freedom: P(chi2 > 22.46) = 0.001.
  EXPECT_LT(chi2, 22.46);
  EXPECT_THROW(maxinfo::core::uniform_index(rng, 0), maxinfo::Error);
  EXPECT_EQ(maxinfo::core::uniform_index(rng, 1), 0u);
}

TEST(Rng, ParallelStreamsMatchAcrossThreadCounts) {
  const std::size_t tasks = 64;
  const auto run = [&](std::size_t threads) {
    std::vector<double> out(tasks);
    maxinfo::core::parallel_for(tasks, threads, [&](std::size_t i) {
      Rng rng = make_rng(99, {i, maxinfo::core::stream_id(maxinfo::core::StreamPurpose::policy)});
      double s = 0;
      for (int j = 0; j < 1000; ++j) s += maxinfo::core::standard_normal(rng);
      out[i] = s;
    });
    return out;
  };
  const std::vector<double> one = run(1);
  const std::vector<double> four = run(4);
  EXPECT_EQ(one, four);
  EXPECT_NE(one[0], one[1]);
}

}  // namespace

// The ziggurat's normals: moments, the 5% two-sided tail, the mass beyond the tail start r =
// 3.654 (drawn by the base layer's tail sampler: 2.58e-4), and the Kolmogorov-Smirnov distance
// to Φ over 400k draws (a wrong layer table or wedge test moves it well past 3e-3).
TEST(Rng, ZigguratNormalMatchesTheNormalDistribution) {
  Rng rng = make_rng(2, {6});
  const int n = 400'000;
  std::vector<double> z(n);
  double sum = 0, sum2 = 0, sum4 = 0;
  int beyond = 0, tail = 0;
  for (int i = 0; i < n; ++i) {
    z[i] = maxinfo::core::ziggurat_normal(rng);
    sum += z[i];
    sum2 += z[i] * z[i];
    sum4 += z[i] * z[i] * z[i] * z[i];
    if (std::abs(z[i]) > 1.96) ++beyond;
    if (std::abs(z[i]) > 3.6541528853610088) ++tail;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 8e-3);
  EXPECT_NEAR(var, 1.0, 1.1e-2);
  EXPECT_NEAR(sum4 / n, 3.0, 0.06);  // SE of the 4th moment: sqrt(96 / n) = 0.015
  EXPECT_NEAR(static_cast<double>(beyond) / n, 0.05, 1.8e-3);
  // expected 2Φ(−r) n = 103, Poisson sd 10
  EXPECT_NEAR(tail, 2.0 * 0.5 * std::erfc(3.6541528853610088 / std::sqrt(2.0)) * n, 45.0);
  std::sort(z.begin(), z.end());
  double ks = 0.0;
  for (int i = 0; i < n; ++i) {
    const double cdf = 0.5 * std::erfc(-z[i] / std::sqrt(2.0));
    ks = std::max({ks, std::abs(cdf - static_cast<double>(i) / n),
                   std::abs(cdf - static_cast<double>(i + 1) / n)});
  }
  EXPECT_LT(ks, 1.63 / std::sqrt(static_cast<double>(n)));  // the KS test's 1% critical value
}

// Gamma(shape) has mean = var = shape, Beta(2, 5) mean 2/7 and variance ab/((a+b)²(a+b+1)) =
// 10/392; both for the polar-normal draws and for the ziggurat-normal ones.
TEST(Rng, GammaAndBetaMomentsMatchClosedForms) {
  using namespace maxinfo::core;
  Rng rng = make_rng(9, {4});
  for (const bool ziggurat : {false, true}) {
    for (double shape : {0.5, 1.0, 3.5}) {
      const int n = 200000;
      const auto [m, var] = moments(n, [&] {
        return ziggurat ? standard_gamma_ziggurat(rng, shape) : standard_gamma(rng, shape);
      });
      // the Monte-Carlo sd of the mean is sqrt(shape / n) (~0.002)
      EXPECT_NEAR(m, shape, 5 * std::sqrt(shape / n)) << shape << " " << ziggurat;
      EXPECT_NEAR(var, shape, 0.03 * shape + 0.01) << shape << " " << ziggurat;
    }
    const double a = 2.0, b = 5.0;
    const auto [m, var] = moments(100000, [&] {
      return ziggurat ? beta_variate_ziggurat(rng, a, b) : beta_variate(rng, a, b);
    });
    EXPECT_NEAR(m, a / (a + b), 0.003) << ziggurat;
    EXPECT_NEAR(var, 10.0 / 392.0, 1e-3) << ziggurat;
  }
}

namespace {

using maxinfo::core::BetaShape;
using maxinfo::core::GammaShape;

// Kolmogorov–Smirnov distance of draws to a CDF.
template <class Cdf>
double ks_distance(std::vector<double> x, Cdf&& cdf) {
  std::sort(x.begin(), x.end());
  const double n = static_cast<double>(x.size());
  double ks = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double f = cdf(x[i]);
    ks = std::max({ks, std::abs(f - static_cast<double>(i) / n),
                   std::abs(f - static_cast<double>(i + 1) / n)});
  }
  return ks;
}

// P(Poisson(x) >= n) = Gamma(n, 1)'s CDF at x, for integer n >= 1.
double erlang_cdf(int n, double x) {
  if (x <= 0) return 0.0;
  double below = 0.0;  // P(Poisson(x) < n)
  for (int k = 0; k < n; ++k) below += std::exp(-x + k * std::log(x) - std::lgamma(k + 1.0));
  return 1.0 - below;
}

// Beta(a, b)'s CDF for integers a, b >= 1: P(Binomial(a + b − 1, x) >= a).
double beta_cdf(int a, int b, double x) {
  if (x <= 0) return 0.0;
  if (x >= 1) return 1.0;
  const int n = a + b - 1;
  double s = 0.0;
  for (int j = a; j <= n; ++j) {
    s += std::exp(std::lgamma(n + 1.0) - std::lgamma(j + 1.0) - std::lgamma(n - j + 1.0) +
                  j * std::log(x) + (n - j) * std::log1p(-x));
  }
  return s;
}

}  // namespace

// The cached-constant path (gamma_shape + standard_gamma_ziggurat, beta_variates_ziggurat, its
// tighter squeeze) must consume the stream exactly as the per-call functions do and return the
// same values, for boosted (< 1), small and huge shapes alike.
TEST(Rng, CachedGammaShapesDrawWhatThePerCallFunctionsDraw) {
  using namespace maxinfo::core;
  for (const double shape : {0.3, 0.5, 1.0, 1.7, 3.5, 20.0, 1e3, 1e6}) {
    Rng a = make_rng(11, {static_cast<std::uint64_t>(shape * 10)});
    Rng b = a;
    const GammaShape s = gamma_shape(shape);
    int differ = 0;
    for (int i = 0; i < 200'000; ++i)
      differ += standard_gamma_ziggurat(a, shape) != standard_gamma_ziggurat(b, s) ? 1 : 0;
    EXPECT_EQ(differ, 0) << shape;
    EXPECT_TRUE(a == b) << shape;  // the same number of engine draws
  }
  const std::vector<std::pair<double, double>> ab = {{1, 1},   {0.5, 2}, {3, 0.7},   {40, 4},
                                                     {1e4, 2}, {2, 1e4}, {1.5, 1.5}, {300, 700}};
  std::vector<BetaShape> shapes;
  for (const auto& [x, y] : ab) shapes.push_back(beta_shape(x, y));
  Rng a = make_rng(12, {1});
  Rng b = a;
  std::vector<double> batch(ab.size());
  int differ = 0;
  for (int k = 0; k < 20'000; ++k) {
    beta_variates_ziggurat(a, shapes, batch);
    for (std::size_t i = 0; i < ab.size(); ++i)
      differ += batch[i] != beta_variate_ziggurat(b, ab[i].first, ab[i].second) ? 1 : 0;
  }
  EXPECT_EQ(differ, 0);
  EXPECT_TRUE(a == b);
  std::vector<double> z(1000);
  ziggurat_normals(a, z);
  for (double v : z) differ += v != ziggurat_normal(b) ? 1 : 0;
  EXPECT_EQ(differ, 0);
  EXPECT_TRUE(a == b);
  EXPECT_THROW(gamma_shape(0.0), maxinfo::Error);
  EXPECT_THROW(gamma_shape(std::nan("")), maxinfo::Error);
  EXPECT_THROW(beta_variates_ziggurat(a, shapes, std::span<double>(batch.data(), 2)),
               maxinfo::Error);
}

// One engine draw per candidate: the squeeze uniform's leading byte rides on the normal's word,
// and its other bits are drawn only when that byte cannot decide. So a large shape (acceptance
// about 99.9%) costs about 1.01 draws per gamma, a small one a little more; the two-word scheme
// (a normal, then a uniform) costs at least 2.
TEST(Rng, GammaDrawsUseAboutOneEngineDrawPerCandidate) {
  using namespace maxinfo::core;
  for (const auto& [shape, most] :
       {std::pair{1e4, 1.04}, std::pair{40.0, 1.05}, std::pair{3.0, 1.3}, std::pair{1.0, 1.5}}) {
    Rng a = make_rng(14, {static_cast<std::uint64_t>(shape)});
    Rng b = a;
    const int n = 20'000;
    for (int i = 0; i < n; ++i) standard_gamma_ziggurat(a, shape);
    long draws = 0;
    while (!(a == b) && draws < 4L * n) {
      b();
      ++draws;
    }
    EXPECT_TRUE(a == b) << shape;
    EXPECT_LT(static_cast<double>(draws) / n, most) << shape;
    EXPECT_GE(draws, n) << shape;
  }
}

// The cached-constant draws against closed-form CDFs: KS over 200k draws at the 1% critical value
// 1.63/sqrt(n) = 0.0036, for Gamma(1/2) (CDF erf(sqrt(x)), the U^(1/a) boost), Gamma(1), Gamma(3),
// Gamma(40), Beta(2, 5) and Beta(30, 4) (binomial tail sums), and the moments of Gamma(1e4).
TEST(Rng, CachedGammaShapesMatchTheirDistributions) {
  using namespace maxinfo::core;
  const int n = 200'000;
  const double critical = 1.63 / std::sqrt(static_cast<double>(n));
  Rng rng = make_rng(13, {1});
  const auto gammas = [&](double shape) {
    const GammaShape s = gamma_shape(shape);
    std::vector<double> x(n);
    for (double& v : x) v = standard_gamma_ziggurat(rng, s);
    return x;
  };
  EXPECT_LT(ks_distance(gammas(0.5), [](double x) { return std::erf(std::sqrt(x)); }), critical);
  for (const int shape : {1, 3, 40}) {
    EXPECT_LT(ks_distance(gammas(shape), [&](double x) { return erlang_cdf(shape, x); }), critical)
        << shape;
  }
  const std::vector<double> big = gammas(1e4);
  double mean = 0, var = 0;
  for (double v : big) mean += v / n;
  for (double v : big) var += (v - mean) * (v - mean) / n;
  EXPECT_NEAR(mean, 1e4, 5 * std::sqrt(1e4 / n));  // mean = var = shape
  EXPECT_NEAR(var, 1e4, 0.03 * 1e4);
  // Two arms per batch, as Thompson sampling draws them.
  const std::vector<BetaShape> shapes = {beta_shape(2, 5), beta_shape(30, 4)};
  std::vector<double> first(n), second(n), pair(2);
  for (int k = 0; k < n; ++k) {
    beta_variates_ziggurat(rng, shapes, pair);
    first[static_cast<std::size_t>(k)] = pair[0];
    second[static_cast<std::size_t>(k)] = pair[1];
  }
  EXPECT_LT(ks_distance(first, [](double x) { return beta_cdf(2, 5, x); }), critical);
  EXPECT_LT(ks_distance(second, [](double x) { return beta_cdf(30, 4, x); }), critical);
}
