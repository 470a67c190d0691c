// End to end: a bandit problem and a tabular environment registered from a test file
// (registered_problems.cpp, linked into maxinfo-test-policy) run through `maxinfo bandit`,
// `maxinfo tabular run` and `maxinfo tabular check`; the shipped binary has neither.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "cli_helpers.hpp"
#include "maxinfo/core/csv.hpp"

namespace maxinfo::testing {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

TEST(CliRegistered, ATestFunctionRegisteredFromATestFileIsABanditProblem) {
  const std::string binary = MAXINFO_TEST_POLICY_BINARY;
  const CommandOutput list = run_shell(binary + " list problems");
  ASSERT_EQ(list.exit_code, 0) << list.output;
  EXPECT_THAT(list.output, HasSubstr("sphere"));
  EXPECT_THAT(list.output, HasSubstr("a test-only problem"));
  // Registering from a static initialiser leaves the built-in entries whole (a built-in whose
  // defaults were built before their data existed once lost gp-ucb's beta and delta here).
  const CommandOutput shipped_policies = run_maxinfo("list policies");
  const CommandOutput policies = run_shell(binary + " list policies");
  std::istringstream lines(shipped_policies.output);
  for (std::string line; std::getline(lines, line);) EXPECT_THAT(policies.output, HasSubstr(line));
  TempDir dir("registered-sphere");
  // The continuous mode: every regret is the closed form ||x - 0.3||^2 of the point played.
  const CommandOutput run =
      run_shell(binary +
                " bandit --quiet -T 12 -R 2 --set problem.name=sphere --set problem.dim=3 "
                "--set arms.type=continuous --policies gp-ucb,eps-maxinfo --out " +
                dir.str("box"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const core::CsvTable steps = core::read_csv(dir.path() / "box" / "steps.csv");
  ASSERT_EQ(steps.rows.size(), 2u * 2u * 12u);
  const std::size_t regret = steps.column("regret");
  for (const auto& row : steps.rows) {
    double sq = 0.0;
    for (const char* x : {"x1", "x2", "x3"})
      sq += std::pow(std::stod(row[steps.column(x)]) - 0.3, 2);
    EXPECT_NEAR(std::stod(row[regret]), sq, 1e-9);
  }
  // On a grid of arms: the best arm of a 3 x 3 x 3 grid is (0.5, 0.5, 0.5), so f* = -0.12.
  const CommandOutput grid =
      run_shell(binary +
                " bandit --quiet -T 10 -R 1 --set problem.name=sphere --set problem.dim=3 "
                "--set arms.type=grid --set arms.per_axis=3 --policies greedy --out " +
                dir.str("grid"));
  ASSERT_EQ(grid.exit_code, 0) << grid.output;
  // The shipped binary does not know it, and says which problems it does know.
  const CommandOutput shipped =
      run_maxinfo("bandit --quiet --set problem.name=sphere --out " + dir.str("x"));
  EXPECT_EQ(shipped.exit_code, 2);
  EXPECT_THAT(shipped.output, HasSubstr("unknown problem 'sphere'; known: gp-sample"));
  EXPECT_FALSE(fs::exists(dir.path() / "x"));
}

TEST(CliRegistered, AnEnvironmentRegisteredFromATestFileRunsAndPassesTheTheoremChecks) {
  const std::string binary = MAXINFO_TEST_POLICY_BINARY;
  const CommandOutput help = run_shell(binary + " tabular --help");
  ASSERT_EQ(help.exit_code, 0) << help.output;
  EXPECT_THAT(help.output, HasSubstr("two-state    pymdptoolbox's small() MDP"));
  TempDir dir("registered-env");
  const CommandOutput run = run_shell(binary +
                                      " tabular run --quiet --env two-state --agents q-learning "
                                      "--episodes 6 --replicates 2 --set env.horizon=7 --out " +
                                      dir.str("run"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const core::CsvTable episodes = core::read_csv(dir.path() / "run" / "episodes.csv");
  EXPECT_EQ(episodes.rows.size(), 2u * 6u);
  EXPECT_THAT(read_file(dir.path() / "run" / "config.yaml"), HasSubstr("two-state"));
  const CommandOutput check =
      run_shell(binary + " tabular check --quiet --env two-state --out " + dir.str("check"));
  EXPECT_EQ(check.exit_code, 0) << check.output;  // every Theorem 3.1 check passes
  const core::CsvTable checks = core::read_csv(dir.path() / "check" / "checks.csv");
  EXPECT_GE(checks.rows.size(), 10u);
  for (const auto& row : checks.rows) EXPECT_EQ(row[checks.column("pass")], "true");
  const CommandOutput shipped =
      run_maxinfo("tabular run --quiet --env two-state --out " + dir.str("x"));
  EXPECT_EQ(shipped.exit_code, 2);
  EXPECT_THAT(shipped.output, HasSubstr("config key 'env.name': unknown environment 'two-state'; "
                                        "known: riverswim"));
}

}  // namespace
}  // namespace maxinfo::testing
