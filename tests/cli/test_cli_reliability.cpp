// The reliability promises (docs/reliability.md) for the commands without libtorch: a failed or
// interrupted plot keeps the finished CSVs, overflowing inputs are refused, and --force replaces
// only a run's own files, and only once the new run has succeeded.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_helpers.hpp"

namespace maxinfo::testing {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
namespace fs = std::filesystem;

const std::string kTiny =
    "bandit --quiet --problem gaussian-arms --set 'problem.means=[0.1, 0.5, 0.9]' "
    "--policies ucb1,greedy -T 50 -R 2 ";

// A folder with a fake `gnuplot` running `body`; returns "PATH=...:$PATH" to put it first.
std::string fake_gnuplot(const TempDir& dir, const std::string& body) {
  const fs::path bin = dir.path() / "fakebin";
  fs::create_directories(bin);
  std::ofstream(bin / "gnuplot") << "#!/bin/sh\n" << body << "\n";
  fs::permissions(bin / "gnuplot", fs::perms::owner_all);
  return "PATH=" + bin.string() + ":$PATH";
}

bool has_staging_leftovers(const fs::path& parent) {
  for (const auto& e : fs::directory_iterator(parent))
    if (e.path().filename().string().find(".maxinfo-new-") != std::string::npos) return true;
  return false;
}

TEST(CliReliability, AFailedPlotKeepsTheCsvsAndTheLogAndPlotRedrawsThem) {
  TempDir dir("rel-plot-fail");
  const fs::path run = dir.path() / "run";
  const CommandOutput r = run_maxinfo_env(fake_gnuplot(dir, "echo broken >&2; exit 3"),
                                          kTiny + "--out " + run.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("gnuplot failed"));
  EXPECT_THAT(r.output, HasSubstr("maxinfo plot " + run.string()));
  for (const char* f :
       {"steps.csv", "summary.csv", "curves.csv", "config.yaml", "regret.gp", "regret.gnuplot.log"})
    EXPECT_TRUE(fs::exists(run / f)) << f;
  EXPECT_THAT(read_file(run / "regret.gnuplot.log"), HasSubstr("broken"));
  EXPECT_FALSE(meta_of(run).value("complete", true));

  const CommandOutput p = run_maxinfo("plot " + run.string());
  ASSERT_EQ(p.exit_code, 0) << p.output;
  EXPECT_TRUE(fs::exists(run / "regret.png"));
}

TEST(CliReliability, CtrlCWhileGnuplotRunsExits130AndKeepsTheCsvs) {
  TempDir dir("rel-plot-int");
  const fs::path run = dir.path() / "run";
  // As a terminal does: SIGINT to the whole process group (its own session, so not to us).
  const CommandOutput r =
      run_shell(fake_gnuplot(dir, "kill -INT 0; sleep 5") + " setsid -w " +
                std::string(MAXINFO_BINARY) + " " + kTiny + "--out " + run.string());
  EXPECT_EQ(r.exit_code, 130) << r.output;
  EXPECT_THAT(r.output, HasSubstr("interrupted"));
  EXPECT_TRUE(fs::exists(run / "steps.csv"));
  EXPECT_TRUE(fs::exists(run / "summary.csv"));
}

TEST(CliReliability, AnOverflowingArmMeanIsRefusedAtInput) {
  TempDir dir("rel-overflow");
  for (const char* T : {"2000", "50"}) {
    const CommandOutput r = run_maxinfo(
        std::string("bandit --quiet --problem gaussian-arms --set 'problem.means=[0.1, 1e308]' "
                    "--policies ucb1,ts -R 2 -T ") +
        T + " --out " + dir.str(std::string("r") + T));
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_THAT(r.output, HasSubstr("problem.means[1]"));
    EXPECT_THAT(r.output, HasSubstr("|mean| <= 1e12"));
    EXPECT_FALSE(fs::exists(dir.path() / (std::string("r") + T)));
  }
}

TEST(CliReliability, ForceRefusesAFolderThatIsNotARunFolderAndTouchesNothing) {
  TempDir dir("rel-force-foreign");
  const fs::path mine = dir.path() / "mine";
  fs::create_directories(mine);
  std::ofstream(mine / "thesis.tex") << "precious";
  fs::create_directory_symlink(mine, dir.path() / "link");
  for (const fs::path& out : {mine, dir.path() / "link"}) {
    const CommandOutput r = run_maxinfo(kTiny + "--force --out " + out.string());
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_THAT(r.output, HasSubstr("is not a maxinfo run folder"));
    EXPECT_EQ(read_file(mine / "thesis.tex"), "precious");
  }
  // --out . from inside it: the same folder named as `.`.
  const CommandOutput dot =
      run_shell("cd " + mine.string() + " && " + MAXINFO_BINARY + " " + kTiny + "--force --out .");
  EXPECT_EQ(dot.exit_code, 2) << dot.output;
  EXPECT_EQ(read_file(mine / "thesis.tex"), "precious");
}

TEST(CliReliability, ForceReplacesOnlyTheRunsOwnFilesAndOnlyAfterTheNewRunSucceeded) {
  TempDir dir("rel-force-run");
  const fs::path run = dir.path() / "run";
  ASSERT_EQ(run_maxinfo(kTiny + "--seed 1 --out " + run.string()).exit_code, 0);
  const std::string old_steps = read_file(run / "steps.csv");
  std::ofstream(run / "notes.txt") << "mine";

  // A forced run that fails (its plot) leaves the old results as they were.
  const CommandOutput bad = run_maxinfo_env(fake_gnuplot(dir, "exit 1"),
                                            kTiny + "--seed 2 --force --out " + run.string());
  EXPECT_EQ(bad.exit_code, 1) << bad.output;
  EXPECT_THAT(bad.output, HasSubstr("are untouched"));
  EXPECT_EQ(read_file(run / "steps.csv"), old_steps);
  EXPECT_TRUE(meta_of(run).value("complete", false));
  for (const auto& e : fs::directory_iterator(dir.path()))
    if (e.path().filename().string().find(".maxinfo-new-") != std::string::npos)
      fs::remove_all(e.path());  // the failed run's kept CSVs

  // A forced run that succeeds replaces the run's files and keeps the user's.
  const CommandOutput good = run_maxinfo(kTiny + "--seed 2 --force --out " + run.string());
  ASSERT_EQ(good.exit_code, 0) << good.output;
  EXPECT_NE(read_file(run / "steps.csv"), old_steps);
  EXPECT_EQ(read_file(run / "notes.txt"), "mine");
  EXPECT_TRUE(meta_of(run).value("complete", false));
  EXPECT_EQ(meta_of(run).value("seeds", nlohmann::json::object()).value("master", 0), 2);
  EXPECT_FALSE(has_staging_leftovers(dir.path()));
}

TEST(CliReliability, ATabularRunWhosePlotFailedIsRedrawnByPlot) {
  TempDir dir("rel-tabular-plot");
  const fs::path run = dir.path() / "check";
  const CommandOutput r = run_maxinfo_env(
      fake_gnuplot(dir, "exit 1"), "tabular check --quiet --env chain --out " + run.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(fs::exists(run / "checks.csv"));
  EXPECT_TRUE(fs::exists(run / "convergence.csv"));
  const CommandOutput p = run_maxinfo("plot " + run.string());
  ASSERT_EQ(p.exit_code, 0) << p.output;
  EXPECT_THAT(p.output, HasSubstr("redrew convergence"));
  EXPECT_TRUE(fs::exists(run / "convergence.png"));
  EXPECT_TRUE(fs::exists(run / "convergence.svg"));
}

TEST(CliReliability, AFreshRunFolderIsMarkedAsARunFromItsStart) {
  TempDir dir("rel-meta-start");
  const fs::path run = dir.path() / "run";
  // A plot that fails leaves the folder incomplete but recognisably maxinfo's.
  run_maxinfo_env(fake_gnuplot(dir, "exit 1"), kTiny + "--out " + run.string());
  const nlohmann::json meta = meta_of(run);
  EXPECT_EQ(meta.value("command", ""), "bandit");
  EXPECT_FALSE(meta.value("complete", true));
  // ... so --force may replace it.
  const CommandOutput r = run_maxinfo(kTiny + "--force --out " + run.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(meta_of(run).value("complete", false));
}

TEST(CliReliability, SigtermWhileACsvIsWrittenLeavesNoTemporaryFile) {
  TempDir dir("rel-sigterm-tmp");
  const fs::path run = dir.path() / "run", pid_file = dir.path() / "pid";
  // A run whose steps.csv (1.2M rows) takes long enough to write that we catch it mid-write.
  const std::string cmd = std::string(MAXINFO_BINARY) +
                          " bandit --quiet --problem gaussian-arms --set 'problem.means=[0.1, "
                          "0.9]' --policies greedy -T 20000 -R 60 --threads 1 --out " +
                          run.string() + " > /dev/null 2>&1 & echo $! > " + pid_file.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const pid_t pid = read_pid(pid_file);
  ASSERT_GT(pid, 0);
  bool caught = false;
  for (int i = 0; i < 200000 && !caught; ++i) {
    std::error_code ec;
    if (fs::file_size(run / "steps.csv.tmp", ec) > 0 && !ec) {
      ::kill(pid, SIGTERM);
      caught = true;
    } else {
      ::usleep(100);
    }
  }
  ASSERT_TRUE(caught) << "steps.csv.tmp never appeared";
  for (int i = 0; i < 500 && ::kill(pid, 0) == 0; ++i) ::usleep(10000);
  EXPECT_FALSE(fs::exists(run / "steps.csv.tmp"));
  EXPECT_FALSE(fs::exists(run / "steps.csv"));  // it was never finished
}

}  // namespace
}  // namespace maxinfo::testing
