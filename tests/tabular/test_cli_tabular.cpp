// End-to-end: `maxinfo tabular check|run|sweep` as a user runs them.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <yaml-cpp/yaml.h>
#include <algorithm>
#include <cmath>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../cli/cli_helpers.hpp"
#include "maxinfo/core/csv.hpp"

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

// One state, two self-loop actions: V = α log Σ_a exp((r_a + β I_a)/α) / (1 − γ),
// Q_a = r_a + γ V and π_a ∝ exp((r_a + β I_a)/α) in closed form; at α = 0 the hard max.
TEST(CliTabular, SolveWritesTheClosedFormSoftAndHardOptimalSolutions) {
  TempDir dir("tab-solve");
  std::ofstream(dir.path() / "one.yaml")
      << "states: 1\nactions: 2\ngamma: 0.8\nrewards: [[1, 0.5]]\n"
         "transitions: [[0,0,0,1],[0,1,0,1]]\n";
  std::ofstream(dir.path() / "bonus.csv") << "state,action,bonus\n0,1,0.4\n";
  const double alpha = 0.5, beta = 2.0, gamma = 0.8;
  const double x0 = 1.0, x1 = 0.5 + beta * 0.4;  // r + β I
  const double v = alpha * std::log(std::exp(x0 / alpha) + std::exp(x1 / alpha)) / (1 - gamma);
  const CommandOutput r =
      run_maxinfo("tabular solve --mdp " + dir.str("one.yaml") + " --alpha 0.5 --beta 2 --bonus " +
                  dir.str("bonus.csv") + " --out " + dir.str("soft"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("soft-optimal solution of"));
  const core::CsvTable vt = core::read_csv(dir.path() / "soft/v.csv");
  ASSERT_EQ(vt.rows.size(), 1u);
  EXPECT_NEAR(std::stod(vt.rows[0][1]), v, 1e-8);
  const core::CsvTable qt = core::read_csv(dir.path() / "soft/q.csv");
  ASSERT_EQ(qt.rows.size(), 2u);
  EXPECT_NEAR(std::stod(qt.rows[0][2]), 1.0 + gamma * v, 1e-8);
  EXPECT_NEAR(std::stod(qt.rows[1][2]), 0.5 + gamma * v, 1e-8);
  const core::CsvTable pt = core::read_csv(dir.path() / "soft/policy.csv");
  const double p1 = 1.0 / (1.0 + std::exp((x0 - x1) / alpha));
  EXPECT_NEAR(std::stod(pt.rows[1][2]), p1, 1e-12);
  EXPECT_NEAR(std::stod(pt.rows[0][2]) + std::stod(pt.rows[1][2]), 1.0, 1e-12);

  // α = 0: V = max_a r_a / (1 − γ) = 5 without a bonus, and π puts all mass on action 0.
  const CommandOutput h = run_maxinfo("tabular solve --quiet --mdp " + dir.str("one.yaml") +
                                      " --alpha 0 --out " + dir.str("hard"));
  ASSERT_EQ(h.exit_code, 0) << h.output;
  EXPECT_THAT(h.output, HasSubstr("hard-optimal solution"));
  EXPECT_NEAR(std::stod(core::read_csv(dir.path() / "hard/v.csv").rows[0][1]), 5.0, 1e-8);
  const core::CsvTable hp = core::read_csv(dir.path() / "hard/policy.csv");
  EXPECT_EQ(std::stod(hp.rows[0][2]), 1.0);
  EXPECT_EQ(std::stod(hp.rows[1][2]), 0.0);

  // Bad input names the key or the file line and leaves no folder.
  const CommandOutput neg = run_maxinfo("tabular solve --mdp " + dir.str("one.yaml") +
                                        " --alpha -1 --out " + dir.str("neg"));
  EXPECT_EQ(neg.exit_code, 2);
  EXPECT_THAT(neg.output,
              HasSubstr("config key 'alpha': expected a number >= 0 (0 = hard-optimal), got '-1'"));
  std::ofstream(dir.path() / "badbonus.csv") << "state,action,bonus\n0,0,0.1\n0,2,0.1\n";
  const CommandOutput bb = run_maxinfo("tabular solve --mdp " + dir.str("one.yaml") + " --bonus " +
                                       dir.str("badbonus.csv") + " --out " + dir.str("bb"));
  EXPECT_EQ(bb.exit_code, 2);
  EXPECT_THAT(bb.output, HasSubstr("badbonus.csv:3: action '2' must be an integer in [0, 1]"));
  for (const char* f : {"neg", "bb"}) EXPECT_FALSE(fs::exists(dir.path() / f)) << f;
}

// An MDP file gives its own discount: a gamma set beside it is checked, and one that is not the
// file's is refused rather than ignored; config.yaml records the discount that ran.
TEST(CliTabular, AGammaSetBesideAnMdpFileIsCheckedAndNeverIgnored) {
  TempDir dir("tab-gamma");
  std::ofstream(dir.path() / "one.yaml")
      << "states: 1\nactions: 2\ngamma: 0.8\nrewards: [[1, 0.5]]\n"
         "transitions: [[0,0,0,1],[0,1,0,1]]\n";
  const std::string solve = "tabular solve --quiet --mdp " + dir.str("one.yaml") + " ";
  struct Case {
    std::string set, message;
  };
  for (const Case& c :
       {Case{"gamma=1", "config key 'gamma': expected 0 <= gamma < 1, got '1'"},
        Case{"gamma=nan", "config key 'gamma': expected 0 <= gamma < 1, got 'nan'"},
        Case{"gamma=0.5", "config key 'gamma' = '0.5': the MDP file '" + dir.str("one.yaml") +
                              "' gives its own discount, gamma: 0.8"}}) {
    for (const char* cmd : {"solve", "check"}) {
      const CommandOutput r =
          run_maxinfo("tabular " + std::string(cmd) + " --quiet --mdp " + dir.str("one.yaml") +
                      " --set " + c.set + " --out " + dir.str("bad"));
      EXPECT_EQ(r.exit_code, 2) << cmd << " " << c.set << ": " << r.output;
      EXPECT_THAT(r.output, HasSubstr(c.message)) << cmd << " " << c.set;
      EXPECT_FALSE(fs::exists(dir.path() / "bad"));
    }
  }
  // the file's own gamma, repeated, is accepted; config.yaml records the discount used
  const CommandOutput same = run_maxinfo(solve + "--set gamma=0.8 --out " + dir.str("same"));
  ASSERT_EQ(same.exit_code, 0) << same.output;
  const CommandOutput unset = run_maxinfo(solve + "--out " + dir.str("unset"));
  ASSERT_EQ(unset.exit_code, 0) << unset.output;
  for (const char* run : {"same", "unset"}) {
    const YAML::Node ran = YAML::LoadFile((dir.path() / run / "config.yaml").string());
    EXPECT_EQ(ran["gamma"].as<double>(), 0.8) << run;
  }
  // a built-in env takes the gamma given (0.9 when unset)
  const CommandOutput env =
      run_maxinfo("tabular solve --quiet --env chain --set gamma=0.5 --out " + dir.str("env"));
  ASSERT_EQ(env.exit_code, 0) << env.output;
  EXPECT_THAT(env.output, HasSubstr("gamma=0.5"));
  const CommandOutput plain =
      run_maxinfo("tabular solve --quiet --env chain --out " + dir.str("p"));
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  EXPECT_THAT(plain.output, HasSubstr("gamma=0.9"));
  EXPECT_EQ(YAML::LoadFile((dir.path() / "p/config.yaml").string())["gamma"].Scalar(), "0.9");
}

// Finite inputs whose soft values leave a double's range are refused up front as overflow, with
// the key behind them and no folder (they once ran to "did not reach tolerance, raise --set
// tolerance"); an alpha whose inverse overflows is the hard max, and solves.
TEST(CliTabular, SolveRefusesInputsWhoseValuesOverflowByTheirKey) {
  TempDir dir("tab-overflow");
  const std::string mdp = "states: 1\nactions: 2\ngamma: 0.8\ntransitions: [[0,0,0,1],[0,1,0,1]]\n";
  std::ofstream(dir.path() / "one.yaml") << mdp << "rewards: [[1, 0.5]]\n";
  std::ofstream(dir.path() / "huge.yaml") << mdp << "rewards: [[1e308, 0.5]]\n";
  std::ofstream(dir.path() / "small.csv") << "state,action,bonus\n0,1,0.4\n";
  std::ofstream(dir.path() / "huge.csv") << "state,action,bonus\n0,1,1e308\n";
  const std::string one = "tabular solve --quiet --mdp " + dir.str("one.yaml") + " ";
  struct Case {
    std::string args, message;
  };
  for (const Case& c :
       {Case{one + "--alpha 1e308", "config key 'alpha' = '1e308': the soft values overflow"},
        Case{one + "--beta 1e308 --bonus " + dir.str("small.csv"),
             "config key 'beta' = '1e308': the soft values overflow"},
        Case{one + "--bonus " + dir.str("huge.csv"),
             "config key 'bonus' = '" + dir.str("huge.csv") + "': the soft values overflow"},
        Case{"tabular solve --quiet --mdp " + dir.str("huge.yaml"),
             "config key 'mdp' = '" + dir.str("huge.yaml") + "': the soft values overflow"},
        Case{"tabular check --quiet --mdp " + dir.str("huge.yaml"),
             "config key 'mdp' = '" + dir.str("huge.yaml") + "': the soft values overflow"},
        Case{"tabular check --quiet --env chain --beta 1e308",
             "config key 'beta' = '1e308': the soft values overflow"}}) {
    const CommandOutput r = run_maxinfo(c.args + " --out " + dir.str("x"));
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr(c.message)) << c.args;
    EXPECT_THAT(r.output, ::testing::Not(HasSubstr("tolerance"))) << c.args;
    EXPECT_FALSE(fs::exists(dir.path() / "x")) << c.args;
  }
  const CommandOutput tiny = run_maxinfo(one + "--alpha 1e-320 --out " + dir.str("tiny"));
  ASSERT_EQ(tiny.exit_code, 0) << tiny.output;
  EXPECT_NEAR(std::stod(core::read_csv(dir.path() / "tiny/v.csv").rows[0][1]), 5.0, 1e-8);
}

