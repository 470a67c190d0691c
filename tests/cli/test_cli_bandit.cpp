// End-to-end: `maxinfo bandit`, `plot`, `compare` and `list` as a user runs them.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "cli_helpers.hpp"
#include "maxinfo/core/csv.hpp"

namespace maxinfo::testing {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

TEST(CliBandit, SmallRunWritesTidyCsvSummaryPlotsAndMeta) {
  TempDir dir("bandit-small");
  const CommandOutput r =
      run_maxinfo(kSmallBandit + "--policies eps-maxinfo,gp-ucb --out " + dir.str("run"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("eps-maxinfo"));
  EXPECT_THAT(r.output, HasSubstr("exponent b"));
  const fs::path run = dir.path() / "run";
  for (const char* f : {"steps.csv", "summary.csv", "curves.csv", "references.csv", "config.yaml",
                        "meta.json", "regret.png", "regret.svg", "regret_loglog.png",
                        "simple_regret.png", "exploration.png", "regret.gp"})
    EXPECT_TRUE(fs::exists(run / f)) << f;
  const core::CsvTable steps = core::read_csv(run / "steps.csv");
  EXPECT_EQ(steps.rows.size(), 2u * 3u * 100u);
  EXPECT_EQ(steps.header.front(), "policy");
  const std::size_t cum = steps.column("cumulative_regret"), reg = steps.column("regret");
  // cumulative_regret is the running sum of regret within each (policy, replicate).
  double acc = 0;
  for (std::size_t i = 0; i < 100; ++i) {
    acc += std::stod(steps.rows[i][reg]);
    EXPECT_NEAR(std::stod(steps.rows[i][cum]), acc, 1e-9 * (1 + acc));
  }
  const core::CsvTable summary = core::read_csv(run / "summary.csv");
  ASSERT_EQ(summary.rows.size(), 2u);
  EXPECT_EQ(summary.rows[1][0], "gp-ucb");
}

TEST(CliBandit, ThreadCountDoesNotChangeResultsAndFoldersAreProtected) {
  TempDir dir("bandit-threads");
  const std::string args = kSmallBandit + "--policies gp-ts,boltzmann-maxinfo ";
  ASSERT_EQ(run_maxinfo(args + "--threads 1 --out " + dir.str("a")).exit_code, 0);
  ASSERT_EQ(run_maxinfo(args + "--threads 2 --out " + dir.str("b")).exit_code, 0);
  EXPECT_EQ(read_file(dir.path() / "a" / "steps.csv"), read_file(dir.path() / "b" / "steps.csv"));
  const CommandOutput again = run_maxinfo(args + "--out " + dir.str("a"));
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_THAT(again.output, HasSubstr("--force"));
  EXPECT_EQ(run_maxinfo(args + "--force --out " + dir.str("a")).exit_code, 0);
}

// A misspelt policy on the command line is a usage error (exit 2) that suggests the closest name.
TEST(CliBandit, AMisspeltPolicySuggestsTheClosestName) {
  TempDir dir("bandit-misspelt");
  const CommandOutput r = run_maxinfo("bandit --policies eps-maxinf --out " + dir.str("x"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("unknown policy 'eps-maxinf'; did you mean 'eps-maxinfo'?"));
  EXPECT_FALSE(fs::exists(dir.path() / "x"));
}

TEST(CliBandit, BadInputExitsTwoNamingTheKeyAndLeavesNoFolder) {
  TempDir dir("bandit-bad");
  const CommandOutput unknown =
      run_maxinfo("bandit --policies gp-ucb,banana --out " + dir.str("x"));
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_THAT(unknown.output,
              HasSubstr("config key 'policies[1]': unknown policy 'banana'; known: greedy"));
  const CommandOutput horizon = run_maxinfo("bandit -T 0 --out " + dir.str("x"));
  EXPECT_EQ(horizon.exit_code, 2);
  EXPECT_THAT(horizon.output,
              HasSubstr("config key 'horizon': expected an integer in [1, 1000000]"));
  const CommandOutput alpha =
      run_maxinfo("bandit --set policy.eps-maxinfo.epsilon.alpha=-0.5 --out " + dir.str("x"));
  EXPECT_EQ(alpha.exit_code, 2);
  EXPECT_THAT(alpha.output, HasSubstr("policy.eps-maxinfo.epsilon"));
  std::ofstream(dir.path() / "arms.csv") << "x1,x2\n0.1,0.2\n0.3,NaN\n";
  const CommandOutput nan =
      run_maxinfo("bandit --set arms.type=file --set arms.file=" + dir.str("arms.csv") + " --out " +
                  dir.str("x"));
  EXPECT_EQ(nan.exit_code, 2);
  EXPECT_THAT(nan.output, HasSubstr("arms.csv:3:2 'x2': 'NaN' is not finite"));
  EXPECT_FALSE(fs::exists(dir.path() / "x"));
}

TEST(CliBandit, PlotRedrawsFromTheCsvs) {
  TempDir dir("bandit-plot");
  ASSERT_EQ(run_maxinfo(kSmallBandit + "--policies eps-greedy --out " + dir.str("run")).exit_code,
            0);
  const fs::path run = dir.path() / "run";
  const std::string summary = read_file(run / "summary.csv");
  fs::remove(run / "regret.png");
  fs::remove(run / "regret_loglog.svg");
  const CommandOutput r = run_maxinfo("plot " + run.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(run / "regret.png"));
  EXPECT_TRUE(fs::exists(run / "regret_loglog.svg"));
  EXPECT_EQ(read_file(run / "summary.csv"), summary);  // recomputed identically from steps.csv
  EXPECT_EQ(run_maxinfo("plot " + dir.str("nothing-here")).exit_code, 2);
}

TEST(CliBandit, CompareRunsEveryVariantAndRanksThem) {
  TempDir dir("bandit-compare");
  std::ofstream(dir.path() / "base.yaml")
      << "experiment: bandit\nhorizon: 80\nreplicates: 3\narms: {count: 40}\n"
         "policies: [eps-maxinfo]\n";
  const CommandOutput r = run_maxinfo("compare --quiet --base " + dir.str("base.yaml") +
                                      " --vary policy.eps-maxinfo.epsilon.alpha=0.25,0.5"
                                      " --vary 'policy.eps-maxinfo.epsilon.c=0.5,1' --out " +
                                      dir.str("cmp"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("Ranking by R_T"));
  const core::CsvTable table = core::read_csv(dir.path() / "cmp" / "compare.csv");
  ASSERT_EQ(table.rows.size(), 4u);
  double previous = -1;
  for (const auto& row : table.rows) {
    const double m = std::stod(row[table.column("R_T_mean")]);
    EXPECT_GE(m, previous);  // ranked
    previous = m;
  }
  for (int v = 0; v < 4; ++v)
    EXPECT_TRUE(fs::exists(dir.path() / "cmp" / ("cells/00" + std::to_string(v)) / "steps.csv"));
  EXPECT_TRUE(fs::exists(dir.path() / "cmp" / "comparison.png"));
  const CommandOutput bad = run_maxinfo("compare --base " + dir.str("base.yaml") +
                                        " --vary policy.eps-maxinfo.nope=1 --out " + dir.str("c2"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_FALSE(fs::exists(dir.path() / "c2"));
}

// Greedy that sits on the best arm from the first step has R_t = 0 throughout: the log-log plot
// has nothing to draw, and the run once failed on gnuplot's "all points y value undefined".
TEST(CliBandit, AZeroRegretRunSkipsTheLogLogPlotInsteadOfFailing) {
  TempDir dir("bandit-zero-regret");
  const CommandOutput r = run_maxinfo(
      "bandit --quiet --problem gaussian-arms --set 'problem.means=[0.1, 0.5, 0.9]' "
      "--set problem.noise_sd=0.1 --policies greedy -T 20 -R 1 --seed 10 --out " +
      dir.str("run"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const core::CsvTable t = core::read_csv(dir.path() / "run" / "summary.csv");
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(std::stod(t.rows[0][t.column("final_regret_mean")]), 0.0);  // the case this covers
  EXPECT_TRUE(fs::exists(dir.path() / "run" / "regret.png"));
  EXPECT_FALSE(fs::exists(dir.path() / "run" / "regret_loglog.png"));
  EXPECT_EQ(meta_of(dir.path() / "run")["complete"], true);
  EXPECT_EQ(run_maxinfo("plot " + dir.str("run")).exit_code, 0);
}

TEST(CliBandit, ListsAndOtherModes) {
  const CommandOutput p = run_maxinfo("list policies");
  ASSERT_EQ(p.exit_code, 0);
  for (const char* name : {"eps-maxinfo", "boltzmann-maxinfo", "gp-ucb", "gp-ts", "kl-ucb",
                           "boltzmann-gumbel", "max-variance", "epsilon (default {type: power"})
    EXPECT_THAT(p.output, HasSubstr(name));
  EXPECT_THAT(run_maxinfo("list problems").output, HasSubstr("hartmann6"));
  TempDir dir("bandit-modes");
  const CommandOutput arms =
      run_maxinfo("bandit --quiet -T 200 -R 2 --problem bernoulli-arms --out " + dir.str("arms"));
  ASSERT_EQ(arms.exit_code, 0) << arms.output;
  EXPECT_THAT(arms.output, HasSubstr("kl-ucb"));  // the independent-arm default policies
  const CommandOutput cont = run_maxinfo(
      "bandit --quiet -T 12 -R 1 --problem hartmann3 --set arms.type=continuous "
      "--policies gp-ucb,gp-ts,eps-maxinfo --out " +
      dir.str("cont"));
  ASSERT_EQ(cont.exit_code, 0) << cont.output;
  const core::CsvTable steps = core::read_csv(dir.path() / "cont" / "steps.csv");
  EXPECT_EQ(steps.rows.size(), 36u);
  const std::size_t x3 = steps.column("x3"), regret = steps.column("regret");
  for (const auto& row : steps.rows) {
    const double x = std::stod(row[x3]);
    EXPECT_GE(x, 0.0);
    EXPECT_LE(x, 1.0);
    EXPECT_GE(std::stod(row[regret]), -1e-9);  // f ≤ the known maximum 3.86278
  }
}

TEST(CliBandit, APolicyRegisteredFromATestFileRunsEndToEnd) {
  // maxinfo-test-policy is the CLI plus tests/cli/round_robin_policy.cpp, which registers
  // round-robin (arm (t − 1 + offset) mod K) with one register_policy call.
  const std::string binary = MAXINFO_TEST_POLICY_BINARY;
  const CommandOutput list = run_shell(binary + " list policies");
  ASSERT_EQ(list.exit_code, 0) << list.output;
  EXPECT_THAT(list.output, HasSubstr("round-robin    [all problems, not the continuous mode]"));
  EXPECT_THAT(list.output, HasSubstr("offset (default 0)"));
  TempDir dir("bandit-registered");
  const CommandOutput run =
      run_shell(binary +
                " bandit --quiet -T 20 -R 2 --problem gaussian-arms --set arms.count=7 "
                "--set 'policies=[greedy, {name: round-robin, label: rr3, offset: 3}]' --out " +
                dir.str("run"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("rr3"));
  const core::CsvTable steps = core::read_csv(dir.path() / "run" / "steps.csv");
  const std::size_t policy = steps.column("policy"), t = steps.column("t"),
                    arm = steps.column("arm");
  std::size_t checked = 0;
  for (const auto& row : steps.rows) {
    if (row[policy] != "rr3") continue;
    EXPECT_EQ(std::stoll(row[arm]), (std::stoll(row[t]) - 1 + 3) % 7) << "t = " << row[t];
    ++checked;
  }
  EXPECT_EQ(checked, 2u * 20u);
  // Its typed option is parsed once, with the shared reader's message, before any folder exists.
  const CommandOutput bad = run_shell(binary +
                                      " bandit --quiet -T 5 --problem gaussian-arms "
                                      "--policies round-robin "
                                      "--set policy.round-robin.offset=-1 --out " +
                                      dir.str("bad"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(
      bad.output,
      HasSubstr(
          "config key 'policy.round-robin.offset': expected a non-negative integer, got '-1'"));
  EXPECT_FALSE(fs::exists(dir.path() / "bad"));
  // The box has no arm set: the entry says so, and the parse refuses it.
  const CommandOutput box = run_shell(binary +
                                      " bandit --quiet -T 5 --problem branin "
                                      "--set arms.type=continuous "
                                      "--policies round-robin --out " +
                                      dir.str("box"));
  EXPECT_EQ(box.exit_code, 2);
  EXPECT_THAT(box.output, HasSubstr("policy 'round-robin' has no continuous mode"));
  // The plain CLI does not know it.
  EXPECT_THAT(run_maxinfo("list policies").output, ::testing::Not(HasSubstr("round-robin")));
}

// `maxinfo list keys bandit` prints the declared keys: the table docs/bandits.md holds.
TEST(CliBandit, ListKeysBanditPrintsEveryConfigKey) {
  const CommandOutput names = run_maxinfo("list keys");
  ASSERT_EQ(names.exit_code, 0) << names.output;
  EXPECT_THAT(names.output, HasSubstr("bandit\n    maxinfo bandit"));
  const CommandOutput md = run_maxinfo("list keys bandit --markdown");
  ASSERT_EQ(md.exit_code, 0) << md.output;
  EXPECT_EQ(md.output.rfind("| key | default | accepts | meaning |\n|---|---|---|---|\n", 0), 0u);
  EXPECT_THAT(md.output, HasSubstr("| `horizon` | 2000 | an integer in [1, 1000000] |"));
  EXPECT_THAT(md.output, HasSubstr("| `problem.lengthscale` | 0.2 | a number > 0, or a list"));
  EXPECT_THAT(md.output, HasSubstr("| `model.noise_sd` | problem | problem, or a number > 0 |"));
  EXPECT_THAT(md.output, HasSubstr("| `policies` | default |"));
  std::size_t rows = 0;
  for (std::size_t at = md.output.find("\n| `"); at != std::string::npos;
       at = md.output.find("\n| `", at + 1))
    ++rows;
  EXPECT_EQ(rows, 30u);  // experiment .. continuous.*, problem.*, arms.*, model.*, policies
  const CommandOutput text = run_maxinfo("list keys bandit");
  EXPECT_THAT(text.output, HasSubstr("arms.count (default 500): an integer >= 2"));
  EXPECT_THAT(run_maxinfo("bandit --help").output, HasSubstr("maxinfo list keys bandit"));
}

}  // namespace
}  // namespace maxinfo::testing
