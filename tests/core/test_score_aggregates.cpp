// The aggregates across tasks (core/score_aggregates.hpp) against hand computations and against
// an independent, naive implementation of the stratified bootstrap in this file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/rng.hpp"
#include "maxinfo/core/score_aggregates.hpp"

namespace maxinfo::core {
namespace {

TEST(ScoreAggregates, InterquartileMeanCutsAQuarterFromEachEnd) {
  // 1..8: cut 2 from each end, mean(3, 4, 5, 6) = 4.5
  EXPECT_DOUBLE_EQ(interquartile_mean(std::vector<double>{8, 3, 1, 6, 2, 7, 5, 4}), 4.5);
  // 1..4: cut 1, mean(2, 3); 9 values: cut 2, mean of the middle 5
  EXPECT_DOUBLE_EQ(interquartile_mean(std::vector<double>{4, 1, 3, 2}), 2.5);
  EXPECT_DOUBLE_EQ(interquartile_mean(std::vector<double>{0, 0, 1, 2, 3, 4, 5, 100, 100}), 3.0);
  // below 4 values nothing is cut
  EXPECT_DOUBLE_EQ(interquartile_mean(std::vector<double>{1, 2, 10}), 13.0 / 3.0);
}

TEST(ScoreAggregates, TheFourAggregatesMatchHandValues) {
  // task 0 runs {0.2, 0.4, 0.9}, task 1 {0.0, 1.2, 0.6}, task 2 {0.5, 0.5, 0.5}
  const TaskScores s = {{0.2, 0.4, 0.9}, {0.0, 1.2, 0.6}, {0.5, 0.5, 0.5}};
  // task means 0.5, 0.6, 0.5
  EXPECT_NEAR(aggregate(s, Aggregate::mean), 1.6 / 3.0, 1e-15);
  EXPECT_NEAR(aggregate(s, Aggregate::median), 0.5, 1e-15);
  // 9 runs sorted 0, .2, .4, .5, .5, .5, .6, .9, 1.2: cut 2 each end, mean(.4, .5, .5, .5, .6)
  EXPECT_NEAR(aggregate(s, Aggregate::iqm), 2.5 / 5.0, 1e-15);
  // gaps max(0, 1 − x): .8 .6 .1 1 0 .4 .5 .5 .5 = 4.4 over 9
  EXPECT_NEAR(aggregate(s, Aggregate::optimality_gap), 4.4 / 9.0, 1e-15);
  EXPECT_THROW(aggregate(TaskScores{{1.0}, {}}, Aggregate::mean), Error);
}

// numpy's default percentile, written out with a full sort.
double naive_percentile(std::vector<double> x, double q) {
  std::sort(x.begin(), x.end());
  const double pos = q * static_cast<double>(x.size() - 1);
  const auto lo = static_cast<std::size_t>(pos);
  if (lo + 1 >= x.size()) return x.back();
  return x[lo] + (pos - static_cast<double>(lo)) * (x[lo + 1] - x[lo]);
}

double naive_iqm(std::vector<double> x) {
  std::sort(x.begin(), x.end());
  const std::size_t cut = x.size() / 4;
  double sum = 0.0;
  for (std::size_t i = cut; i < x.size() - cut; ++i) sum += x[i];
  return sum / static_cast<double>(x.size() - 2 * cut);
}

TEST(ScoreAggregates, StratifiedBootstrapMatchesANaiveImplementation) {
  const TaskScores s = {
      {0.1, 0.7, 0.3, 0.9, 0.2}, {0.5, 0.55, 0.52}, {0.0, 0.0, 1.1, 0.8, 0.4, 0.35}};
  const BootstrapOptions o{.resamples = 500, .seed = 42, .confidence = 0.9};
  const auto got = aggregates_with_intervals(s, o);
  // resample task by task, run by run, from one engine; statistics by full sorts
  Rng rng(42);
  std::vector<double> means, iqms;
  for (std::size_t b = 0; b < 500; ++b) {
    std::vector<double> pooled;
    double mean_of_means = 0.0;
    for (const auto& runs : s) {
      double sum = 0.0;
      for (std::size_t i = 0; i < runs.size(); ++i) {
        const double v = runs[uniform_index(rng, runs.size())];
        pooled.push_back(v);
        sum += v;
      }
      mean_of_means += sum / static_cast<double>(runs.size()) / 3.0;
    }
    means.push_back(mean_of_means);
    iqms.push_back(naive_iqm(pooled));
  }
  EXPECT_NEAR(got[0].lower, naive_percentile(means, 0.05), 1e-12);
  EXPECT_NEAR(got[0].upper, naive_percentile(means, 0.95), 1e-12);
  EXPECT_NEAR(got[2].lower, naive_percentile(iqms, 0.05), 1e-12);
  EXPECT_NEAR(got[2].upper, naive_percentile(iqms, 0.95), 1e-12);
  EXPECT_LT(got[2].lower, got[2].value);
  EXPECT_GT(got[2].upper, got[2].value);
  // the same seed gives the same interval, another seed another one
  EXPECT_EQ(aggregates_with_intervals(s, o)[2].lower, got[2].lower);
  BootstrapOptions other = o;
  other.seed = 43;
  EXPECT_NE(aggregates_with_intervals(s, other)[2].lower, got[2].lower);
}

TEST(ScoreAggregates, ResamplingStaysWithinEachTask) {
  // every resample of a task of equal runs reproduces that task exactly, so the mean over tasks
  // never moves; resampling across tasks would spread it over [0, 1]
  const TaskScores s = {{0.0, 0.0, 0.0, 0.0}, {1.0, 1.0, 1.0, 1.0}};
  const auto got = aggregates_with_intervals(s, {.resamples = 300, .seed = 7});
  EXPECT_EQ(got[0].lower, 0.5);
  EXPECT_EQ(got[0].upper, 0.5);
  EXPECT_EQ(got[1].lower, 0.5);
}

TEST(ScoreAggregates, ProbabilityOfImprovementOnSeparableAndIdenticalScores) {
  const TaskScores low = {{0.1, 0.2, 0.3}, {0.0, 0.05}};
  const TaskScores high = {{0.5, 0.6, 0.7}, {0.9, 1.0}};
  EXPECT_DOUBLE_EQ(probability_of_improvement(high, low), 1.0);
  EXPECT_DOUBLE_EQ(probability_of_improvement(low, high), 0.0);
  EXPECT_DOUBLE_EQ(probability_of_improvement(low, low), 0.5);
  const Estimate sep = probability_of_improvement_interval(high, low, {.resamples = 200});
  EXPECT_EQ(sep.lower, 1.0);
  EXPECT_EQ(sep.upper, 1.0);
  // a hand case with a tie: task 0 x {1, 3} y {2, 3}: (0 + 0 + 1 + .5)/4 = .375; task 1 x {1}
  // y {0}: 1; mean .6875
  EXPECT_DOUBLE_EQ(probability_of_improvement({{1, 3}, {1}}, {{2, 3}, {0}}), 0.6875);
  EXPECT_THROW(probability_of_improvement({{1}}, {{1}, {2}}), Error);
  // overlapping sets: the interval holds the point and is not degenerate
  const Estimate mixed = probability_of_improvement_interval(
      {{0.1, 0.5, 0.9, 0.4}}, {{0.2, 0.6, 0.3, 0.35}}, {.resamples = 400, .seed = 3});
  EXPECT_LE(mixed.lower, mixed.value);
  EXPECT_GE(mixed.upper, mixed.value);
  EXPECT_LT(mixed.lower, mixed.upper);
}

TEST(ScoreAggregates, PerformanceProfileIsTheFractionAboveTauAndFalls) {
  const TaskScores s = {{0.1, 0.5, 0.9, 0.3}, {0.2, 0.8}};
  const std::vector<double> taus = {0.0, 0.25, 0.5, 0.85, 1.0};
  const auto p = performance_profile(s, taus, {.resamples = 200, .seed = 1});
  // tau .25: task 0 3/4, task 1 1/2 -> .625; tau .5: 1/4 and 1/2 (0.5 is not above .5) -> .375
  EXPECT_DOUBLE_EQ(p[0].value, 1.0);
  EXPECT_DOUBLE_EQ(p[1].value, 0.625);
  EXPECT_DOUBLE_EQ(p[2].value, 0.375);
  EXPECT_DOUBLE_EQ(p[3].value, 0.125);
  EXPECT_DOUBLE_EQ(p[4].value, 0.0);
  for (std::size_t k = 0; k + 1 < p.size(); ++k) EXPECT_GE(p[k].value, p[k + 1].value);
  for (const Estimate& e : p) {
    EXPECT_LE(e.lower, e.value);
    EXPECT_GE(e.upper, e.value);
  }
}

TEST(ScoreAggregates, InterpolatedQuantileIsNumpysDefault) {
  // numpy.percentile([1, 2, 3, 4], [0, 25, 50, 90, 100]) = 1, 1.75, 2.5, 3.7, 4
  const std::vector<double> x = {4, 2, 1, 3};
  EXPECT_DOUBLE_EQ(interpolated_quantile(x, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(interpolated_quantile(x, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(interpolated_quantile(x, 0.5), 2.5);
  EXPECT_NEAR(interpolated_quantile(x, 0.9), 3.7, 1e-15);
  EXPECT_DOUBLE_EQ(interpolated_quantile(x, 1.0), 4.0);
}

}  // namespace
}  // namespace maxinfo::core
