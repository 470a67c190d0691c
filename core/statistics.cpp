#include "maxinfo/core/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"
#include "maxinfo/core/rng.hpp"

namespace maxinfo::core {
namespace {

// Continued fraction for the regularised incomplete beta I_x(a, b) (modified Lentz), valid for
// x < (a + 1) / (a + b + 2); the caller uses the symmetry I_x(a, b) = 1 − I_{1−x}(b, a) otherwise.
double beta_continued_fraction(double a, double b, double x) {
  constexpr double tiny = 1e-300;
  double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::abs(d) < tiny) d = tiny;
  d = 1.0 / d;
  double f = d;
  for (int m = 1; m <= 500; ++m) {
    const double m2 = 2.0 * m;
    double num = m * (b - m) * x / ((a + m2 - 1.0) * (a + m2));
    d = 1.0 + num * d;
    c = 1.0 + num / c;
    d = 1.0 / (std::abs(d) < tiny ? tiny : d);
    c = std::abs(c) < tiny ? tiny : c;
    f *= d * c;
    num = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1.0));
    d = 1.0 + num * d;
    c = 1.0 + num / c;
    d = 1.0 / (std::abs(d) < tiny ? tiny : d);
    c = std::abs(c) < tiny ? tiny : c;
    const double delta = d * c;
    f *= delta;
    if (std::abs(delta - 1.0) < 1e-15) break;
  }
  return f;
}

double incomplete_beta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double log_front =
      std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  if (x < (a + 1.0) / (a + b + 2.0))
    return std::exp(log_front) * beta_continued_fraction(a, b, x) / a;
  return 1.0 - std::exp(log_front) * beta_continued_fraction(b, a, 1.0 - x) / b;
}

void require_df(double df) {
  if (!(df > 0.0) || !std::isfinite(df)) {
    throw Error("student t: degrees of freedom must be positive and finite, got " +
                format_double(df));
  }
}

}  // namespace

double mean(std::span<const double> x) {
  if (x.empty()) return 0.0;
  double s = 0.0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}

double sample_sd(std::span<const double> x) {
  if (x.size() < 2) return 0.0;
  const double m = mean(x);
  double ss = 0.0;
  for (double v : x) ss += (v - m) * (v - m);
  return std::sqrt(ss / static_cast<double>(x.size() - 1));
}

double standard_error(std::span<const double> x) {
  if (x.size() < 2) return 0.0;
  return sample_sd(x) / std::sqrt(static_cast<double>(x.size()));
}

double student_t_cdf(double t, double df) {
  require_df(df);
  if (std::isnan(t)) throw Error("student t: the argument is NaN");
  if (std::isinf(t)) return t > 0 ? 1.0 : 0.0;
  const double tail = 0.5 * incomplete_beta(0.5 * df, 0.5, df / (df + t * t));
  return t > 0 ? 1.0 - tail : tail;
}