TEST(CliTabular, EnvSizesAreReadInPlainDecimalOnly) {
  TempDir dir("tabular-decimal");
  for (const char* value : {"010", "0x10"}) {
    const CommandOutput r =
        run_maxinfo("tabular check --env riverswim --set env.size=" + std::string(value) +
                    " --out " + dir.str(value));
    EXPECT_EQ(r.exit_code, 2) << value << ": " << r.output;
    EXPECT_THAT(r.output, ::testing::HasSubstr("config key 'env.size'")) << value;
    EXPECT_THAT(r.output, ::testing::HasSubstr("plain decimal")) << value;
    EXPECT_FALSE(std::filesystem::exists(dir.path() / value)) << value;
  }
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

// An integer option given a fraction is refused with its key, value and range (hold 2.5 once ran
// as 2); a misspelt agent or environment is refused with the closest name and every known one.
TEST(CliTabular, AFractionalHoldAndMisspeltNamesAreRefusedWithTheKeyOrTheClosestName) {
  TempDir dir("tab-names");
  const std::string run = "tabular run --quiet --episodes 3 --replicates 1 ";
  const CommandOutput hold = run_maxinfo(
      run + "--agents eps-maxinfo --set agent.eps-maxinfo.hold=2.5 --out " + dir.str("x"));
  EXPECT_EQ(hold.exit_code, 2) << hold.output;
  EXPECT_THAT(hold.output, HasSubstr("config key 'agent.eps-maxinfo.hold': expected an integer in "
                                     "[1, 1000000000000], got '2.5'"));
  const CommandOutput sweeps = run_maxinfo(
      run + "--agents psrl --set agent.psrl.plan_max_sweeps=10.5 --out " + dir.str("x"));
  EXPECT_EQ(sweeps.exit_code, 2) << sweeps.output;
  EXPECT_THAT(sweeps.output, HasSubstr("config key 'agent.psrl.plan_max_sweeps': expected an "
                                       "integer in [1, 1000000000], got '10.5'"));
  const CommandOutput agent = run_maxinfo(run + "--agents q-learning,psrll --out " + dir.str("x"));
  EXPECT_EQ(agent.exit_code, 2) << agent.output;
  EXPECT_THAT(agent.output, HasSubstr("config key 'agents': unknown agent 'psrll'; did you mean "
                                      "'psrl'? known: q-learning, soft-q, maxinfo-soft, "
                                      "eps-maxinfo, psrl, ucbvi"));
  const CommandOutput env =
      run_maxinfo(run + "--env gridwrold --agents q-learning --out " + dir.str("x"));
  EXPECT_EQ(env.exit_code, 2) << env.output;
  EXPECT_THAT(env.output, HasSubstr("config key 'env.name': unknown environment 'gridwrold'; did "
                                    "you mean 'gridworld'? known: riverswim, riverswim-sl, "
                                    "deepsea, chain, garnet, gridworld"));
  const CommandOutput check =
      run_maxinfo("tabular check --quiet --env deepse --out " + dir.str("x"));
  EXPECT_EQ(check.exit_code, 2) << check.output;
  EXPECT_THAT(check.output, HasSubstr("unknown environment 'deepse'; did you mean 'deepsea'?"));
  EXPECT_FALSE(fs::exists(dir.path() / "x"));
}

TEST(CliTabular, ZeroSizeOrHorizonIsRefusedNotTakenAsTheDefault) {
  TempDir dir("tab-zero");
  for (const char* key : {"env.size", "env.horizon"}) {
    const CommandOutput r = run_maxinfo(
        "tabular run --env chain --agents q-learning --episodes 5 "
        "--replicates 1 --quiet --set " +
        std::string(key) + "=0 --out " + dir.str("x"));
    EXPECT_EQ(r.exit_code, 2) << key << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr(std::string("config key '") + key +
                                    "': expected a positive integer (or ~ for the env's "
                                    "default), got '0'"));
  }
  const CommandOutput check =
      run_maxinfo("tabular check --env riverswim --set env.size=0 --out " + dir.str("x"));
  EXPECT_EQ(check.exit_code, 2) << check.output;
  EXPECT_THAT(check.output, HasSubstr("config key 'env.size'"));
  const CommandOutput episodes =
      run_maxinfo("tabular run --env chain --episodes -1 --out " + dir.str("x"));
  EXPECT_EQ(episodes.exit_code, 2) << episodes.output;
  EXPECT_THAT(episodes.output,
              HasSubstr("config key 'episodes': expected a positive integer, got '-1'"));
  EXPECT_FALSE(fs::exists(dir.path() / "x"));
  const CommandOutput alpha =
      run_maxinfo("tabular check --env chain --alpha nan --out " + dir.str("a"));
  EXPECT_EQ(alpha.exit_code, 2) << alpha.output;  // nan is not a hidden "not given"
  EXPECT_THAT(alpha.output, HasSubstr("config key 'alpha': expected a number > 0, got 'nan'"));
  // ~ (the default) still means the env's own default
  const CommandOutput ok = run_maxinfo(
      "tabular run --env chain --agents q-learning --episodes 5 "
      "--replicates 1 --quiet --set env.size=~ --out " +
      dir.str("ok"));
  ASSERT_EQ(ok.exit_code, 0) << ok.output;
}

