#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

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

// ------------------------------------------------------------------- the declared config keys

// The keys of a defaults tree, dotted ("problem.noise_sd"), leaving out the policies' own map.
void dotted_keys(const YAML::Node& node, const std::string& prefix, std::vector<std::string>& out) {
  for (const auto& kv : node) {
    const std::string key = prefix.empty() ? kv.first.Scalar() : prefix + "." + kv.first.Scalar();
    if (key == "policy") continue;
    if (kv.second.IsMap() && kv.second.Tag() != "!open")
      dotted_keys(kv.second, key, out);
    else
      out.push_back(key);
  }
}

TEST(BanditConfigKeys, TheDefaultsAreTheDeclaredKeysInOrder) {
  std::vector<std::string> declared, defaults;
  for (const core::OptionDoc& d : bandit_config_keys()) declared.push_back(d.key);
  dotted_keys(bandit_defaults(), "", defaults);
  EXPECT_EQ(declared, defaults);
  EXPECT_TRUE(bandit_defaults()["policy"]["eps-maxinfo"].IsMap());
  for (const core::OptionDoc& d : bandit_config_keys()) {
    EXPECT_FALSE(d.accepts.empty()) << d.key;
    EXPECT_FALSE(d.doc.empty()) << d.key;
  }
}

// Parsing the declared defaults gives the settings structs' own initial values: the
// declaration and the structs cannot drift apart unnoticed.
TEST(BanditConfigKeys, TheDeclaredDefaultsParseToTheSettingsInitialValues) {
  const BanditSettings parsed = settings_with({});
  const BanditSettings init;
  EXPECT_EQ(parsed.seed, init.seed);
  EXPECT_EQ(parsed.horizon, init.horizon);
  EXPECT_EQ(parsed.replicates, init.replicates);
  EXPECT_EQ(parsed.continuous_candidates, init.continuous_candidates);
  EXPECT_EQ(parsed.continuous_evaluations, init.continuous_evaluations);
  const ProblemSettings &p = parsed.problem, &q = init.problem;
  EXPECT_EQ(p.name, "gp-sample");
  EXPECT_EQ(p.dim, q.dim);
  EXPECT_EQ(p.noise_sd, q.noise_sd);
  EXPECT_EQ(p.kernel.type(), q.kernel.type());
  EXPECT_EQ(p.kernel.lengthscales(), q.kernel.lengthscales());
  EXPECT_EQ(p.kernel.outputscale(), q.kernel.outputscale());
  EXPECT_EQ(p.rkhs_norm, q.rkhs_norm);
  EXPECT_EQ(p.rkhs_centers, q.rkhs_centers);
  EXPECT_EQ(p.arm_means, q.arm_means);
  EXPECT_EQ(p.arms_type, q.arms_type);
  EXPECT_EQ(p.arm_count, q.arm_count);
  EXPECT_EQ(p.grid_per_axis, q.grid_per_axis);
  EXPECT_EQ(p.arms_file, q.arms_file);
  const ModelSettings &m = parsed.model, &n = init.model;
  EXPECT_EQ(m.gp.kernel.type(), n.gp.kernel.type());
  EXPECT_EQ(m.gp.kernel.lengthscales(), n.gp.kernel.lengthscales());
  EXPECT_EQ(m.gp.kernel.outputscale(), n.gp.kernel.outputscale());
  EXPECT_DOUBLE_EQ(m.gp.noise_variance, n.gp.noise_variance);
  EXPECT_EQ(m.gp.prior_mean, n.gp.prior_mean);
  EXPECT_EQ(m.refit_every, n.refit_every);
  EXPECT_EQ(m.representation, n.representation);
  EXPECT_EQ(m.refit_restarts, n.refit_restarts);
  EXPECT_EQ(m.arm_prior_mean, n.arm_prior_mean);
  EXPECT_EQ(m.arm_prior_count, n.arm_prior_count);
  EXPECT_EQ(m.arm_noise_sd, n.arm_noise_sd);
  // the model keys the default (kernel: problem on gp-sample) leaves aside, on a test function
  const BanditSettings branin = settings_with({"problem.name=branin"});
  EXPECT_EQ(branin.model.gp.kernel.lengthscales(), n.gp.kernel.lengthscales());
  EXPECT_EQ(branin.model.gp.kernel.outputscale(), n.gp.kernel.outputscale());
}

// Every declared key is read: a bad value of each is refused naming the full key, and each
// integer refuses 2.5.
TEST(BanditConfigKeys, EveryKeyRefusesABadValueNamingIt) {
  using maxinfo::bandits::testing::usage_message;
  for (const core::OptionDoc& d : bandit_config_keys()) {
    const std::string bad = d.key == "arms.file" ? "[1]" : "x";
    EXPECT_THAT(usage_message({d.key + "=" + bad}),
                ::testing::HasSubstr("config key '" + d.key + "'"))
        << d.key;
    if (d.accepts.find("integer") == std::string::npos) continue;
    const std::string msg = usage_message({d.key + "=2.5"});
    EXPECT_THAT(msg, ::testing::HasSubstr("config key '" + d.key + "'")) << d.key;
    EXPECT_THAT(msg, ::testing::HasSubstr("got '2.5'")) << d.key;
  }
  EXPECT_EQ(usage_message({"problem.kernel=cosine"}),
            "config key 'problem.kernel': unknown kernel 'cosine'; valid kernels: rbf, matern12, "
            "matern32, matern52");
  EXPECT_EQ(usage_message({"model.lengthscale=-1"}),
            "config key 'model.lengthscale': expected a number > 0, or a list of them, got '-1'");
}