double student_t_quantile(double p, double df) {
  require_df(df);
  if (!(p > 0.0 && p < 1.0)) {
    throw Error("student t quantile: p must lie in (0, 1), got " + format_double(p));
  }
  if (p == 0.5) return 0.0;
  // Bracket then bisect: the cdf is monotone, so this is robust for every df.
  double lo = -1.0, hi = 1.0;
  while (student_t_cdf(lo, df) > p) lo *= 2.0;
  while (student_t_cdf(hi, df) < p) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-12 * std::max(1.0, std::abs(hi)); ++i) {
    const double mid = 0.5 * (lo + hi);
    (student_t_cdf(mid, df) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

MeanInterval mean_interval(std::span<const double> x) {
  MeanInterval r;
  r.n = x.size();
  r.mean = mean(x);
  r.se = standard_error(x);
  const double half =
      x.size() < 2 ? 0.0 : student_t_quantile(0.975, static_cast<double>(x.size() - 1)) * r.se;
  r.lower = r.mean - half;
  r.upper = r.mean + half;
  return r;
}

double paired_t_test_less(std::span<const double> a, std::span<const double> b) {
  if (a.size() != b.size() || a.size() < 2) {
    throw Error("paired t test: needs two samples of equal size >= 2, got " +
                std::to_string(a.size()) + " and " + std::to_string(b.size()));
  }
  std::vector<double> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) d[i] = a[i] - b[i];
  const double se = standard_error(d);
  const double m = mean(d);
  if (se == 0.0) return m < 0.0 ? 0.0 : 1.0;
  return student_t_cdf(m / se, static_cast<double>(d.size() - 1));
}

PowerLawFit fit_power_law(std::span<const double> t, std::span<const double> y, double t_min,
                          double t_max) {
  if (t.size() != y.size()) throw Error("power-law fit: t and y differ in length");
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!(t[i] >= t_min && t[i] <= t_max) || !(t[i] > 0.0) || !(y[i] > 0.0)) continue;
    const double lx = std::log(t[i]), ly = std::log(y[i]);
    n += 1;
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
    syy += ly * ly;
  }
  const double vxx = sxx - sx * sx / n, vxy = sxy - sx * sy / n, vyy = syy - sy * sy / n;
  if (n < 2 || !(vxx > 0.0)) {
    throw Error("power-law fit: fewer than two distinct points with t in [" + format_double(t_min) +
                ", " + format_double(t_max) + "] and y > 0");
  }
  PowerLawFit fit;
  fit.exponent = vxy / vxx;
  fit.coefficient = std::exp((sy - fit.exponent * sx) / n);
  fit.r_squared = vyy > 0.0 ? vxy * vxy / (vxx * vyy) : 1.0;
  return fit;
}

ExponentEstimate fit_exponent_over_replicates(std::span<const double> t,
                                              const std::vector<std::vector<double>>& curves,
                                              double t_min, double t_max, std::uint64_t seed,
                                              int resamples) {
  if (curves.empty()) throw Error("exponent fit: no replicates");
  const std::size_t R = curves.size(), n = t.size();
  for (const auto& c : curves) {
    if (c.size() != n) throw Error("exponent fit: a replicate's curve differs in length from t");
  }
  std::vector<double> m(n, 0.0);
  auto mean_curve = [&](auto pick) {
    std::fill(m.begin(), m.end(), 0.0);
    for (std::size_t r = 0; r < R; ++r) {
      const auto& c = curves[pick(r)];
      for (std::size_t i = 0; i < n; ++i) m[i] += c[i];
    }
    for (double& v : m) v /= static_cast<double>(R);
  };
  ExponentEstimate est;
  mean_curve([](std::size_t r) { return r; });
  est.exponent = fit_power_law(t, m, t_min, t_max).exponent;
  est.lower = est.upper = est.exponent;
  if (R < 2 || resamples < 2) return est;
  Rng rng = make_rng(seed, {0xB007});
  std::vector<std::size_t> pick(R);
  std::vector<double> b;
  b.reserve(static_cast<std::size_t>(resamples));
  for (int k = 0; k < resamples; ++k) {
    for (auto& p : pick) p = uniform_index(rng, R);
    mean_curve([&](std::size_t r) { return pick[r]; });
    try {
      b.push_back(fit_power_law(t, m, t_min, t_max).exponent);
    } catch (const Error&) {
      // a resample whose mean curve is zero on the window carries no slope; skip it
    }
  }
  if (b.size() < 2) return est;
  std::sort(b.begin(), b.end());
  auto q = [&](double p) {
    const double pos = p * static_cast<double>(b.size() - 1);
    const auto i = static_cast<std::size_t>(pos);
    const double f = pos - static_cast<double>(i);
    return i + 1 < b.size() ? b[i] * (1 - f) + b[i + 1] * f : b[i];
  };
  est.lower = q(0.025);
  est.upper = q(0.975);
  return est;
}

}  // namespace maxinfo::core
