// Summary statistics over replicates: means, standard errors, t intervals, paired tests, and the
// fitted exponent b of a curve R_t ≈ a·t^b, shared by the bandit, tabular and deep reports.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace maxinfo::core {

/// Arithmetic mean; 0 for an empty span.
double mean(std::span<const double> x);
/// Sample standard deviation (n − 1 denominator); 0 when n < 2.
double sample_sd(std::span<const double> x);
/// Standard error of the mean: sd / √n; 0 when n < 2.
double standard_error(std::span<const double> x);

/// The p-quantile of Student's t with df > 0 degrees of freedom (p in (0, 1)), to ~1e-10.
double student_t_quantile(double p, double df);
/// P(T ≤ t) for Student's t with df > 0 degrees of freedom.
double student_t_cdf(double t, double df);

/// A mean with its 95% t interval.
struct MeanInterval {
  /// The mean, its standard error and the interval's bounds (lower = upper = mean when n < 2).
  double mean = 0.0, se = 0.0, lower = 0.0, upper = 0.0;
  /// The number of values.
  std::size_t n = 0;
};
/// mean ± t_{0.975, n−1}·se (the interval collapses to the mean when n < 2).
MeanInterval mean_interval(std::span<const double> x);

/// Paired one-sided t test of H1: mean(a − b) < 0; returns the p-value. Sizes must match, n ≥ 2.
/// A zero variance of the differences gives p = 0 if every difference is negative, else 1.
double paired_t_test_less(std::span<const double> a, std::span<const double> b);

/// Least-squares fit of log y = log a + b log t; t and y positive, same length, at least 2.
struct PowerLawFit {
  double exponent = 0.0;     // b
  double coefficient = 0.0;  // a
  /// R² of the fit on the log-log scale (1 when every log y is equal).
  double r_squared = 0.0;
};
/// Fits y ≈ a·t^b on the pairs with t in [t_min, t_max] and y > 0 (the others are skipped);
/// throws Error if fewer than two pairs with distinct t remain, or t and y differ in length.
PowerLawFit fit_power_law(std::span<const double> t, std::span<const double> y, double t_min,
                          double t_max);

/// The exponent b of the MEAN curve over replicates, with a 95% bootstrap interval from
/// resampling whole replicates (curves[r][i] is replicate r at t[i]); deterministic given seed.
struct ExponentEstimate {
  /// b from the mean curve, and the 2.5% and 97.5% quantiles of the bootstrap b's.
  double exponent = 0.0, lower = 0.0, upper = 0.0;
};
/// Fits b (see ExponentEstimate); the interval is [b, b] if R < 2 or resamples < 2. Throws Error
/// for no curves, a curve whose length differs from t's, or < 2 usable pairs in the window.
ExponentEstimate fit_exponent_over_replicates(std::span<const double> t,
                                              const std::vector<std::vector<double>>& curves,
                                              double t_min, double t_max, std::uint64_t seed,
                                              int resamples = 1000);

}  // namespace maxinfo::core
