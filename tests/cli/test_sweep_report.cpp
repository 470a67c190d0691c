// The report stage of `maxinfo sweep collect` on its own: pooling cell results (a pure function)
// against the mean and standard error of the underlying values, and the ranking.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <optional>
#include <vector>

#include "experiments/sweep_report.hpp"
#include "maxinfo/core/error.hpp"

namespace maxinfo::testing {
namespace {

namespace ex = maxinfo::experiments;
using ::testing::HasSubstr;

// Mean and standard error of the mean of xs (sample s.d. / sqrt(n)).
std::pair<double, double> mean_se(const std::vector<double>& xs) {
  const double n = static_cast<double>(xs.size());
  const double m = std::accumulate(xs.begin(), xs.end(), 0.0) / n;
  double ss = 0.0;
  for (double x : xs) ss += (x - m) * (x - m);
  return {m, n > 1 ? std::sqrt(ss / (n - 1.0) / n) : 0.0};
}

// A cell result as write_cell_result writes it: methods a and b, their replicates' values.
nlohmann::json cell_result(const std::vector<double>& a, const std::vector<double>& b) {
  nlohmann::json j;
  j["metric"] = "R_T";
  j["x_label"] = "step";
  j["y_label"] = "regret";
  j["higher_is_better"] = false;
  for (const auto& [name, xs] : {std::pair{"a", a}, std::pair{"b", b}}) {
    const auto [m, se] = mean_se(xs);
    j["scores"].push_back({{"method", name},
                           {"n", xs.size()},
                           {"mean", m},
                           {"se", se},
                           {"per_replicate", {{"R_T", xs}}}});
    j["curves"].push_back({{"method", name},
                           {"n", xs.size()},
                           {"x", {10, 20}},
                           {"mean", {m / 2, m}},
                           {"se", {0, se}}});
  }
  return j;
}

// Two variants x two seeds; cell 3 (variant 1, second seed) is not done.
ex::SweepPlan two_by_two() {
  ex::SweepPlan plan;
  plan.variants = {{"lo", {"x=1"}}, {"hi", {"x=2"}}};
  for (std::size_t id = 0; id < 4; ++id)
    plan.cells.push_back({id, id / 2, id % 2, "cells/00" + std::to_string(id)});
  return plan;
}

TEST(SweepReport, PooledCellsEqualTheMeanAndErrorOverEveryReplicate) {
  const std::vector<std::vector<double>> a = {{1, 2, 4}, {3, 5, 8}, {10, 11, 13}};
  const std::vector<std::vector<double>> b = {{2, 2, 5}, {1, 9, 9}, {20, 12, 14}};
  const std::vector<std::optional<nlohmann::json>> results = {
      cell_result(a[0], b[0]), cell_result(a[1], b[1]), cell_result(a[2], b[2]), std::nullopt};
  const ex::SweepPools pools = ex::pool_cell_results(two_by_two(), results);
  EXPECT_EQ(pools.cells_done, 3u);
  EXPECT_EQ(pools.cells_planned, 4u);
  EXPECT_EQ(pools.planned, (std::vector<std::size_t>{2, 2}));
  EXPECT_EQ(pools.done, (std::vector<std::size_t>{2, 1}));
  EXPECT_EQ(pools.metric, "R_T");
  EXPECT_EQ(pools.x_label, "step");
  // variant 0 pools cells 0 and 1: six replicates of a
  std::vector<double> all_a = a[0], all_b = b[0];
  all_a.insert(all_a.end(), a[1].begin(), a[1].end());
  all_b.insert(all_b.end(), b[1].begin(), b[1].end());
  const auto [ma, sea] = mean_se(all_a);
  ASSERT_EQ(pools.methods[0].size(), 2u);
  const ex::MethodPools& pa = pools.methods[0][0];
  EXPECT_EQ(pa.method, "a");
  EXPECT_EQ(pa.score.n, 6.0);
  EXPECT_EQ(pa.score.cells, 2u);
  EXPECT_NEAR(pa.score.mean, ma, 1e-12);
  EXPECT_NEAR(pa.score.se(), sea, 1e-12);
  // the per-replicate metric pools the same six values one by one
  EXPECT_NEAR(pa.metrics.at("R_T").mean, ma, 1e-12);
  EXPECT_NEAR(pa.metrics.at("R_T").se(), sea, 1e-12);
  // curves pool per x
  EXPECT_NEAR(pa.curve.at(20).mean, ma, 1e-12);
  EXPECT_NEAR(pa.curve.at(10).mean, ma / 2, 1e-12);
  // paired differences a − b replicate by replicate
  std::vector<double> diff;
  for (std::size_t i = 0; i < all_a.size(); ++i) diff.push_back(all_a[i] - all_b[i]);
  const auto [md, sed] = mean_se(diff);
  const ex::Pool& d = pools.paired[0].at({"R_T", 0, 1});
  EXPECT_EQ(d.n, 6.0);
  EXPECT_NEAR(d.mean, md, 1e-12);
  EXPECT_NEAR(d.se(), sed, 1e-12);
  // variant 1 holds cell 2 only
  EXPECT_NEAR(pools.methods[1][1].score.mean, mean_se(b[2]).first, 1e-12);
}

TEST(SweepReport, PoolingDoesNotDependOnTheOrderOfCells) {
  ex::SweepPlan plan = two_by_two();
  const std::vector<std::optional<nlohmann::json>> forward = {cell_result({1, 2, 4}, {0, 1, 1}),
                                                              cell_result({30, 50, 80}, {1, 1, 2}),
                                                              std::nullopt, std::nullopt};
  ex::SweepPlan swapped = plan;
  std::swap(swapped.cells[0], swapped.cells[1]);
  const std::vector<std::optional<nlohmann::json>> backward = {forward[1], forward[0], std::nullopt,
                                                               std::nullopt};
  const ex::SweepPools x = ex::pool_cell_results(plan, forward);
  const ex::SweepPools y = ex::pool_cell_results(swapped, backward);
  EXPECT_NEAR(x.methods[0][0].score.mean, y.methods[0][0].score.mean, 1e-12);
  EXPECT_NEAR(x.methods[0][0].score.se(), y.methods[0][0].score.se(), 1e-12);
}

TEST(SweepReport, RankingOrdersByScoreWithTIntervalsAndTwoSidedPValues) {
  const std::vector<std::optional<nlohmann::json>> results = {
      cell_result({5, 6, 7}, {1, 2, 3}), cell_result({5, 6, 7}, {1, 2, 3}),
      cell_result({9, 9, 9}, {0, 0, 0}), std::nullopt};
  const ex::SweepPools pools = ex::pool_cell_results(two_by_two(), results);
  const ex::SweepRanking k = ex::rank_pools(pools);
  ASSERT_EQ(k.rows.size(), 4u);
  // lower is better: hi/b (0), lo/b (2), lo/a (6), hi/a (9)
  std::vector<std::string> ranked;
  for (std::size_t i : k.order)
    ranked.push_back(two_by_two().variants[k.rows[i].variant].label + "/" +
                     k.rows[i].pools->method);
  EXPECT_EQ(ranked, (std::vector<std::string>{"hi/b", "lo/b", "lo/a", "hi/a"}));
  // lo/a: six values 5,6,7,5,6,7: mean 6, se sqrt(0.8/6); t(0.975, 5) = 2.5706
  const ex::RankedRow& lo_a = k.rows[0];
  EXPECT_NEAR(lo_a.upper - 6.0, 2.570582 * std::sqrt(0.8 / 6.0), 1e-5);
  // zero spread: a one-point interval
  EXPECT_EQ(k.rows[2].lower, k.rows[2].upper);
  // pairs: lo a − b = 4 every time (se 0, p = 0); hi a − b = 9 (three pairs, se 0)
  ASSERT_EQ(k.pairs.size(), 2u);
  EXPECT_EQ(k.pairs[0].mean, 4.0);
  EXPECT_EQ(k.pairs[0].p, 0.0);
  EXPECT_TRUE(std::isnan(k.pairs[0].t));
  const std::string md = ex::summary_markdown(two_by_two(), pools, k);
  EXPECT_THAT(md, HasSubstr("Ranking by R_T (lower is better), mean ± s.e. over replicates × "
                            "seeds, 3 of 4 cells:"));
  EXPECT_THAT(md, HasSubstr("| 1 | hi | b | 0.00 ± 0.00 | [0.00, 0.00] | 3 | 1/2 |"));
  EXPECT_THAT(md, HasSubstr("| lo | R_T | a − b | 4.0000 ± 0.0000 | – | 0 | 6 |"));
}

TEST(SweepReport, ResultsThatDoNotMatchThePlanAreAnError) {
  EXPECT_THROW(ex::pool_cell_results(two_by_two(), {std::nullopt}), Error);
}

}  // namespace
}  // namespace maxinfo::testing
