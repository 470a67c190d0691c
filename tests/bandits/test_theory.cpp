// Theory checks on the theory's own setting (f drawn from the GP prior, RBF, d = 1 and 2,
// T = 2000, 10 replicates, fixed seeds): sublinear regret of the MaxInfo rules and GP-UCB, the
// paired information advantage of ε-MaxInfo over ε-greedy, linear regret of pure information
// maximisation (which shows the check can fail), the variance-sum lemma, and UCB1's textbook bound.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>

#include "maxinfo/bandits/runner.hpp"
#include "maxinfo/core/statistics.hpp"
#include "maxinfo/gp/information_gain.hpp"
#include "test_helpers.hpp"

namespace {

using namespace maxinfo;
using namespace maxinfo::bandits;
using maxinfo::bandits::testing::settings_with;

struct TheoryRun {
  BanditSettings settings;
  BanditResults results;
  std::map<std::string, PolicySummary> summary;
  std::vector<double> final_regret(const std::string& label) const {
    for (std::size_t p = 0; p < results.labels.size(); ++p) {
      if (results.labels[p] != label) continue;
      std::vector<double> v;
      for (const RunTrace& tr : results.traces[p]) v.push_back(cumulative_regret(tr).back());
      return v;
    }
    return {};
  }
};

TheoryRun run_gp_sample(int dim) {
  TheoryRun run;
  run.settings = settings_with({"problem.dim=" + std::to_string(dim), "horizon=2000",
                                "replicates=10", "seed=2025",
                                "policies=[eps-maxinfo, eps-greedy, boltzmann-maxinfo, gp-ucb, "
                                "max-variance, ids]"});
  run.results = run_bandit(run.settings, 0);
  for (const PolicySummary& s : summarize(run.results, run.settings.seed)) run.summary[s.label] = s;
  return run;
}

class GpSampleTheory : public ::testing::TestWithParam<int> {
 protected:
  static void SetUpTestSuite() {
    runs_ = new std::map<int, TheoryRun>;
    for (int d : {1, 2}) (*runs_)[d] = run_gp_sample(d);
  }
  static void TearDownTestSuite() {
    delete runs_;
    runs_ = nullptr;
  }
  const TheoryRun& run() const { return runs_->at(GetParam()); }
  static std::map<int, TheoryRun>* runs_;
};
std::map<int, TheoryRun>* GpSampleTheory::runs_ = nullptr;

void expect_sublinear(const PolicySummary& s) {
  EXPECT_LE(s.exponent, 0.85) << s.label;
  EXPECT_LT(s.exponent_upper, 1.0)
      << s.label << " [" << s.exponent_lower << ", " << s.exponent_upper << "]";
}

TEST_P(GpSampleTheory, EpsMaxInfoIsSublinear) {
  expect_sublinear(run().summary.at("eps-maxinfo"));
}

TEST_P(GpSampleTheory, BoltzmannMaxInfoAndGpUcbAreSublinear) {
  expect_sublinear(run().summary.at("boltzmann-maxinfo"));
  expect_sublinear(run().summary.at("gp-ucb"));
  expect_sublinear(run().summary.at("ids"));
}

TEST_P(GpSampleTheory, MaxVarianceIsLinearSoTheCheckCanFail) {
  const PolicySummary& s = run().summary.at("max-variance");
  EXPECT_GE(s.exponent, 0.9);
  EXPECT_GE(s.exponent_upper, 1.0 - 0.05);  // the same criterion would call it not sublinear
}

// I(y_T; f) = Σ_t ½ log(1 + σ²_{t−1}(x_t)/σ_n²) of a policy's arm sequence on replicate r.
double information_gathered(const TheoryRun& run, const std::string& label, std::size_t r) {
  std::size_t p = 0;
  while (run.results.labels[p] != label) ++p;
  const RunTrace& tr = run.results.traces[p][r];
  const BanditInstance inst =
      draw_instance(run.settings.problem, run.settings.seed, static_cast<std::int64_t>(r), 2000);
  ArmSpaceGpBelief belief(inst.arms, run.settings.model, 0, 2000);
  double information = 0;
  for (std::size_t t = 0; t < tr.arm.size(); ++t) {
    information += belief.information_gain()[tr.arm[t]];
    belief.observe(tr.arm[t], tr.observation[t]);
  }
  return information;
}

TEST_P(GpSampleTheory, EpsMaxInfoGathersMoreInformationThanEpsGreedyPaired) {
  // Same ε schedule, same exploration fraction; ε-MaxInfo spends its exploration steps where the
  // gain is largest, so its I(y_T; f) is larger in every pairing (paired t test, p < 0.05).
  // A lower R_T was also expected; measured here it is not (see docs/bandits.md): the
  // exploration cost Σ ε_t Δ(x_t) dominates R_T and is about the same for both rules.
  const TheoryRun& r = run();
  std::vector<double> maxinfo, greedy;
  for (std::size_t k = 0; k < 10; ++k) {
    maxinfo.push_back(information_gathered(r, "eps-maxinfo", k));
    greedy.push_back(information_gathered(r, "eps-greedy", k));
  }
  EXPECT_LT(core::paired_t_test_less(greedy, maxinfo), 0.05)
      << "I_T " << core::mean(maxinfo) << " vs " << core::mean(greedy);
  EXPECT_GT(core::paired_t_test_less(maxinfo, greedy), 0.5);
  const auto a = r.final_regret("eps-maxinfo"), b = r.final_regret("eps-greedy");
  RecordProperty("eps_maxinfo_RT", std::to_string(core::mean(a)));
  RecordProperty("eps_greedy_RT", std::to_string(core::mean(b)));
  RecordProperty("paired_p_RT_less", std::to_string(core::paired_t_test_less(a, b)));
  std::cout << "d = " << GetParam() << ": I_T eps-maxinfo " << core::mean(maxinfo)
            << ", eps-greedy " << core::mean(greedy) << "; R_T " << core::mean(a) << " vs "
            << core::mean(b) << " (paired p for 'less' " << core::paired_t_test_less(a, b) << ")\n";
}

TEST_P(GpSampleTheory, VarianceSumLemmaHoldsWithTheSpecConstant) {
  // Srinivas et al. 2010, Lemma 5.4: with k(x, x) ≤ s², σ²_{t−1}(x_t) ≤ C₂ log(1 + σ_n⁻² σ²_{t−1})
  // with C₂ = s² / log(1 + s²/σ_n²), so Σ_t σ²_{t−1}(x_t) ≤ C · I(y_T; f) ≤ C · γ_T with
  // C = 2 s² / log(1 + s²/σ_n²). Replay each policy's arms through the posterior to get
  // σ²_{t−1}(x_t).
  const TheoryRun& r = run();
  const double s2 = r.settings.model.gp.kernel.outputscale();
  const double noise = r.settings.model.gp.noise_variance;
  const double C = 2 * s2 / std::log1p(s2 / noise);
  const BanditInstance inst = draw_instance(r.settings.problem, r.settings.seed, 0, 2000);
  const gp::GreedyGain greedy =
      gp::greedy_information_gain(r.settings.model.gp.kernel, noise, inst.arms, 2000);
  const double gamma_upper = greedy.upper_bound(2000);
  for (const std::string label : {"gp-ucb", "eps-maxinfo", "max-variance"}) {
    std::size_t p = 0;
    while (r.results.labels[p] != label) ++p;
    const RunTrace& tr = r.results.traces[p][0];
    ArmSpaceGpBelief belief(inst.arms, r.settings.model, 0, 2000);
    double variance_sum = 0, information = 0, prior_sum = 0;
    for (std::size_t t = 0; t < tr.arm.size(); ++t) {
      const double v = belief.variance()[tr.arm[t]];
      variance_sum += v;
      information += 0.5 * std::log1p(v / noise);
      prior_sum += s2;  // the mutation: the prior variance in place of the posterior one
      belief.observe(tr.arm[t], tr.observation[t]);
    }
    EXPECT_LE(information, gamma_upper * (1 + 1e-9)) << label;
    EXPECT_LE(variance_sum, C * information) << label;
    EXPECT_LE(variance_sum, C * gamma_upper) << label;
    EXPECT_GT(prior_sum, C * gamma_upper) << label << ": the check would pass a broken variance";
  }
}

INSTANTIATE_TEST_SUITE_P(Dimensions, GpSampleTheory, ::testing::Values(1, 2),
                         [](const auto& info) { return "d" + std::to_string(info.param); });

TEST(IndependentArmTheory, Ucb1StaysUnderItsTextbookBound) {
  // Auer, Cesa-Bianchi & Fischer 2002, Theorem 1 (rewards in [0, 1]):
  // E R_T ≤ 8 Σ_{Δ_i > 0} ln T / Δ_i + (1 + π²/3) Σ Δ_i.
  const std::vector<double> means = {0.9, 0.8, 0.7, 0.5, 0.3};
  const std::int64_t T = 20000;
  const BanditSettings s =
      settings_with({"problem.name=bernoulli-arms", "problem.means=[0.9, 0.8, 0.7, 0.5, 0.3]",
                     "horizon=20000", "replicates=20", "seed=7",
                     "policies=[ucb1, {name: eps-greedy, label: uniform, epsilon: 1.0}]"});
  double bound = 0;
  for (double m : means) {
    const double gap = 0.9 - m;
    if (gap > 0) bound += 8 * std::log(double(T)) / gap + (1 + M_PI * M_PI / 3) * gap;
  }
  const BanditResults res = run_bandit(s, 0);
  const auto sum = summarize(res, 7);
  EXPECT_LE(sum[0].final_regret_mean, bound) << "bound " << bound;
  EXPECT_LT(sum[0].exponent, 0.7);  // logarithmic regret looks sublinear on log–log axes
  // Uniform play (linear regret) breaks the same bound, so the check has teeth.
  EXPECT_GT(sum[1].final_regret_mean, bound);
}

}  // namespace
