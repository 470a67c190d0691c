// End-to-end: `maxinfo gp` as a user runs it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "cli_helpers.hpp"
#include "maxinfo/core/csv.hpp"

namespace maxinfo::testing {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

nlohmann::json read_json(const fs::path& p) {
  return nlohmann::json::parse(read_file(p));
}

TEST(CliGp, BuiltInDataFitsAndWritesEverything) {
  TempDir dir("gp-builtin");
  const CommandOutput r = run_maxinfo("gp --quiet --out " + dir.str("run"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("log marginal likelihood"));
  for (const char* f : {"summary.json", "posterior_data.csv", "posterior_grid.csv", "posterior.png",
                        "posterior.svg", "posterior.gp", "config.yaml", "meta.json", "data.csv"}) {
    EXPECT_TRUE(fs::exists(dir.path() / "run" / f)) << f;
  }
  for (const auto& e : fs::directory_iterator(dir.path() / "run")) {
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();  // nothing half-written left behind
  }
  const nlohmann::json s = read_json(dir.path() / "run/summary.json");
  EXPECT_EQ(s["n"], 60);
  EXPECT_EQ(s["kernel"], "matern52");
  ASSERT_EQ(s["lengthscales"].size(), 1u);
  const double l = s["lengthscales"][0];
  EXPECT_GT(l, 0.1);  // sin(3x) has a length scale of a few tenths
  EXPECT_LT(l, 2.0);
  // The synthetic noise sd is 0.2 (variance 0.04): the fit should find it within a factor 2.
  const double noise = s["noise_variance"];
  EXPECT_GT(noise, 0.02);
  EXPECT_LT(noise, 0.08);
  EXPECT_LT(static_cast<double>(s["rmse_at_data"]), 0.3);
  EXPECT_TRUE(std::isfinite(static_cast<double>(s["log_marginal_likelihood"])));
  EXPECT_EQ(s["fit"]["starts"].size(), 6u);  // the initial guess + 5 restarts
  const core::CsvTable grid = core::read_csv(dir.path() / "run/posterior_grid.csv");
  EXPECT_EQ(grid.rows.size(), 200u);
  EXPECT_EQ(grid.header, (std::vector<std::string>{"x", "mean", "sd", "sd_predictive"}));
  const nlohmann::json meta = read_json(dir.path() / "run/meta.json");
  EXPECT_TRUE(meta.contains("git_commit"));
  ASSERT_GE(meta["command_line"].size(), 2u);
  EXPECT_EQ(meta["command_line"][1], "gp");  // the command is recorded as run
  EXPECT_EQ(meta["seeds"]["master"], 0);
}

TEST(CliGp, SameSeedSameResultForAnyThreadCountOtherSeedOtherData) {
  TempDir dir("gp-seed");
  ASSERT_EQ(run_maxinfo("gp --quiet --threads 1 --out " + dir.str("a")).exit_code, 0);
  ASSERT_EQ(run_maxinfo("gp --quiet --threads 2 --out " + dir.str("b")).exit_code, 0);
  ASSERT_EQ(run_maxinfo("gp --quiet --seed 7 --out " + dir.str("c")).exit_code, 0);
  EXPECT_EQ(read_file(dir.path() / "a/summary.json"), read_file(dir.path() / "b/summary.json"));
  EXPECT_NE(read_file(dir.path() / "a/data.csv"), read_file(dir.path() / "c/data.csv"));
}

TEST(CliGp, UserCsvInTwoDimensions) {
  TempDir dir("gp-csv");
  {
    std::ofstream f(dir.path() / "points.csv");
    f << "x1,x2,other,target\n";
    for (int i = 0; i < 80; ++i) {
      const double a = (i % 9) / 8.0, b = (i / 9) / 8.0;
      f << a << "," << b << ",99," << std::sin(3 * a) + b << "\n";
    }
  }
  const CommandOutput r =
      run_maxinfo("gp --quiet --data " + dir.str("points.csv") +
                  " --x x1,x2 --y target --kernel rbf --restarts 2 --out " + dir.str("run"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json s = read_json(dir.path() / "run/summary.json");
  EXPECT_EQ(s["lengthscales"].size(), 2u);
  EXPECT_EQ(s["kernel"], "rbf");
  EXPECT_EQ(s["inputs"], (std::vector<std::string>{"x1", "x2"}));
  EXPECT_LT(static_cast<double>(s["rmse_at_data"]), 0.05);    // noise-free smooth data
  EXPECT_TRUE(fs::exists(dir.path() / "run/posterior.png"));  // mean and sd maps in 2-D
  EXPECT_TRUE(fs::exists(dir.path() / "run/posterior.svg"));
  EXPECT_THAT(read_file(dir.path() / "run/posterior.gp"), HasSubstr("with image"));
  const core::CsvTable grid = core::read_csv(dir.path() / "run/posterior_grid.csv");
  EXPECT_EQ(grid.rows.size(), 2500u);  // 50 × 50
}

TEST(CliGp, ThreeDimensionsGetAGridButNoPlot) {
  TempDir dir("gp-3d");
  {
    std::ofstream f(dir.path() / "p.csv");
    f << "a,b,c,y\n";
    for (int i = 0; i < 30; ++i)
      f << (i % 3) * 0.5 << "," << (i % 5) * 0.25 << "," << i / 30.0 << "," << i % 7 << "\n";
  }
  const CommandOutput r = run_maxinfo("gp --quiet --restarts 1 --data " + dir.str("p.csv") +
                                      " --out " + dir.str("run"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(dir.path() / "run/posterior.png"));
  EXPECT_EQ(core::read_csv(dir.path() / "run/posterior_grid.csv").rows.size(),
            27u * 27u * 27u);  // ⌊20000^⅓⌋ per axis
}

TEST(CliGp, ConfigFileThenSetOverrides) {
  TempDir dir("gp-config");
  const std::string config =
      std::string(MAXINFO_SOURCE_DIR) + "/experiments/configs/gp-example.yaml";
  const CommandOutput r = run_maxinfo("gp --quiet --config " + config +
                                      " --set synthetic.n=150 --out " + dir.str("run"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json s = read_json(dir.path() / "run/summary.json");
  EXPECT_EQ(s["kernel"], "rbf");             // from the file
  EXPECT_EQ(s["n"], 150);                    // --set beats the file's 200
  EXPECT_EQ(s["fit"]["starts"].size(), 9u);  // the file's restarts: 8
  const std::string resolved = read_file(dir.path() / "run/config.yaml");
  EXPECT_THAT(resolved, HasSubstr("n: 150"));
  EXPECT_THAT(resolved, HasSubstr("noise_sd: 0.1"));
  const nlohmann::json meta = read_json(dir.path() / "run/meta.json");
  EXPECT_EQ(meta["seeds"]["master"], 1);
}

TEST(CliGp, BadInputExitsTwoWithAClearMessage) {
  TempDir dir("gp-bad");
  {
    std::ofstream f(dir.path() / "bad.csv");
    f << "x,y\n0.1,1\n0.2,abc\n";
  }
  CommandOutput r = run_maxinfo("gp --data " + dir.str("bad.csv") + " --out " + dir.str("o1"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("bad.csv:3:2 'y': 'abc' is not a number"));
  EXPECT_FALSE(fs::exists(dir.path() / "o1"));  // no folder for a run that never started

  r = run_maxinfo("gp --no-such-flag");
  EXPECT_EQ(r.exit_code, 2);
  r = run_maxinfo("gp --data " + dir.str("missing.csv"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("missing.csv"));
  r = run_maxinfo("gp --kernel cubic --out " + dir.str("o2"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("valid kernels: rbf, matern12, matern32, matern52"));
  r = run_maxinfo("gp --set restarts=-1 --out " + dir.str("o2"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("'restarts'"));
  r = run_maxinfo("gp --set no_such_key=1 --out " + dir.str("o2"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("no_such_key"));
  r = run_maxinfo("gp --data " + dir.str("bad.csv") + " --y nope --out " + dir.str("o2"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("no column 'nope'"));
}

TEST(CliGp, DuplicateColumnsInTheHeaderOrInXAreRefusedNamingTheColumn) {
  TempDir dir("gp-dup");
  std::ofstream(dir.path() / "dup.csv") << "x,x,y\n0.1,0.5,1\n0.2,0.7,2\n0.3,0.1,3\n";
  CommandOutput r =
      run_maxinfo("gp --quiet --data " + dir.str("dup.csv") + " --out " + dir.str("o1"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("dup.csv:1: duplicate column name 'x' (columns 1 and 2)"));
  std::ofstream(dir.path() / "ok.csv") << "a,b,y\n0.1,0.5,1\n0.2,0.7,2\n0.3,0.1,3\n";
  r = run_maxinfo("gp --quiet --data " + dir.str("ok.csv") + " --x a,a --out " + dir.str("o1"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("config key 'x': column 'a' is listed twice"));
  EXPECT_FALSE(fs::exists(dir.path() / "o1"));
}

TEST(CliGp, NegativeRestartsAreRefusedNotTakenAsTheDefault) {
  TempDir dir("gp-restarts");
  const CommandOutput r = run_maxinfo("gp --quiet --restarts -1 --out " + dir.str("o"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output,
              HasSubstr("config key 'restarts': expected an integer in [0, 1000], got '-1'"));
  EXPECT_FALSE(fs::exists(dir.path() / "o"));
  const CommandOutput text = run_maxinfo("gp --quiet --restarts many --out " + dir.str("o"));
  EXPECT_EQ(text.exit_code, 2) << text.output;
  EXPECT_THAT(text.output, HasSubstr("config key 'restarts'"));
  EXPECT_THAT(text.output, HasSubstr("'many'"));
  const CommandOutput zero = run_maxinfo("gp --quiet --restarts 0 --out " + dir.str("z"));
  ASSERT_EQ(zero.exit_code, 0) << zero.output;
  EXPECT_EQ(read_json(dir.path() / "z/summary.json")["fit"]["starts"].size(), 1u);
}

TEST(CliGp, ADirectoryOrFifoAsDataIsNamedForWhatItIs) {
  TempDir dir("gp-notfile");
  CommandOutput r = run_maxinfo("gp --quiet --data " + dir.str() + " --out " + dir.str("o"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("is a directory, not a file"));
  EXPECT_THAT(r.output, ::testing::Not(HasSubstr("does not exist")));
  ASSERT_EQ(run_shell("mkfifo " + dir.str("fifo")).exit_code, 0);
  r = run_maxinfo("gp --quiet --data " + dir.str("fifo") + " --out " + dir.str("o"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("is not a regular file (it is a FIFO)"));
}

TEST(CliGp, RefusesANonEmptyFolderWithoutForce) {
  TempDir dir("gp-force");
  ASSERT_EQ(run_maxinfo("gp --quiet --out " + dir.str("run")).exit_code, 0);
  const std::string before = read_file(dir.path() / "run/summary.json");
  const CommandOutput r = run_maxinfo("gp --quiet --seed 3 --out " + dir.str("run"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("--force"));
  EXPECT_EQ(read_file(dir.path() / "run/summary.json"), before);  // untouched
  EXPECT_EQ(run_maxinfo("gp --quiet --seed 3 --force --out " + dir.str("run")).exit_code, 0);
  EXPECT_NE(read_file(dir.path() / "run/summary.json"), before);
}

TEST(CliGp, APlotFailureExitsOneAndKeepsTheFinishedCsvs) {
  TempDir dir("gp-fail");
  // Without gnuplot on the PATH the plot step fails after the fit: exit 1, and the CSVs the
  // fit finished stay (a later failure never deletes a complete CSV).
  const CommandOutput r =
      run_maxinfo_env("PATH=/nonexistent", "gp --quiet --out " + dir.str("run"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("gnuplot not found: install the Debian package gnuplot-nox"));
  EXPECT_THAT(r.output, HasSubstr("the CSVs it finished are kept in " + dir.str("run")));
  EXPECT_TRUE(fs::exists(dir.path() / "run" / "summary.json"));
  EXPECT_THAT(read_file(dir.path() / "run" / "meta.json"), HasSubstr("\"complete\": false"));
}

TEST(CliGp, HelpExplainsAndListWorks) {
  CommandOutput r = run_maxinfo("gp --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("--kernel"));
  EXPECT_THAT(r.output, HasSubstr("summary.json"));
  r = run_maxinfo("list schedules");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* name : {"constant", "power", "inverse-log", "linear", "explore-first"}) {
    EXPECT_THAT(r.output, HasSubstr(name));
  }
  EXPECT_EQ(run_maxinfo("").exit_code, 2);  // a subcommand is required
}

}  // namespace
}  // namespace maxinfo::testing
