#include "maxinfo/core/score_aggregates.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/rng.hpp"

namespace maxinfo::core {

std::string_view aggregate_name(Aggregate a) {
  switch (a) {
    case Aggregate::mean:
      return "mean";
    case Aggregate::median:
      return "median";
    case Aggregate::iqm:
      return "iqm";
    case Aggregate::optimality_gap:
      return "optimality_gap";
  }
  return "?";
}

namespace {

void check_scores(const TaskScores& s, const char* what) {
  if (s.empty()) throw Error(std::string(what) + ": no tasks");
  for (const auto& runs : s)
    if (runs.empty()) throw Error(std::string(what) + ": a task with no runs");
}

// The interquartile mean of x, reordering x (two partial selections, no full sort).
double interquartile_mean_in_place(std::vector<double>& x) {
  const std::size_t n = x.size(), cut = n / 4;
  if (n == 0) return std::nan("");
  if (cut > 0) {
    std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(cut), x.end());
    std::nth_element(x.begin() + static_cast<std::ptrdiff_t>(cut),
                     x.begin() + static_cast<std::ptrdiff_t>(n - cut), x.end());
  }
  const double sum = std::accumulate(x.begin() + static_cast<std::ptrdiff_t>(cut),
                                     x.begin() + static_cast<std::ptrdiff_t>(n - cut), 0.0);
  return sum / static_cast<double>(n - 2 * cut);
}

double median_in_place(std::vector<double>& x) {
  const std::size_t n = x.size(), mid = n / 2;
  std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(mid), x.end());
  const double upper = x[mid];
  if (n % 2 == 1) return upper;
  return 0.5 * (*std::max_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(mid)) + upper);
}

// The four aggregates of s, with scratch buffers reused across bootstrap resamples.
struct AggregateScratch {
  std::vector<double> task_means, pooled;
  std::array<double, kAggregates> compute(const TaskScores& s, double gamma) {
    task_means.clear();
    pooled.clear();
    double gap = 0.0;
    for (const auto& runs : s) {
      double sum = 0.0;
      for (double v : runs) {
        sum += v;
        pooled.push_back(v);
        gap += std::max(0.0, gamma - v);
      }
      task_means.push_back(sum / static_cast<double>(runs.size()));
    }
    std::array<double, kAggregates> out{};
    out[0] = std::accumulate(task_means.begin(), task_means.end(), 0.0) /
             static_cast<double>(task_means.size());
    out[3] = gap / static_cast<double>(pooled.size());
    out[1] = median_in_place(task_means);
    out[2] = interquartile_mean_in_place(pooled);
    return out;
  }
};

// Fills r (shaped like s) with one stratified resample of s.
void resample(const TaskScores& s, Rng& rng, TaskScores& r) {
  for (std::size_t t = 0; t < s.size(); ++t)
    for (std::size_t i = 0; i < s[t].size(); ++i) r[t][i] = s[t][uniform_index(rng, s[t].size())];
}

Estimate with_interval(double value, std::vector<double> draws, double confidence) {
  return {value, interpolated_quantile(draws, 0.5 * (1.0 - confidence)),
          interpolated_quantile(std::move(draws), 0.5 * (1.0 + confidence))};
}

void check_options(const BootstrapOptions& o) {
  if (o.resamples < 1) throw Error("bootstrap: resamples must be at least 1");
  if (!(o.confidence > 0.0 && o.confidence < 1.0))
    throw Error("bootstrap: confidence must lie in (0, 1)");
}

}  // namespace

double interpolated_quantile(std::vector<double> x, double q) {
  if (x.empty()) throw Error("interpolated_quantile: no values");
  const double pos = q * static_cast<double>(x.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, x.size() - 1);
  std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(lo), x.end());
  const double a = x[lo];
  const double b =
      hi == lo ? a : *std::min_element(x.begin() + static_cast<std::ptrdiff_t>(hi), x.end());
  return a + (pos - static_cast<double>(lo)) * (b - a);
}

double interquartile_mean(std::span<const double> x) {
  std::vector<double> v(x.begin(), x.end());
  return interquartile_mean_in_place(v);
}

