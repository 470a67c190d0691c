#include "maxinfo/tabular/dirichlet.hpp"

#include <cmath>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"

namespace maxinfo::tabular {

double digamma(double x) {
  if (!(x > 0.0) || !std::isfinite(x))
    fail("digamma: x must be positive and finite, got " + core::format_double(x));
  double acc = 0.0;
  while (x < 10.0) {  // ψ(x) = ψ(x + 1) − 1/x
    acc -= 1.0 / x;
    x += 1.0;
  }
  const double f = 1.0 / (x * x);
  // ψ(x) ~ log x − 1/(2x) − Σ B_2k / (2k x^{2k})
  return acc + std::log(x) - 0.5 / x -
         f * (1.0 / 12 - f * (1.0 / 120 - f * (1.0 / 252 - f * (1.0 / 240 - f * (1.0 / 132)))));
}

namespace {

// One outcome's share of the bracket: -(a/a0) log(a/a0) + (a/a0) ψ(a + 1).
inline double term(double a, double a0) {
  const double w = a / a0;
  return -w * std::log(w) + w * digamma(a + 1.0);
}

}  // namespace

double dirichlet_information_gain(std::span<const double> a) {
  double a0 = 0.0;
  for (double x : a) {
    if (!(x > 0.0) || !std::isfinite(x))
      usage_fail("Dirichlet concentration must be positive and finite, got " +
                 core::format_double(x));
    a0 += x;
  }
  if (a.empty()) usage_fail("Dirichlet concentration must have at least one entry");
  double sum = 0.0;
  for (double x : a) sum += term(x, a0);
  return std::max(0.0, sum - digamma(a0 + 1.0));  // ≥ 0 mathematically; clip rounding only
}

double dirichlet_information_gain_sparse(std::span<const double> counts, double prior,
                                         std::int64_t num_outcomes) {
  if (!(prior > 0.0) || !std::isfinite(prior))
    usage_fail("Dirichlet prior must be positive and finite, got " + core::format_double(prior));
  const auto k = static_cast<std::int64_t>(counts.size());
  if (num_outcomes < 1 || k > num_outcomes)
    usage_fail("Dirichlet: " + std::to_string(k) + " observed outcomes among " +
               std::to_string(num_outcomes));
  double a0 = prior * static_cast<double>(num_outcomes);
  for (double n : counts) a0 += n;
  double sum = static_cast<double>(num_outcomes - k) * term(prior, a0);
  for (double n : counts) sum += term(prior + n, a0);
  return std::max(0.0, sum - digamma(a0 + 1.0));
}

double gaussian_reward_information_gain(double kappa, double n) {
  return 0.5 * std::log1p(1.0 / (kappa + n));
}

}  // namespace maxinfo::tabular
