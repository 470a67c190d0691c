#include <gtest/gtest.h>

#include <cmath>

#include "maxinfo/bandits/runner.hpp"
#include "test_helpers.hpp"

namespace {

using namespace maxinfo;
using namespace maxinfo::bandits;
using maxinfo::bandits::testing::settings_with;

void expect_same_trace(const RunTrace& a, const RunTrace& b) {
  EXPECT_EQ(a.arm, b.arm);
  EXPECT_EQ(a.observation, b.observation);
  EXPECT_EQ(a.regret, b.regret);
  EXPECT_EQ(a.simple_regret, b.simple_regret);
}

TEST(BanditRunner, ResultsDoNotDependOnThreadsOrOnTheOtherPolicies) {
  const BanditSettings s =
      settings_with({"horizon=60", "replicates=3", "arms.count=50",
                     "policies=[eps-maxinfo, gp-ts, boltzmann-maxinfo, gp-ucb]"});
  const BanditResults one = run_bandit(s, 1);
  const BanditResults two = run_bandit(s, 2);
  for (std::size_t p = 0; p < 4; ++p)
    for (std::size_t r = 0; r < 3; ++r) expect_same_trace(one.traces[p][r], two.traces[p][r]);
  // A subset reruns bit-identically: a policy's streams depend on its label, not its position.
  const BanditSettings subset =
      settings_with({"horizon=60", "replicates=3", "arms.count=50", "policies=[gp-ucb, gp-ts]"});
  const BanditResults sub = run_bandit(subset, 2);
  for (std::size_t r = 0; r < 3; ++r) {
    expect_same_trace(sub.traces[0][r], one.traces[3][r]);
    expect_same_trace(sub.traces[1][r], one.traces[1][r]);
  }
}

TEST(BanditRunner, CommonRandomNumbersAndRegretAccounting) {
  const BanditSettings s =
      settings_with({"horizon=200", "replicates=2", "arms.count=40", "policies=[greedy, gp-ucb]"});
  const BanditResults res = run_bandit(s, 1);
  for (std::size_t r = 0; r < 2; ++r) {
    const BanditInstance inst = draw_instance(s.problem, s.seed, static_cast<std::int64_t>(r), 200);
    for (std::size_t p = 0; p < 2; ++p) {
      const RunTrace& tr = res.traces[p][r];
      const std::vector<double> cum = cumulative_regret(tr);
      double acc = 0;
      for (std::size_t i = 0; i < 200; ++i) {
        // Every policy sees y = f(x_t) + σ z_t with the replicate's z_t.
        EXPECT_DOUBLE_EQ(tr.observation[i], inst.values[tr.arm[i]] + 0.1 * inst.shocks[i]);
        EXPECT_DOUBLE_EQ(tr.regret[i], inst.best_value - inst.values[tr.arm[i]]);
        EXPECT_GE(tr.regret[i], 0.0);
        EXPECT_GE(tr.simple_regret[i], 0.0);
        acc += tr.regret[i];
        EXPECT_DOUBLE_EQ(cum[i], acc);
      }
    }
  }
}

TEST(BanditRunner, SummaryStatisticsOfKnownTraces) {
  // Hand-made traces: R_t = c_r · t^0.5 exactly, so b = 0.5 with a zero-width interval.
  BanditResults res;
  res.horizon = 400;
  res.labels = {"synthetic"};
  res.traces.assign(1, std::vector<RunTrace>(4));
  for (int r = 0; r < 4; ++r) {
    RunTrace& tr = res.traces[0][r];
    double prev = 0;
    for (int t = 1; t <= 400; ++t) {
      const double R = (1 + r) * std::sqrt(double(t));
      tr.regret.push_back(R - prev);
      prev = R;
      tr.simple_regret.push_back(r == 0 ? 0.0 : 1.0);
      tr.explored.push_back(t % 2);
    }
    tr.seconds = 0.004;
  }
  const PolicySummary s = summarize(res, 1).front();
  EXPECT_NEAR(s.exponent, 0.5, 1e-12);
  EXPECT_NEAR(s.exponent_lower, 0.5, 1e-12);
  EXPECT_NEAR(s.exponent_upper, 0.5, 1e-12);
  EXPECT_NEAR(s.final_regret_mean, 2.5 * 20, 1e-9);                     // mean of c_r · √400
  EXPECT_NEAR(s.final_regret_se, 20 * std::sqrt(5.0 / 3.0) / 2, 1e-9);  // sd(1,2,3,4)·20 / √4
  EXPECT_DOUBLE_EQ(s.simple_regret_mean, 0.75);
  EXPECT_DOUBLE_EQ(s.explored_fraction, 0.5);
  EXPECT_NEAR(s.microseconds_per_step, 10.0, 1e-9);
}

}  // namespace