TEST(CliTabular, EpsilonAboveOneIsRefusedForEveryEpsilonAgent) {
  TempDir dir("tab-eps");
  const CommandOutput q = run_maxinfo(
      "tabular run --env chain --agents q-learning --set agent.q-learning.epsilon=2 "
      "--out " +
      dir.str("x"));
  EXPECT_EQ(q.exit_code, 2) << q.output;
  EXPECT_THAT(q.output, HasSubstr("config key 'agent.q-learning.epsilon': schedule 'constant' "
                                  "(value = 2) reaches 2"));
  EXPECT_THAT(q.output, HasSubstr("[0, 1]"));
  const CommandOutput e = run_maxinfo(
      "tabular run --env chain --agents eps-maxinfo "
      "--set 'agent.eps-maxinfo.epsilon={type: linear, start: 1.5, end: 0.1}' --out " +
      dir.str("x"));
  EXPECT_EQ(e.exit_code, 2) << e.output;
  EXPECT_THAT(e.output, HasSubstr("config key 'agent.eps-maxinfo.epsilon': schedule 'linear'"));
  EXPECT_THAT(e.output, HasSubstr("reaches 1.5"));
  EXPECT_FALSE(fs::exists(dir.path() / "x"));
  // the bandit's eps policies give the same message through the same check
  const CommandOutput b = run_maxinfo(
      "bandit --policies eps-greedy --set policy.eps-greedy.epsilon=2 --out " + dir.str("x"));
  EXPECT_EQ(b.exit_code, 2) << b.output;
  EXPECT_THAT(b.output, HasSubstr("config key 'policy.eps-greedy.epsilon': schedule 'constant' "
                                  "(value = 2) reaches 2"));
}

