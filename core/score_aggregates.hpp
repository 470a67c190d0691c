#pragma once
// Aggregate statistics of normalised scores across tasks, as the field reports them (Agarwal et
// al. 2021, "Deep RL at the edge of the statistical precipice", and its library rliable): mean,
// median, interquartile mean and optimality gap, the probability of improvement, performance
// profiles, each with a stratified bootstrap interval (runs resampled within each task).
// docs/theory.md §6 has the definitions.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace maxinfo::core {

/// One method's normalised scores: runs[t] holds its runs' scores on task t. Every method that is
/// compared uses the same task order; a task may hold any number (≥ 1) of runs.
using TaskScores = std::vector<std::vector<double>>;

/// The four aggregates of rliable, in this order everywhere.
enum class Aggregate : std::size_t { mean = 0, median = 1, iqm = 2, optimality_gap = 3 };
inline constexpr std::size_t kAggregates = 4;
/// "mean", "median", "iqm", "optimality_gap".
std::string_view aggregate_name(Aggregate a);

/// The interquartile mean: the mean of x with floor(n/4) values cut from each end of the sorted
/// order (scipy's trim_mean(x, 0.25), which rliable uses); the plain mean below 4 values.
double interquartile_mean(std::span<const double> x);

/// An aggregate of s: mean = the mean over tasks of each task's mean; median = the median of the
/// task means; iqm = the interquartile mean of every run of every task pooled; optimality_gap =
/// the mean over every run of max(0, gamma − score) (gamma = 1: the normalised target).
double aggregate(const TaskScores& s, Aggregate a, double gamma = 1.0);

/// A point estimate with its percentile interval.
struct Estimate {
  double value = 0.0, lower = 0.0, upper = 0.0;
};

/// How a stratified bootstrap draws: resample b draws, task by task in order and then run by run,
/// uniform_index(rng, runs of that task) from an Rng seeded with `seed` (for two methods: every
/// index of the first, then every index of the second, within each task). The interval is the
/// (1 − confidence)/2 and (1 + confidence)/2 quantiles of the resampled statistics, linearly
/// interpolated between order statistics (numpy's default percentile).
struct BootstrapOptions {
  std::size_t resamples = 2000;
  std::uint64_t seed = 0;
  double confidence = 0.95;
};

/// The four aggregates of s (Aggregate order), each with its stratified bootstrap interval from
/// the same resamples.
std::array<Estimate, kAggregates> aggregates_with_intervals(const TaskScores& s,
                                                            const BootstrapOptions& o,
                                                            double gamma = 1.0);

/// The probability of improvement P(X > Y): the mean over tasks of the Mann–Whitney statistic
/// (1/nm) Σ_i Σ_j [x_i > y_j] + ½[x_i = y_j]. x and y must hold the same tasks.
double probability_of_improvement(const TaskScores& x, const TaskScores& y);
/// probability_of_improvement with the interval of a bootstrap that resamples x's and y's runs
/// independently within each task.
Estimate probability_of_improvement_interval(const TaskScores& x, const TaskScores& y,
                                             const BootstrapOptions& o);

/// The performance profile at each tau: the mean over tasks of the fraction of the task's runs
/// whose score exceeds tau (rliable's score distribution; the same as the fraction of all runs
/// when every task holds as many runs), with stratified bootstrap intervals.
std::vector<Estimate> performance_profile(const TaskScores& s, std::span<const double> taus,
                                          const BootstrapOptions& o);

/// The q-quantile (0 ≤ q ≤ 1) of x, linearly interpolated between order statistics (numpy's
/// default); x must not be empty.
double interpolated_quantile(std::vector<double> x, double q);

}  // namespace maxinfo::core
