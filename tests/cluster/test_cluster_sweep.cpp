// `maxinfo sweep` on a real Slurm (label cluster): job arrays of bandit, tabular and deep cells
// equal the same sweep run locally and a direct compare; a cell killed with scancel is resubmitted
// and equals the uninterrupted one; USR1 checkpoints, requeues and resumes identically.
// Needs a running Slurm (scripts/slurm.sh start, SLURM_CONF set): without one these tests FAIL.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <thread>

#include "cli_helpers.hpp"
#include "maxinfo/core/csv.hpp"

namespace maxinfo::testing {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

// Waits for cond, polling every 200 ms, for at most `seconds`.
bool wait_for(const std::function<bool()>& cond, int seconds) {
  const auto start = std::chrono::steady_clock::now();
  while (!cond()) {
    if (std::chrono::steady_clock::now() - start > std::chrono::seconds(seconds)) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return true;
}

// "done N" etc. from `sweep status`.
int count_of(const std::string& status, const std::string& state) {
  const std::regex re(state + " ([0-9]+)");
  std::smatch m;
  return std::regex_search(status, m, re) ? std::stoi(m[1].str()) : -1;
}

// Waits until every cell of dir is done; fails (with the status and the logs) if one fails.
// A cell counts as failed only after 5 polls in a row (1 s): while Slurm requeues a task it
// is briefly in no queue state, and status sees a cell that stopped.
void wait_until_done(const fs::path& dir, int cells, int seconds) {
  std::string last;
  int failed_polls = 0;
  const bool ok = wait_for(
      [&] {
        last = run_maxinfo("sweep status " + dir.string()).output;
        failed_polls = count_of(last, "failed") > 0 ? failed_polls + 1 : 0;
        return count_of(last, "done") == cells || failed_polls >= 5;
      },
      seconds);
  std::string logs;
  if (fs::exists(dir / "slurm" / "logs"))
    for (const auto& e : fs::directory_iterator(dir / "slurm" / "logs"))
      logs += e.path().filename().string() + ":\n" + read_file(e.path()) + "\n";
  ASSERT_TRUE(ok) << "timed out; last status:\n" << last << logs;
  ASSERT_EQ(count_of(last, "done"), cells) << last << logs;
}

std::string job_of(const fs::path& dir) {
  const nlohmann::json jobs = nlohmann::json::parse(read_file(dir / "slurm" / "jobs.json"));
  return jobs.back().at("job_id").get<std::string>();
}

void expect_same_reports(const fs::path& a, const fs::path& b, const std::string& what) {
  for (const char* f : {"compare.csv", "curves.csv", "cells.csv"})
    EXPECT_EQ(read_file(a / f), read_file(b / f)) << what << ": " << f << " differs";
}

// The step column of a CSV, to check that no row was lost or written twice.
std::vector<std::string> steps_of(const fs::path& csv) {
  const core::CsvTable t = core::read_csv(csv);
  std::vector<std::string> out;
  for (const auto& row : t.rows) out.push_back(row[t.column("step")]);
  return out;
}

const char* kDeepBase =
    "experiment: deep\nenv: {name: pendulum}\nbatch_size: 32\nlog_every: 100\n"
    "checkpoint_every: 200\neval: {every: 250, episodes: 1}\n"
    "agent: {name: sac, hidden: [32, 32], ensemble: {members: 3, hidden: [32, 32]}}\n";

}  // namespace

TEST(ClusterSweep, SlurmIsRunning) {
  const CommandOutput r = run_shell("sinfo -h -o %T");
  ASSERT_EQ(r.exit_code, 0) << "sinfo failed: is Slurm running (scripts/slurm.sh start) and "
                               "SLURM_CONF set?\n"
                            << r.output;
  EXPECT_THAT(r.output,
              ::testing::AnyOf(HasSubstr("idle"), HasSubstr("mixed"), HasSubstr("allocated")))
      << r.output;
}

// Bandit, tabular and deep sweeps (2 variants x 3 seeds each) as Slurm job arrays: what collect
// reports equals the same sweep run with `sweep run` and a direct `maxinfo compare`.
TEST(ClusterSweep, JobArraysEqualLocalRunsAndCompare) {
  TempDir dir("cluster-sweeps");
  struct Kind {
    std::string name, experiment, base, vary_key, vary_yaml, vary_cli;
  };
  const std::vector<Kind> kinds = {
      {"bandit", "bandit",
       "experiment: bandit\nhorizon: 50\nreplicates: 2\npolicies: [eps-maxinfo, gp-ucb]\n"
       "arms: {count: 30}\n",
       "problem.noise_sd", "[0.05, 0.2]", "0.05,0.2"},
      {"tabular run", "tabular",
       "experiment: tabular\nepisodes: 20\nreplicates: 2\nagents: [q-learning, psrl]\n"
       "env: {name: deepsea, size: 5}\n",
       "gamma", "[0.9, 0.99]", "0.9,0.99"},
      {"deep train", "deep", std::string(kDeepBase) + "steps: 500\n", "agent.name",
       "[sac, maxinfosac]", "sac,maxinfosac"},
  };
  for (const Kind& k : kinds) {
    const fs::path base = dir.path() / (k.experiment + "-base.yaml");
    const fs::path file = dir.path() / (k.experiment + ".yaml");
    std::ofstream(base) << k.base;
    std::ofstream(file) << "command: " << k.name << "\nconfig: " << base.filename().string()
                        << "\nvary:\n  " << k.vary_key << ": " << k.vary_yaml
                        << "\nseeds: [0, 1, 2]\nresources: {cpus: 1, mem: 1G, time: '00:20:00'}\n";
    const fs::path slurm = dir.path() / (k.experiment + "-slurm");
    ASSERT_EQ(
        run_maxinfo("sweep plan --quiet " + file.string() + " --out " + slurm.string()).exit_code,
        0);
    const CommandOutput sub = run_maxinfo("sweep submit " + slurm.string() + " --max-running 2");
    ASSERT_EQ(sub.exit_code, 0) << sub.output;
    EXPECT_THAT(sub.output, HasSubstr("submitted job array"));
  }
  for (const Kind& k : kinds) {
    const fs::path slurm = dir.path() / (k.experiment + "-slurm");
    wait_until_done(slurm, 6, 900);
    ASSERT_EQ(run_maxinfo("sweep collect --quiet " + slurm.string()).exit_code, 0) << k.name;
    // one row per (variant, method): 2 policies or agents for bandit and tabular, 1 for deep
    const core::CsvTable rank = core::read_csv(slurm / "report" / "compare.csv");
    EXPECT_EQ(rank.rows.size(), k.experiment == "deep" ? 2u : 4u) << k.name;
    for (const auto& row : rank.rows)
      EXPECT_EQ(row[rank.column("replicates")], k.experiment == "deep" ? "3" : "6") << k.name;
    const std::string status = run_maxinfo("sweep status " + slurm.string()).output;
    EXPECT_THAT(status, HasSubstr("done 6 running 0 pending 0 failed 0 missing 0")) << status;
    // the same sweep here
    const fs::path local = dir.path() / (k.experiment + "-local");
    ASSERT_EQ(run_maxinfo("sweep plan --quiet " + (dir.path() / (k.experiment + ".yaml")).string() +
                          " --out " + local.string())
                  .exit_code,
              0);
    const CommandOutput run = run_maxinfo("sweep run --quiet " + local.string());
    ASSERT_EQ(run.exit_code, 0) << run.output;
    ASSERT_EQ(run_maxinfo("sweep collect --quiet " + local.string()).exit_code, 0);
    expect_same_reports(slurm / "report", local / "report", k.name + " slurm vs sweep run");
    // and a direct compare
    const fs::path cmp = dir.path() / (k.experiment + "-compare");
    const CommandOutput c = run_maxinfo(
        "compare --quiet --base " + (dir.path() / (k.experiment + "-base.yaml")).string() +
        " --vary " + k.vary_key + "=" + k.vary_cli + " --seeds 0,1,2 --out " + cmp.string());
    ASSERT_EQ(c.exit_code, 0) << c.output;
    expect_same_reports(slurm / "report", cmp, k.name + " slurm vs compare");
  }
}

namespace {

// A one-cell deep sweep (3000 steps, checkpoints every 200) planned into dir/name; returns it.
fs::path plan_long_deep_cell(const fs::path& dir, const std::string& name) {
  std::ofstream(dir / "long-base.yaml") << kDeepBase << "steps: 3000\n";
  std::ofstream(dir / "long.yaml")
      << "command: deep train\nconfig: long-base.yaml\nvary: {agent.name: [sac]}\nseeds: [7]\n"
         "resources: {cpus: 1, time: '00:30:00'}\n";
  const fs::path out = dir / name;
  const CommandOutput p =
      run_maxinfo("sweep plan --quiet " + (dir / "long.yaml").string() + " --out " + out.string());
  EXPECT_EQ(p.exit_code, 0) << p.output;
  return out;
}

// The uninterrupted cell, run here.
fs::path reference_cell(const fs::path& dir) {
  const fs::path ref = plan_long_deep_cell(dir, "reference");
  const CommandOutput r = run_maxinfo("sweep cell " + ref.string() + " 0 --quiet");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return ref / "cells/000";
}

void expect_same_cell(const fs::path& cell, const fs::path& ref) {
  for (const char* f : {"eval.csv", "episodes.csv"})
    EXPECT_EQ(read_file(cell / f), read_file(ref / f)) << f;
  // train.csv holds steps/s: its steps must be the same rows, none lost, none twice
  EXPECT_EQ(steps_of(cell / "train.csv"), steps_of(ref / "train.csv"));
  EXPECT_EQ(read_file(cell / "sweep_result.json"), read_file(ref / "sweep_result.json"));
}

}  // namespace

// scancel --signal=KILL on a running deep cell: status calls it failed, resubmit --failed
// completes it from its last checkpoint, equal to the uninterrupted cell.
TEST(ClusterSweep, AKilledDeepCellIsResubmittedAndEqualsTheUninterruptedOne) {
  TempDir dir("cluster-kill");
  const fs::path ref = reference_cell(dir.path());
  const fs::path sweep = plan_long_deep_cell(dir.path(), "killed");
  const CommandOutput sub = run_maxinfo("sweep submit " + sweep.string());
  ASSERT_EQ(sub.exit_code, 0) << sub.output;
  const std::string job = job_of(sweep);
  ASSERT_TRUE(wait_for([&] { return fs::exists(sweep / "cells/000" / "checkpoint.pt"); }, 300))
      << "the cell wrote no checkpoint";
  const CommandOutput kill = run_shell("scancel --signal=KILL " + job + "_0");
  ASSERT_EQ(kill.exit_code, 0) << kill.output;
  std::string status;
  ASSERT_TRUE(wait_for(
      [&] {
        status = run_maxinfo("sweep status " + sweep.string()).output;
        return count_of(status, "failed") == 1;
      },
      120))
      << status;
  EXPECT_FALSE(fs::exists(sweep / "cells/000" / "sweep_result.json"));
  const CommandOutput again = run_maxinfo("sweep resubmit " + sweep.string() + " --failed");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_THAT(again.output, HasSubstr("resubmitted 1 cells (0)"));
  wait_until_done(sweep, 1, 600);
  // the resubmitted task continued from the checkpoint rather than starting again
  const std::string second = read_file(sweep / "slurm" / "logs" / (job_of(sweep) + "_0.out"));
  EXPECT_THAT(second, HasSubstr("resuming (each seed from its checkpoint)")) << second;
  expect_same_cell(sweep / "cells/000", ref);
  EXPECT_THAT(run_maxinfo("sweep resubmit " + sweep.string()).output,
              HasSubstr("nothing to resubmit"));
}

// USR1 to the batch shell (what --signal=B:USR1@120 sends before the time limit): the cell
// checkpoints and exits 138, the script requeues the task, and the requeued task resumes and
// finishes identical to the uninterrupted cell.
TEST(ClusterSweep, USR1CheckpointsRequeuesAndResumesIdentically) {
  TempDir dir("cluster-usr1");
  const fs::path ref = reference_cell(dir.path());
  const fs::path sweep = plan_long_deep_cell(dir.path(), "requeued");
  ASSERT_EQ(run_maxinfo("sweep submit " + sweep.string()).exit_code, 0);
  const std::string job = job_of(sweep);
  ASSERT_TRUE(wait_for([&] { return fs::exists(sweep / "cells/000" / "checkpoint.pt"); }, 300));
  const CommandOutput usr1 = run_shell("scancel --batch --signal=USR1 " + job + "_0");
  ASSERT_EQ(usr1.exit_code, 0) << usr1.output;
  // The script says it requeues; Slurm starts the task again once its old credential expires
  // (AuthInfo=cred_expire, 10 s in scripts/slurm.sh; a site's default is 120 s).
  const fs::path log_file = sweep / "slurm" / "logs" / (job + "_0.out");
  ASSERT_TRUE(
      wait_for([&] { return read_file(log_file).find("requeueing") != std::string::npos; }, 180))
      << "the task was not requeued: " << read_file(log_file);
  wait_until_done(sweep, 1, 600);
  std::string log;
  for (const auto& e : fs::directory_iterator(sweep / "slurm" / "logs")) log += read_file(e.path());
  EXPECT_THAT(log, HasSubstr("stopped at a checkpoint (exit 138); requeueing"));
  EXPECT_THAT(log, HasSubstr("restart 1"));
  EXPECT_THAT(log, HasSubstr("resuming (each seed from its checkpoint)"));
  expect_same_cell(sweep / "cells/000", ref);
}

}  // namespace maxinfo::testing