TEST(CliTabular, AHugeStateSpaceIsRefusedWithTheEstimateNotBadAlloc) {
  TempDir dir("tab-huge");
  const CommandOutput r =
      run_maxinfo("tabular run --env garnet --set env.size=100000000 --out " + dir.str("x"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("config key 'env.size': garnet with 100000000 states and 4 "
                                  "actions would need about"));
  EXPECT_THAT(r.output, HasSubstr("GiB of memory; the limit is 8 GiB"));
  EXPECT_THAT(r.output, ::testing::Not(HasSubstr("bad_alloc")));
  const CommandOutput c =
      run_maxinfo("tabular check --env garnet --set env.size=100000000 --out " + dir.str("x"));
  EXPECT_EQ(c.exit_code, 2) << c.output;
  EXPECT_THAT(c.output, HasSubstr("the limit is 8 GiB"));
  EXPECT_FALSE(fs::exists(dir.path() / "x"));
}

TEST(CliTabular, AnMdpFileWithADuplicateKeyIsRefusedWithFileAndLine) {
  TempDir dir("tab-mdp-dup");
  std::ofstream(dir.path() / "dup.yaml")
      << "states: 2\nactions: 1\ngamma: 0.9\ngamma: 0.5\nrewards: [[0], [1]]\n"
         "transitions: [[0,0,1,1],[1,0,1,1]]\n";
  const CommandOutput r =
      run_maxinfo("tabular check --mdp " + dir.str("dup.yaml") + " --out " + dir.str("x"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("MDP file '" + dir.str("dup.yaml") +
                                  "': duplicate key 'gamma' at " + dir.str("dup.yaml") + ":4"));
  EXPECT_FALSE(fs::exists(dir.path() / "x"));
}

// The UTC timestamp create_run_folder puts in default folder names, `offset` seconds from now.
std::string timestamp_in(int offset) {
  const std::time_t t = std::time(nullptr) + offset;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", &tm);
  return buf;
}

TEST(CliTabular, DefaultFoldersOfRunsInTheSameSecondDoNotCollide) {
  TempDir dir("tab-default-out");
  const std::string cd = "cd " + dir.str() + " && " + std::string(MAXINFO_BINARY) + " ";
  // the names of the next seconds are taken (non-empty): the run must take a -2 name, not fail
  for (int s = -1; s <= 20; ++s) {
    const fs::path taken = dir.path() / "results" / ("tabular-check-" + timestamp_in(s));
    fs::create_directories(taken);
    std::ofstream(taken / "other-run.txt") << "x";
  }
  const CommandOutput r = run_shell(cd + "tabular check --env chain --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  int suffixed = 0;
  for (const auto& e : fs::directory_iterator(dir.path() / "results")) {
    const std::string name = e.path().filename().string();
    if (name.size() > 2 && name.substr(name.size() - 2) == "-2") {
      ++suffixed;
      EXPECT_TRUE(fs::exists(e.path() / "checks.csv")) << name;
    } else {
      EXPECT_FALSE(fs::exists(e.path() / "checks.csv")) << name;  // others' folders untouched
      EXPECT_TRUE(fs::exists(e.path() / "other-run.txt")) << name;
    }
  }
  EXPECT_EQ(suffixed, 1);
  // and two runs started together both succeed, each in its own folder
  fs::remove_all(dir.path() / "results");
  const CommandOutput both =
      run_shell("(" + cd + "tabular check --env riverswim --quiet; echo \"a=$?\") & (" + cd +
                "tabular check --env chain --quiet; echo \"b=$?\") & wait");
  EXPECT_THAT(both.output, HasSubstr("a=0")) << both.output;
  EXPECT_THAT(both.output, HasSubstr("b=0")) << both.output;
  int runs = 0;
  for (const auto& e : fs::directory_iterator(dir.path() / "results"))
    runs += fs::exists(e.path() / "checks.csv") ? 1 : 0;
  EXPECT_EQ(runs, 2);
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

// The leaf keys of a config map, dotted, in order.
void leaf_keys(const YAML::Node& map, const std::string& prefix, std::vector<std::string>& out) {
  for (const auto& kv : map) {
    const std::string key = prefix + kv.first.Scalar();
    if (kv.second.IsMap() && kv.second.size() > 0)
      leaf_keys(kv.second, key + ".", out);
    else
      out.push_back(key);
  }
}

// The keys of `maxinfo list keys NAME --markdown`, in its order.
std::vector<std::string> table_keys(const std::string& name) {
  const CommandOutput out = run_maxinfo("list keys " + name + " --markdown");
  EXPECT_EQ(out.exit_code, 0) << out.output;
  std::vector<std::string> keys;
  std::istringstream lines(out.output);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("| `", 0) == 0) keys.push_back(line.substr(3, line.find('`', 3) - 3));
  return keys;
}

// The key tables and the config.yaml a run writes come from one declaration: every key of
// `list keys tabular-run` is in config.yaml (a ~ schedule as it ran), in the same order, and
// every agent of `list tabular-agents` has its agent.NAME.* rows there.
TEST(CliTabular, TheKeyTablesAreTheKeysTheRunsRecord) {
  TempDir dir("tab-keys");
  ASSERT_EQ(run_maxinfo("tabular run --quiet --episodes 3 --replicates 1 --agents psrl --out " +
                        dir.str("r"))
                .exit_code,
            0);
  std::vector<std::string> recorded;
  leaf_keys(YAML::LoadFile(dir.str("r") + "/config.yaml"), "", recorded);
  EXPECT_EQ(table_keys("tabular-run"), recorded);
  ASSERT_EQ(run_maxinfo("tabular check --quiet --set pairs=3 --out " + dir.str("c")).exit_code, 0);
  recorded.clear();
  leaf_keys(YAML::LoadFile(dir.str("c") + "/config.yaml"), "", recorded);
  EXPECT_EQ(table_keys("tabular-check"), recorded);
  const CommandOutput agents = run_maxinfo("list tabular-agents --markdown");
  ASSERT_EQ(agents.exit_code, 0) << agents.output;
  const std::vector<std::string> run_keys = table_keys("tabular-run");
  for (const char* a : {"q-learning", "soft-q", "maxinfo-soft", "eps-maxinfo", "psrl", "ucbvi"}) {
    EXPECT_THAT(agents.output, HasSubstr(std::string("| `") + a + "` | ")) << a;
    const std::string prefix = std::string("agent.") + a + ".";
    EXPECT_TRUE(std::any_of(run_keys.begin(), run_keys.end(), [&](const std::string& k) {
      return k.rfind(prefix, 0) == 0;
    })) << a;
  }
  EXPECT_THAT(agents.output, HasSubstr("`plan_max_sweeps` (5000)"));
}

}  // namespace
}  // namespace maxinfo::testing
