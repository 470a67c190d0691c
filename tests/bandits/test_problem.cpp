#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "maxinfo/bandits/problem.hpp"
#include "maxinfo/core/error.hpp"
#include "test_helpers.hpp"

namespace {

using namespace maxinfo;
using namespace maxinfo::bandits;
using maxinfo::bandits::testing::settings_with;
using maxinfo::bandits::testing::usage_message;
using ::testing::HasSubstr;

TEST(BanditProblem, GpSampleDrawIsDeterministicPerReplicateAndHasPriorVariance) {
  const BanditSettings s = settings_with({"arms.count=400"});
  const BanditInstance a = draw_instance(s.problem, 7, 3, 10);
  const BanditInstance b = draw_instance(s.problem, 7, 3, 10);
  const BanditInstance c = draw_instance(s.problem, 7, 4, 10);
  EXPECT_EQ(a.values, b.values);
  EXPECT_EQ(a.arms, b.arms);
  EXPECT_NE(a.values, c.values);
  EXPECT_EQ(a.shocks, b.shocks);
  // f ~ GP(0, k) with s² = 1: E f(x)² = 1. Pool 20 replicates of 400 correlated values.
  double ss = 0;
  int n = 0;
  for (int r = 0; r < 20; ++r) {
    const BanditInstance inst = draw_instance(s.problem, 1, r, 1);
    ss += inst.values.squaredNorm();
    n += static_cast<int>(inst.values.size());
  }
  EXPECT_NEAR(ss / n, 1.0, 0.25);
  // The best arm is the argmax of the values.
  EXPECT_DOUBLE_EQ(a.best_value, a.values.maxCoeff());
  EXPECT_DOUBLE_EQ(a.values[a.best_arm], a.best_value);
}

TEST(BanditProblem, CommonRandomNumbersAndNoiseModels) {
  const BanditSettings s = settings_with({"problem.noise_sd=0.5"});
  const BanditInstance inst = draw_instance(s.problem, 2, 0, 50);
  for (std::int64_t t = 1; t <= 50; ++t) {
    // Step t's shock is shared by every arm: y − f is the same whichever arm is played.
    EXPECT_NEAR(inst.observe(0, t) - inst.values[0], inst.observe(7, t) - inst.values[7], 1e-12);
    EXPECT_NEAR(inst.observe(0, t) - inst.values[0], 0.5 * inst.shocks[t - 1], 1e-12);
  }
  const BanditSettings b =
      settings_with({"problem.name=bernoulli-arms", "problem.means=[0.2, 0.9]"});
  const BanditInstance bi = draw_instance(b.problem, 2, 0, 20000);
  double hits = 0;
  for (std::int64_t t = 1; t <= 20000; ++t) hits += bi.observe(1, t);
  EXPECT_NEAR(hits / 20000, 0.9, 0.01);
  EXPECT_EQ(bi.best_arm, 1);
}

TEST(BanditProblem, RkhsFunctionHasTheRequestedNormScale) {
  const BanditSettings s = settings_with({"problem.name=rkhs", "problem.rkhs_norm=2.0"});
  const BanditSettings t = settings_with({"problem.name=rkhs", "problem.rkhs_norm=1.0"});
  const BanditInstance a = draw_instance(s.problem, 5, 0, 1);
  const BanditInstance b = draw_instance(t.problem, 5, 0, 1);
  // Same centres and coefficients, scaled to twice the RKHS norm: f doubles pointwise.
  EXPECT_LT((a.values - 2.0 * b.values).cwiseAbs().maxCoeff(), 1e-12);
  // |f(x)| ≤ ‖f‖_k sqrt(k(x, x)) (reproducing property and Cauchy–Schwarz).
  EXPECT_LE(a.values.cwiseAbs().maxCoeff(), 2.0 + 1e-12);
}

TEST(BanditProblem, GridFileAndTestFunctionArms) {
  const BanditSettings g = settings_with({"arms.type=grid", "arms.per_axis=5"});
  const BanditInstance gi = draw_instance(g.problem, 0, 0, 1);
  ASSERT_EQ(gi.arms.rows(), 25);
  EXPECT_DOUBLE_EQ(gi.arms(24, 0), 1.0);
  EXPECT_DOUBLE_EQ(gi.arms(24, 1), 1.0);
  const BanditSettings h = settings_with({"problem.name=hartmann6", "arms.count=50"});
  EXPECT_EQ(h.problem.dim, 6);
  const BanditInstance hi = draw_instance(h.problem, 0, 0, 1);
  EXPECT_EQ(hi.arms.cols(), 6);
  EXPECT_LE(hi.best_value, 3.3224);

  const auto dir = std::filesystem::temp_directory_path() / "maxinfo_arm_file_test";
  std::filesystem::create_directories(dir);
  const auto good = (dir / "arms.csv").string(), bad = (dir / "bad.csv").string();
  std::ofstream(good) << "x1,x2\n0.1,0.2\n0.5,0.5\n0.9,0.1\n";
  std::ofstream(bad) << "x1,x2\n0.1,0.2\n0.5,nan\n";
  const BanditSettings f = settings_with({"arms.type=file", "arms.file=" + good});
  const BanditInstance fi = draw_instance(f.problem, 0, 0, 1);
  EXPECT_EQ(fi.arms.rows(), 3);
  EXPECT_DOUBLE_EQ(fi.arms(1, 1), 0.5);
  EXPECT_THAT(usage_message({"arms.type=file", "arms.file=" + bad}),
              HasSubstr("bad.csv:3:2 'x2': 'nan' is not finite"));
  std::filesystem::remove_all(dir);
}

// k(x, y) of the RBF kernel with lengthscales (l1, l2) and outputscale 1, in closed form.
double rbf_ard(const Eigen::Vector2d& x, const Eigen::Vector2d& y, double l1, double l2) {
  const double a = (x[0] - y[0]) / l1, b = (x[1] - y[1]) / l2;
  return std::exp(-0.5 * (a * a + b * b));
}

TEST(BanditProblem, ArdLengthscaleListsAsDocumentedAtDimensionTwo) {
  const Eigen::Vector2d x(0.3, 0.4), y(0.45, 0.1);
  // problem.lengthscale (the generating kernel of gp-sample)
  const BanditSettings p = settings_with({"problem.dim=2", "problem.lengthscale=[0.1,0.2]"});
  ASSERT_EQ(p.problem.kernel.dim(), 2);
  EXPECT_DOUBLE_EQ(p.problem.kernel.lengthscales()[0], 0.1);
  EXPECT_DOUBLE_EQ(p.problem.kernel.lengthscales()[1], 0.2);
  EXPECT_NEAR(p.problem.kernel(x, y), rbf_ard(x, y, 0.1, 0.2), 1e-12);
  EXPECT_GT(std::abs(p.problem.kernel(x, y) - rbf_ard(x, y, 0.1, 0.1)), 1e-3);  // not isotropic
  EXPECT_GT(std::abs(p.problem.kernel(x, y) - rbf_ard(x, y, 0.2, 0.2)), 1e-3);
  // model.lengthscale (the learner's kernel, with model.kernel rbf)
  const BanditSettings m =
      settings_with({"problem.dim=2", "model.kernel=rbf", "model.lengthscale=[0.3, 0.05]"});
  ASSERT_EQ(m.model.gp.kernel.dim(), 2);
  EXPECT_NEAR(m.model.gp.kernel(x, y), rbf_ard(x, y, 0.3, 0.05), 1e-12);
  EXPECT_GT(std::abs(m.model.gp.kernel(x, y) - rbf_ard(x, y, 0.3, 0.3)), 1e-3);
  // a single number still means the same lengthscale on every axis
  const BanditSettings iso = settings_with({"problem.dim=2", "problem.lengthscale=0.15"});
  EXPECT_NEAR(iso.problem.kernel(x, y), rbf_ard(x, y, 0.15, 0.15), 1e-12);
  // a list of the wrong length, or a bad entry, names the key
  EXPECT_THAT(usage_message({"problem.dim=2", "problem.lengthscale=[0.1,0.2,0.3]"}),
              HasSubstr("problem.lengthscale"));
  EXPECT_THAT(usage_message({"problem.dim=2", "model.kernel=rbf", "model.lengthscale=[0.1]"}),
              HasSubstr("model.lengthscale"));
  EXPECT_THAT(usage_message({"problem.dim=2", "problem.lengthscale=[0.1,-1]"}),
              HasSubstr("problem.lengthscale"));
}

TEST(BanditProblem, BadInputNamesKeyValueAndRange) {
  EXPECT_THAT(usage_message({"problem.name=banana"}),
              HasSubstr("config key 'problem.name': unknown problem 'banana'; known: gp-sample, "
                        "rkhs, branin, hartmann3, hartmann6, ackley, gaussian-arms, "
                        "bernoulli-arms"));
  EXPECT_THAT(usage_message({"problem.name=hartman6"}),
              HasSubstr("unknown problem 'hartman6'; did you mean 'hartmann6'?"));
  EXPECT_THAT(
      usage_message({"arms.count=1"}),
      HasSubstr(
          "config key 'arms.count': expected at least 2 arms (a bandit needs K >= 2), got '1'"));
  EXPECT_THAT(usage_message({"problem.noise_sd=-0.1"}),
              HasSubstr("config key 'problem.noise_sd': expected a number >= 0, got '-0.1'"));
  EXPECT_THAT(usage_message({"horizon=0"}),
              HasSubstr("config key 'horizon': expected an integer in [1, 1000000], got '0'"));
  EXPECT_THAT(usage_message({"horizon=twenty"}),
              HasSubstr("config key 'horizon': expected an integer in [1, 1000000], got 'twenty'"));
  EXPECT_THAT(usage_message({"replicates=-2"}),
              HasSubstr("config key 'replicates': expected an integer in [1, 100000], got '-2'"));
  EXPECT_THAT(usage_message({"problem.name=hartmann6", "problem.dim=2"}),
              HasSubstr("hartmann6 is 6-dimensional"));
  EXPECT_THAT(usage_message({"problem.name=bernoulli-arms", "problem.means=[0.5, 1.5]"}),
              HasSubstr("Bernoulli means must lie in [0, 1]"));
  EXPECT_EQ(usage_message({"arms.type=lattice"}),
            "config key 'arms.type': unknown arms type 'lattice'; known: random, grid, file, "
            "continuous");
  EXPECT_THAT(usage_message({"problem.name=rkhs", "arms.type=continuous"}),
              HasSubstr("the continuous mode needs a test function with a known maximum: "
                        "branin, hartmann3, hartmann6, ackley"));
  EXPECT_THAT(usage_message({"problem.noise_sd=0"}), HasSubstr("the problem is noise-free"));
}

// The problem families are one list: `maxinfo list problems` prints them around the test
// functions, and each gives the kind its settings report.
TEST(BanditProblem, TheFamiliesAreOneListAroundTheTestFunctions) {
  std::vector<std::string> families;
  for (const ProblemFamily& f : problem_families()) families.emplace_back(f.name);
  EXPECT_EQ(families,
            (std::vector<std::string>{"gp-sample", "rkhs", "gaussian-arms", "bernoulli-arms"}));
  std::vector<std::string> listed;
  for (const auto& [name, _] : list_problems()) listed.push_back(name);
  EXPECT_EQ(listed,
            (std::vector<std::string>{"gp-sample", "rkhs", "branin", "hartmann3", "hartmann6",
                                      "ackley", "gaussian-arms", "bernoulli-arms"}));
  for (const ProblemFamily& f : problem_families()) {
    ProblemSettings s;
    s.name = std::string(f.name);
    EXPECT_EQ(s.kind(), f.kind) << f.name;
  }
}

}  // namespace
