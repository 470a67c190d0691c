// End-to-end: `maxinfo tabular check|run|sweep` as a user runs them.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "../cli/cli_helpers.hpp"
#include "core/csv.hpp"

namespace maxinfo::testing {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

TEST(CliTabular, CheckPassesOnRiverSwimAndWritesThePlot) {
  TempDir dir("tab-check");
  const CommandOutput r =
      run_maxinfo("tabular check --env riverswim --alpha 0.05 --beta 1 --out " + dir.str("c"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("1 contraction T*"));
  EXPECT_THAT(r.output, HasSubstr("All checks PASS"));
  EXPECT_THAT(r.output, ::testing::Not(HasSubstr("FAIL ")));
  for (const char* f : {"checks.csv", "convergence.csv", "convergence.png", "convergence.svg",
                        "config.yaml", "meta.json"})
    EXPECT_TRUE(fs::exists(dir.path() / "c" / f)) << f;
  const core::CsvTable t = core::read_csv(dir.path() / "c/convergence.csv");
  EXPECT_GT(t.rows.size(), 100u);  // γ = 0.9 to 1e-10 takes a few hundred sweeps
}

TEST(CliTabular, CheckReadsAnMdpFileAndRejectsABadOne) {
  TempDir dir("tab-mdp");
  std::ofstream(dir.path() / "ok.yaml")
      << "states: 2\nactions: 2\ngamma: 0.9\nrewards: [[5, 10], [-1, 2]]\n"
         "transitions: [[0,0,0,0.5],[0,0,1,0.5],[1,0,0,0.8],[1,0,1,0.2],"
         "[0,1,1,1],[1,1,0,0.1],[1,1,1,0.9]]\n";
  const CommandOutput ok =
      run_maxinfo("tabular check --mdp " + dir.str("ok.yaml") + " --quiet --out " + dir.str("a"));
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  std::ofstream(dir.path() / "bad.yaml")
      << "states: 2\nactions: 1\ngamma: 0.9\nrewards: [[0], [1]]\n"
         "transitions: [[0,0,1,0.5],[1,0,1,1]]\n";
  const CommandOutput bad =
      run_maxinfo("tabular check --mdp " + dir.str("bad.yaml") + " --out " + dir.str("b"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.output, HasSubstr("transition (s=0, a=0): probabilities sum to 0.5"));
  EXPECT_FALSE(fs::exists(dir.path() / "b"));  // bad input leaves no folder
}

TEST(CliTabular, RunWritesTidyCsvSummaryAndPlotsIdenticallyForAnyThreadCount) {
  TempDir dir("tab-run");
  const std::string args =
      "tabular run --env deepsea --set env.size=6 --agents maxinfo-soft,psrl,q-learning "
      "--episodes 60 --replicates 3 --quiet --out ";
  const CommandOutput r = run_maxinfo(args + dir.str("a") + " --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(run_maxinfo(args + dir.str("b") + " --threads 2").exit_code, 0);
  EXPECT_EQ(read_file(dir.path() / "a/episodes.csv"), read_file(dir.path() / "b/episodes.csv"));
  const core::CsvTable t = core::read_csv(dir.path() / "a/episodes.csv");
  EXPECT_EQ(t.rows.size(), 3u * 3u * 60u);
  for (const char* c :
       {"agent", "replicate", "episode", "return", "regret", "cumulative_regret", "states_visited"})
    EXPECT_NO_THROW(t.column(c)) << c;
  const core::CsvTable s = core::read_csv(dir.path() / "a/summary.csv");
  ASSERT_EQ(s.rows.size(), 3u);
  // on DeepSea(6) the deep explorers beat dithering within 60 episodes
  const std::size_t col = s.column("final_cumulative_regret_mean");
  EXPECT_LT(std::stod(s.rows[0][col]), std::stod(s.rows[2][col]));
  for (const char* f :
       {"regret.png", "regret.svg", "coverage.png", "coverage.svg", "config.yaml", "meta.json"})
    EXPECT_TRUE(fs::exists(dir.path() / "a" / f)) << f;
  EXPECT_THAT(read_file(dir.path() / "a/config.yaml"),
              HasSubstr("type: constant"));  // schedules resolved
  // an existing non-empty folder is refused without --force
  const CommandOutput again = run_maxinfo(args + dir.str("a"));
  EXPECT_EQ(again.exit_code, 2) << again.output;
}

TEST(CliTabular, BadConfigIsNamedAndHelpListsEnvsAndAgents) {
  TempDir dir("tab-bad");
  const CommandOutput r =
      run_maxinfo("tabular run --set agent.q-learning.learning_rate=2 --out " + dir.str("x"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("agent.q-learning.learning_rate"));
  const CommandOutput u = run_maxinfo("tabular run --set env.wobble=1 --out " + dir.str("y"));
  EXPECT_EQ(u.exit_code, 2);
  EXPECT_THAT(u.output, HasSubstr("wobble"));
  const CommandOutput h = run_maxinfo("tabular --help");
  for (const char* n : {"riverswim", "deepsea", "garnet", "gridworld", "maxinfo-soft", "psrl",
                        "ucbvi", "eps-maxinfo"})
    EXPECT_THAT(h.output, HasSubstr(n));
}

TEST(CliTabular, SweepReportsTheLargestSolvedSize) {
  TempDir dir("tab-sweep");
  const CommandOutput r = run_maxinfo(
      "tabular sweep --agents maxinfo-soft,q-learning --sizes 4,8 --episodes 400 "
      "--replicates 2 --quiet --out " +
      dir.str("s"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const core::CsvTable s = core::read_csv(dir.path() / "s/summary.csv");
  ASSERT_EQ(s.rows.size(), 2u);
  EXPECT_EQ(s.rows[0][s.column("largest_size_solved")], "8");
  EXPECT_TRUE(fs::exists(dir.path() / "s/sweep.png"));
}

}  // namespace
}  // namespace maxinfo::testing
