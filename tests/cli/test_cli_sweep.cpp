// End-to-end: `maxinfo sweep` on the local backend and its Slurm front end without a Slurm
// (dry runs, a missing or refusing sbatch), and compare as the same expansion and collection.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

#include "cli_helpers.hpp"
#include "maxinfo/core/csv.hpp"
#include "maxinfo/core/statistics.hpp"

namespace maxinfo::testing {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

const char* kBase =
    "horizon: 60\nreplicates: 3\npolicies: [eps-maxinfo, gp-ucb]\narms: {count: 30}\n";

void write_sweep(const fs::path& file, const std::string& extra = "seeds: [0, 1]\n") {
  std::ofstream(file) << "command: bandit\nconfig: base.yaml\n"
                      << "vary:\n  problem.noise_sd: [0.05, 0.2]\n"
                      << extra;
}

TEST(CliSweep, CellsEqualDirectRunsAndCollectEqualsCompare) {
  TempDir dir("sweep-local");
  std::ofstream(dir.path() / "base.yaml") << kBase;
  write_sweep(dir.path() / "s.yaml");
  const CommandOutput plan =
      run_maxinfo("sweep plan " + dir.str("s.yaml") + " --out " + dir.str("sw"));
  ASSERT_EQ(plan.exit_code, 0) << plan.output;
  EXPECT_THAT(plan.output, HasSubstr("4 cells (2 variants x 2 seeds)"));
  EXPECT_THAT(plan.output, HasSubstr("CPU-seconds (an estimate"));
  for (const char* c : {"cells/000", "cells/001", "cells/002", "cells/003"})
    EXPECT_TRUE(fs::is_directory(dir.path() / "sw" / c)) << c;
  // planning the same file again changes nothing
  const CommandOutput again =
      run_maxinfo("sweep plan " + dir.str("s.yaml") + " --out " + dir.str("sw"));
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_THAT(again.output, HasSubstr("already planned: 4 cells, 0 done"));

  const CommandOutput run = run_maxinfo("sweep run --quiet " + dir.str("sw") + " --jobs 2");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  // cell 2 is variant 2 (noise 0.2), seed 0: the same as that direct run
  const CommandOutput direct =
      run_maxinfo("bandit --quiet --config " + dir.str("base.yaml") +
                  " --set problem.noise_sd=0.2 --seed 0 --out " + dir.str("direct"));
  ASSERT_EQ(direct.exit_code, 0) << direct.output;
  EXPECT_EQ(read_file(dir.path() / "direct" / "steps.csv"),
            read_file(dir.path() / "sw" / "cells/002" / "steps.csv"));
  EXPECT_EQ(meta_of(dir.path() / "sw" / "cells/002")["command"], "bandit");

  const CommandOutput col = run_maxinfo("sweep collect " + dir.str("sw"));
  ASSERT_EQ(col.exit_code, 0) << col.output;
  EXPECT_THAT(col.output, HasSubstr("Ranking by R_T"));
  const CommandOutput cmp =
      run_maxinfo("compare --quiet --base " + dir.str("base.yaml") +
                  " --vary problem.noise_sd=0.05,0.2 --seeds 0,1 --out " + dir.str("cmp"));
  ASSERT_EQ(cmp.exit_code, 0) << cmp.output;
  for (const char* f : {"compare.csv", "curves.csv", "cells.csv"})
    EXPECT_EQ(read_file(dir.path() / "sw" / "report" / f), read_file(dir.path() / "cmp" / f)) << f;
  EXPECT_TRUE(fs::exists(dir.path() / "sw" / "report" / "comparison.png"));
  // collecting again replaces the report it wrote
  EXPECT_EQ(run_maxinfo("sweep collect --quiet " + dir.str("sw")).exit_code, 0);
}

// The report pools every replicate of every seed: its mean and s.e. equal the closed form over
// the six R_T values read from the two cells' steps.csv (a wrong pooling, such as averaging the
// cells' standard errors, gives another s.e.).
TEST(CliSweep, CollectPoolsReplicatesAndSeedsExactly) {
  TempDir dir("sweep-pool");
  std::ofstream(dir.path() / "base.yaml") << kBase;
  write_sweep(dir.path() / "s.yaml");
  ASSERT_EQ(
      run_maxinfo("sweep plan --quiet " + dir.str("s.yaml") + " --out " + dir.str("sw")).exit_code,
      0);
  ASSERT_EQ(run_maxinfo("sweep run --quiet " + dir.str("sw")).exit_code, 0);
  ASSERT_EQ(run_maxinfo("sweep collect --quiet " + dir.str("sw")).exit_code, 0);
  // variant 1 (cells 0, 1): R_T of each replicate, per policy, in cell and replicate order
  std::map<std::string, std::vector<double>> by_policy;
  for (const char* cell : {"cells/000", "cells/001"}) {
    const core::CsvTable t = core::read_csv(dir.path() / "sw" / cell / "steps.csv");
    for (const auto& row : t.rows)
      if (row[t.column("t")] == "60")
        by_policy[row[t.column("policy")]].push_back(std::stod(row[t.column("cumulative_regret")]));
  }
  const std::vector<double>& finals = by_policy["gp-ucb"];
  ASSERT_EQ(finals.size(), 6u);
  ASSERT_EQ(by_policy["eps-maxinfo"].size(), 6u);
  const core::CsvTable rank = core::read_csv(dir.path() / "sw" / "report" / "compare.csv");
  bool found = false;
  for (const auto& row : rank.rows) {
    if (row[rank.column("variant")] != "problem.noise_sd=0.05" ||
        row[rank.column("method")] != "gp-ucb")
      continue;
    found = true;
    EXPECT_NEAR(std::stod(row[rank.column("R_T_mean")]), core::mean(finals), 1e-9);
    EXPECT_NEAR(std::stod(row[rank.column("R_T_se")]), core::standard_error(finals), 1e-9);
    const core::MeanInterval mi = core::mean_interval(finals);
    EXPECT_NEAR(std::stod(row[rank.column("ci_lower")]), mi.lower, 1e-9);
    EXPECT_EQ(row[rank.column("replicates")], "6");
    EXPECT_EQ(row[rank.column("cells")], "2");
  }
  EXPECT_TRUE(found);
  // paired.csv: eps-maxinfo − gp-ucb on the same six draws, against the closed form
  std::vector<double> diff;
  for (std::size_t i = 0; i < 6; ++i) diff.push_back(by_policy["eps-maxinfo"][i] - finals[i]);
  const core::CsvTable pairs = core::read_csv(dir.path() / "sw" / "report" / "paired.csv");
  found = false;
  for (const auto& row : pairs.rows) {
    if (row[pairs.column("variant")] != "problem.noise_sd=0.05" ||
        row[pairs.column("metric")] != "R_T")
      continue;
    found = true;
    EXPECT_EQ(row[pairs.column("method_a")], "eps-maxinfo");
    EXPECT_EQ(row[pairs.column("method_b")], "gp-ucb");
    EXPECT_EQ(row[pairs.column("pairs")], "6");
    EXPECT_NEAR(std::stod(row[pairs.column("mean_difference")]), core::mean(diff), 1e-9);
    EXPECT_NEAR(std::stod(row[pairs.column("se")]), core::standard_error(diff), 1e-9);
    const double t = core::mean(diff) / core::standard_error(diff);
    EXPECT_NEAR(std::stod(row[pairs.column("p_two_sided")]),
                2.0 * (1.0 - core::student_t_cdf(std::abs(t), 5.0)), 1e-9);
  }
  EXPECT_TRUE(found);
}

TEST(CliSweep, StatusAndAPartialCollectSayWhatIsMissing) {
  TempDir dir("sweep-partial");
  std::ofstream(dir.path() / "base.yaml") << kBase;
  write_sweep(dir.path() / "s.yaml");
  ASSERT_EQ(
      run_maxinfo("sweep plan --quiet " + dir.str("s.yaml") + " --out " + dir.str("sw")).exit_code,
      0);
  const CommandOutput before = run_maxinfo("sweep status " + dir.str("sw"));
  ASSERT_EQ(before.exit_code, 0) << before.output;
  EXPECT_THAT(before.output, HasSubstr("done 0 running 0 pending 0 failed 0 missing 4"));
  // one cell by hand, one started and abandoned (a kill leaves files but no result)
  const CommandOutput one = run_maxinfo("sweep cell " + dir.str("sw") + " 1 --quiet");
  ASSERT_EQ(one.exit_code, 0) << one.output;
  EXPECT_THAT(run_maxinfo("sweep cell " + dir.str("sw") + " 1").output, HasSubstr("complete"));
  std::ofstream(dir.path() / "sw" / "cells/002" / "config.yaml") << "partial\n";
  const CommandOutput st = run_maxinfo("sweep status " + dir.str("sw"));
  EXPECT_THAT(st.output, HasSubstr("done 1 running 0 pending 0 failed 1 missing 2")) << st.output;
  const CommandOutput col = run_maxinfo("sweep collect " + dir.str("sw"));
  ASSERT_EQ(col.exit_code, 0) << col.output;
  EXPECT_THAT(col.output, HasSubstr("partial: 1 of 4 cells are done"));
  EXPECT_THAT(col.output, HasSubstr("1/2"));
  // sweep run finishes the rest, rerunning the abandoned cell from the start
  ASSERT_EQ(run_maxinfo("sweep run --quiet " + dir.str("sw")).exit_code, 0);
  EXPECT_THAT(run_maxinfo("sweep status " + dir.str("sw")).output,
              HasSubstr("done 4 running 0 pending 0 failed 0 missing 0"));
  EXPECT_EQ(run_maxinfo("sweep cell " + dir.str("sw") + " 4").exit_code, 2);
  EXPECT_EQ(run_maxinfo("sweep status " + dir.str("base.yaml")).exit_code, 2);
}

TEST(CliSweep, BadSweepFilesAreRefusedNamingTheKey) {
  TempDir dir("sweep-bad");
  std::ofstream(dir.path() / "base.yaml") << kBase;
  struct Case {
    std::string text, expect;
  };
  const std::vector<Case> cases = {
      {"command: bandit\nvary: {horizon: [10, 20]}\nsedes: [1]\n", "unknown key 'sedes'"},
      {"command: bandit\nseeds: [0]\n", "an empty grid"},
      {"command: bandit\nvary: {horizon: []}\n", "vary key 'horizon': an empty list"},
      {"command: bandit\nvary: {horizon: [10, 20]}\nzip: {horizon: [5, 6]}\n",
       "key 'horizon' is varied twice"},
      {"command: bandit\nvary: {horizon: [10, 20]}\nseeds: [0, 3, 0]\n", "seed 0 is listed twice"},
      {"command: bandit\nvary: {seed: [1, 2]}\n", "key 'seed' cannot be varied"},
      {"command: bandit\nvary: {arms: [{count: 3}], arms.count: [4, 5]}\n",
       "key 'arms.count' lies inside the varied key 'arms'"},
      // each value is checked, the second value of the second axis too
      {"command: bandit\nvary: {horizon: [10, 20], arms.count: [5, many]}\n",
       "config key 'arms.count'"},
      {"command: bandit\nzip: {horizon: [10, 20], replicates: [2]}\n",
       "zip key 'replicates' has 1 values"},
      {"command: bandit\nvary: {horizon: [10, 20]}\nvary: {replicates: [2]}\n",
       "duplicate key 'vary'"},
      {"command: bandit\nvary: {horizonn: [10, 20]}\n", "horizonn"},
      {"command: gp\nvary: {horizon: [10, 20]}\n", "key 'command' = 'gp'"},
      {"command: bandit\nvary: {horizon: [10]}\nresources: {cpus: 0}\n", "resources.cpus"},
      {"command: bandit\nvary: {horizon: [10]}\nresources: {time: soon}\n", "resources.time"},
      {"command: bandit\nvary: {horizon: [10]}\nresources: {gpus: 1}\n", "resources.gpus"},
      {"command: bandit\nvary: {horizon: [10]}\nseeds: [0]\nreplicates: 2\n", "not both"},
      {"command: bandit\nvary: {horizon: [10, 20]}\nlabels: [a]\n", "1 names for 2 variants"},
      {"command: bandit\nvary: {horizon: [10, 20]}\nlabels: [a, a]\n",
       "'a' is empty or listed twice"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const fs::path f = dir.path() / ("bad" + std::to_string(i) + ".yaml");
    std::ofstream(f) << cases[i].text;
    const CommandOutput r =
        run_maxinfo("sweep plan " + f.string() + " --out " + dir.str("out" + std::to_string(i)));
    EXPECT_EQ(r.exit_code, 2) << cases[i].text << r.output;
    EXPECT_THAT(r.output, HasSubstr(cases[i].expect)) << cases[i].text;
    EXPECT_FALSE(fs::exists(dir.path() / ("out" + std::to_string(i)))) << cases[i].text;
  }
  // compare's old bug: --vary K=a,b --vary K=c,d ran c/d labelled a/b; now an error
  const CommandOutput twice =
      run_maxinfo("compare --base " + dir.str("base.yaml") +
                  " --vary horizon=10,20 --vary horizon=30,40 --out " + dir.str("c"));
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_THAT(twice.output, HasSubstr("key 'horizon' is varied twice"));
  EXPECT_FALSE(fs::exists(dir.path() / "c"));
  // a folder planned from another sweep file is refused without --force
  write_sweep(dir.path() / "a.yaml");
  write_sweep(dir.path() / "b.yaml", "seeds: [5]\n");
  ASSERT_EQ(
      run_maxinfo("sweep plan --quiet " + dir.str("a.yaml") + " --out " + dir.str("sw")).exit_code,
      0);
  const CommandOutput other =
      run_maxinfo("sweep plan " + dir.str("b.yaml") + " --out " + dir.str("sw"));
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_THAT(other.output, HasSubstr("holds another sweep"));
  EXPECT_TRUE(fs::exists(dir.path() / "sw" / "cells/003"));
  // the old sweep's run state: a failure marker and a submitted job
  fs::create_directories(dir.path() / "sw" / "state");
  fs::create_directories(dir.path() / "sw" / "slurm");
  std::ofstream(dir.path() / "sw" / "state" / "0.failed") << "old failure\n";
  std::ofstream(dir.path() / "sw" / "slurm" / "jobs.json")
      << "[{\"job_id\": \"7\", \"cells\": [0, 1]}]\n";
  const CommandOutput forced =
      run_maxinfo("sweep plan " + dir.str("b.yaml") + " --out " + dir.str("sw") + " --force");
  EXPECT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_THAT(forced.output, HasSubstr("2 cells (2 variants x 1 seeds)"));
  EXPECT_FALSE(fs::exists(dir.path() / "sw" / "cells/003"));
  EXPECT_FALSE(fs::exists(dir.path() / "sw" / "slurm"));
  const std::string fresh =
      run_maxinfo_env("PATH=/usr/bin:/bin", "sweep status " + dir.str("sw")).output;
  EXPECT_THAT(fresh, HasSubstr("failed 0 missing 2")) << fresh;
  // a folder that is not a run folder is never taken over
  fs::create_directories(dir.path() / "mine");
  std::ofstream(dir.path() / "mine" / "notes.txt") << "mine\n";
  EXPECT_EQ(
      run_maxinfo("sweep plan " + dir.str("a.yaml") + " --out " + dir.str("mine") + " --force")
          .exit_code,
      2);
  EXPECT_TRUE(fs::exists(dir.path() / "mine" / "notes.txt"));
}

TEST(CliSweep, SubmitWritesAPlainJobArrayAndFailsClearlyWithoutSlurm) {
  TempDir dir("sweep-submit");
  std::ofstream(dir.path() / "base.yaml") << kBase;
  write_sweep(dir.path() / "s.yaml",
              "seeds: [0, 1]\nresources: {cpus: 2, mem: 2G, time: '00:10:00'}\n");
  ASSERT_EQ(
      run_maxinfo("sweep plan --quiet " + dir.str("s.yaml") + " --out " + dir.str("sw")).exit_code,
      0);
  // no sbatch on PATH: exit 2 naming the package and the local alternative
  const CommandOutput none = run_maxinfo_env("PATH=/nonexistent", "sweep submit " + dir.str("sw"));
  EXPECT_EQ(none.exit_code, 2) << none.output;
  EXPECT_THAT(none.output, HasSubstr("slurm-wlm"));
  EXPECT_THAT(none.output, HasSubstr("sweep run"));
  const CommandOutput dry = run_maxinfo_env(
      "PATH=/nonexistent", "sweep submit " + dir.str("sw") +
                               " --dry-run --partition short --account lab --max-running 3 "
                               "--sbatch-arg=--qos=low");
  ASSERT_EQ(dry.exit_code, 0) << dry.output;
  const std::string script = read_file(dir.path() / "sw" / "slurm" / "sweep.sbatch");
  for (const char* line :
       {"#SBATCH --array=0-3%3", "#SBATCH --cpus-per-task=2", "#SBATCH --mem=2G",
        "#SBATCH --time=00:10:00", "#SBATCH --partition=short", "#SBATCH --account=lab",
        "#SBATCH --signal=B:USR1@120", "#SBATCH --requeue", "#SBATCH --qos=low", "%A_%a.out",
        "SLURM_CPUS_PER_TASK", "scontrol requeue"})
    EXPECT_THAT(script, HasSubstr(line)) << line;
  EXPECT_THAT(script, HasSubstr("'" + fs::canonical(MAXINFO_BINARY).string() + "' sweep cell '" +
                                fs::absolute(dir.path() / "sw").string() + "'"));
  EXPECT_FALSE(fs::exists(dir.path() / "sw" / "slurm" / "jobs.json"));
  // a refusing sbatch: its stderr is shown, exit 1, nothing recorded as submitted
  fs::create_directories(dir.path() / "bin");
  std::ofstream(dir.path() / "bin" / "sbatch")
      << "#!/bin/sh\necho 'sbatch: error: Invalid partition name specified' >&2\nexit 1\n";
  fs::permissions(dir.path() / "bin" / "sbatch", fs::perms::owner_all);
  const CommandOutput refused =
      run_maxinfo_env("PATH=" + dir.str("bin") + ":/usr/bin:/bin", "sweep submit " + dir.str("sw"));
  EXPECT_EQ(refused.exit_code, 1) << refused.output;
  EXPECT_THAT(refused.output, HasSubstr("Invalid partition name specified"));
  EXPECT_THAT(refused.output, HasSubstr("nothing was recorded"));
  EXPECT_FALSE(fs::exists(dir.path() / "sw" / "slurm" / "jobs.json"));
  // an accepting sbatch: the job id is recorded with the cells it holds
  std::ofstream(dir.path() / "bin" / "sbatch")
      << "#!/bin/sh\necho \"$@\" > " << dir.str("args") << "\necho 4242\n";
  const CommandOutput ok =
      run_maxinfo_env("PATH=" + dir.str("bin") + ":/usr/bin:/bin", "sweep submit " + dir.str("sw"));
  ASSERT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_THAT(ok.output, HasSubstr("submitted job array 4242"));
  EXPECT_THAT(read_file(dir.path() / "args"), HasSubstr("--array=0-3"));
  EXPECT_THAT(read_file(dir.path() / "sw" / "slurm" / "jobs.json"), HasSubstr("\"4242\""));
  const CommandOutput twice =
      run_maxinfo_env("PATH=" + dir.str("bin") + ":/usr/bin:/bin", "sweep submit " + dir.str("sw"));
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_THAT(twice.output, HasSubstr("resubmit"));
  EXPECT_EQ(run_maxinfo("sweep submit " + dir.str("sw") + " --time soon --dry-run").exit_code, 2);
}

TEST(CliSweep, ATabularSweepRunsAndCollects) {
  TempDir dir("sweep-tabular");
  std::ofstream(dir.path() / "s.yaml")
      << "command: tabular run\nbase: {episodes: 30, replicates: 2, agents: [q-learning, psrl],"
         " env: {name: deepsea, size: 5}}\nvary:\n  gamma: [0.9, 0.99]\nreplicates: 2\n"
         "labels: [short horizon, long horizon]\n";
  ASSERT_EQ(
      run_maxinfo("sweep plan --quiet " + dir.str("s.yaml") + " --out " + dir.str("sw")).exit_code,
      0);
  ASSERT_EQ(run_maxinfo("sweep run --quiet " + dir.str("sw")).exit_code, 0);
  const CommandOutput col = run_maxinfo("sweep collect --quiet " + dir.str("sw"));
  ASSERT_EQ(col.exit_code, 0) << col.output;
  const core::CsvTable rank = core::read_csv(dir.path() / "sw" / "report" / "compare.csv");
  EXPECT_EQ(rank.rows.size(), 4u);  // 2 variants x 2 agents
  EXPECT_EQ(rank.rows[0][rank.column("replicates")], "4");
  for (const auto& row : rank.rows)
    EXPECT_THAT(row[rank.column("variant")], ::testing::AnyOf("short horizon", "long horizon"));
  EXPECT_EQ(meta_of(dir.path() / "sw" / "cells/003")["command"], "tabular run");
}

// SIGTERM to `sweep run` reaches every running cell (in their own process groups), the runner
// exits 143 once they have stopped, and running it again finishes every cell, each equal to its
// direct run.
TEST(CliSweep, ASignalToSweepRunReachesTheCellsAndARerunCompletes) {
  TempDir dir("sweep-signal");
  std::ofstream(dir.path() / "base.yaml")
      << "horizon: 1500\nreplicates: 4\npolicies: [eps-maxinfo, gp-ucb]\narms: {count: 300}\n";
  std::ofstream(dir.path() / "s.yaml") << "command: bandit\nconfig: base.yaml\n"
                                       << "vary: {problem.noise_sd: [0.05, 0.1, 0.2]}\n"
                                       << "seeds: [0, 1]\n";
  ASSERT_EQ(
      run_maxinfo("sweep plan --quiet " + dir.str("s.yaml") + " --out " + dir.str("sw")).exit_code,
      0);
  const std::string start = "(bash -c 'echo $$ > " + dir.str("pid") + "; exec " + MAXINFO_BINARY +
                            " sweep run --quiet --jobs 2 " + dir.str("sw") +
                            "' > /dev/null 2>&1; echo $? > " + dir.str("rc") + ") &";
  ASSERT_EQ(std::system(start.c_str()), 0);
  const pid_t pid = read_pid(dir.path() / "pid");
  ASSERT_GT(pid, 0);
  for (int i = 0; i < 2000 && !fs::exists(dir.path() / "sw" / "logs" / "cell-1.log"); ++i)
    usleep(5000);
  ASSERT_TRUE(fs::exists(dir.path() / "sw" / "logs" / "cell-1.log"));
  usleep(300000);  // the two cells are working
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  for (int i = 0; i < 6000 && !fs::exists(dir.path() / "rc"); ++i) usleep(10000);
  ASSERT_TRUE(fs::exists(dir.path() / "rc"));
  usleep(50000);
  EXPECT_EQ(read_file(dir.path() / "rc"), "143\n");
  const std::string after = run_maxinfo("sweep status " + dir.str("sw")).output;
  EXPECT_THAT(after, HasSubstr("running 0")) << after;  // no cell outlived the runner
  // the two cells running then (each about a second of work) were stopped, not waited for
  EXPECT_THAT(after, HasSubstr("done 0 ")) << after;
  const CommandOutput again = run_maxinfo("sweep run --quiet " + dir.str("sw"));
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_THAT(run_maxinfo("sweep status " + dir.str("sw")).output, HasSubstr("done 6"));
  const CommandOutput direct =
      run_maxinfo("bandit --quiet --config " + dir.str("base.yaml") +
                  " --set problem.noise_sd=0.05 --seed 1 --out " + dir.str("direct"));
  ASSERT_EQ(direct.exit_code, 0) << direct.output;
  EXPECT_EQ(read_file(dir.path() / "direct" / "steps.csv"),
            read_file(dir.path() / "sw" / "cells/001" / "steps.csv"));
}

}  // namespace
}  // namespace maxinfo::testing