double aggregate(const TaskScores& s, Aggregate a, double gamma) {
  check_scores(s, "aggregate");
  AggregateScratch scratch;
  return scratch.compute(s, gamma)[static_cast<std::size_t>(a)];
}

std::array<Estimate, kAggregates> aggregates_with_intervals(const TaskScores& s,
                                                            const BootstrapOptions& o,
                                                            double gamma) {
  check_scores(s, "aggregates_with_intervals");
  check_options(o);
  AggregateScratch scratch;
  const std::array<double, kAggregates> point = scratch.compute(s, gamma);
  std::array<std::vector<double>, kAggregates> draws;
  for (auto& d : draws) d.reserve(o.resamples);
  Rng rng(o.seed);
  TaskScores r = s;
  for (std::size_t b = 0; b < o.resamples; ++b) {
    resample(s, rng, r);
    const std::array<double, kAggregates> v = scratch.compute(r, gamma);
    for (std::size_t k = 0; k < kAggregates; ++k) draws[k].push_back(v[k]);
  }
  std::array<Estimate, kAggregates> out;
  for (std::size_t k = 0; k < kAggregates; ++k)
    out[k] = with_interval(point[k], std::move(draws[k]), o.confidence);
  return out;
}

double probability_of_improvement(const TaskScores& x, const TaskScores& y) {
  check_scores(x, "probability_of_improvement");
  check_scores(y, "probability_of_improvement");
  if (x.size() != y.size())
    throw Error("probability_of_improvement: the two methods hold " + std::to_string(x.size()) +
                " and " + std::to_string(y.size()) + " tasks");
  double total = 0.0;
  for (std::size_t t = 0; t < x.size(); ++t) {
    double wins = 0.0;
    for (double a : x[t])
      for (double b : y[t]) wins += a > b ? 1.0 : (a == b ? 0.5 : 0.0);
    total += wins / static_cast<double>(x[t].size() * y[t].size());
  }
  return total / static_cast<double>(x.size());
}

Estimate probability_of_improvement_interval(const TaskScores& x, const TaskScores& y,
                                             const BootstrapOptions& o) {
  const double point = probability_of_improvement(x, y);
  check_options(o);
  Rng rng(o.seed);
  TaskScores rx = x, ry = y;
  std::vector<double> draws;
  draws.reserve(o.resamples);
  for (std::size_t b = 0; b < o.resamples; ++b) {
    for (std::size_t t = 0; t < x.size(); ++t) {
      for (std::size_t i = 0; i < x[t].size(); ++i)
        rx[t][i] = x[t][uniform_index(rng, x[t].size())];
      for (std::size_t i = 0; i < y[t].size(); ++i)
        ry[t][i] = y[t][uniform_index(rng, y[t].size())];
    }
    draws.push_back(probability_of_improvement(rx, ry));
  }
  return with_interval(point, std::move(draws), o.confidence);
}

std::vector<Estimate> performance_profile(const TaskScores& s, std::span<const double> taus,
                                          const BootstrapOptions& o) {
  check_scores(s, "performance_profile");
  check_options(o);
  auto profile = [&](const TaskScores& v, double tau) {
    double total = 0.0;
    for (const auto& runs : v) {
      const auto above = std::count_if(runs.begin(), runs.end(), [&](double x) { return x > tau; });
      total += static_cast<double>(above) / static_cast<double>(runs.size());
    }
    return total / static_cast<double>(v.size());
  };
  std::vector<std::vector<double>> draws(taus.size());
  Rng rng(o.seed);
  TaskScores r = s;
  for (std::size_t b = 0; b < o.resamples; ++b) {
    resample(s, rng, r);
    for (std::size_t k = 0; k < taus.size(); ++k) draws[k].push_back(profile(r, taus[k]));
  }
  std::vector<Estimate> out;
  for (std::size_t k = 0; k < taus.size(); ++k)
    out.push_back(with_interval(profile(s, taus[k]), std::move(draws[k]), o.confidence));
  return out;
}

}  // namespace maxinfo::core
