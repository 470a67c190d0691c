// `maxinfo sweep` under hostile use: a collect --out on the sweep, edited or damaged cell files,
// an interrupted collect, sbatch values that are not one token, grids too large to build, seeds
// that would wrap, cells held by another process, a read-only sweep folder, a disk that fills
// while a cell runs, and the small misleading messages.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <thread>

#include "cli_helpers.hpp"
#include "maxinfo/core/csv.hpp"

namespace maxinfo::testing {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
namespace fs = std::filesystem;

const char* kTinyBase =
    "horizon: 30\nreplicates: 2\npolicies: [eps-maxinfo, gp-ucb]\narms: {count: 10}\n";

// base.yaml and s.yaml (2 noise levels x `seeds`) in dir, planned into dir/sw; returns dir/sw.
fs::path plan_tiny(const TempDir& dir, const std::string& seeds = "seeds: [0]\n") {
  std::ofstream(dir.path() / "base.yaml") << kTinyBase;
  std::ofstream(dir.path() / "s.yaml") << "command: bandit\nconfig: base.yaml\n"
                                       << "vary:\n  problem.noise_sd: [0.05, 0.2]\n"
                                       << seeds;
  const CommandOutput plan =
      run_maxinfo("sweep plan --quiet " + dir.str("s.yaml") + " --out " + dir.str("sw"));
  EXPECT_EQ(plan.exit_code, 0) << plan.output;
  return dir.path() / "sw";
}

// `sweep plan` of a sweep file with the given text; the result of the command.
CommandOutput plan_text(const TempDir& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir.path() / (name + ".yaml")) << text;
  return run_maxinfo("sweep plan " + dir.str(name + ".yaml") + " --out " + dir.str(name));
}

void expect_sweep_intact(const fs::path& sw, const std::string& what) {
  EXPECT_TRUE(fs::exists(sw / "sweep.yaml")) << what;
  EXPECT_TRUE(fs::exists(sw / "cells" / "000" / "sweep_result.json")) << what;
  const CommandOutput st = run_maxinfo("sweep status " + sw.string());
  EXPECT_EQ(st.exit_code, 0) << what << ": " << st.output;
  EXPECT_THAT(st.output, HasSubstr("done 2")) << what;
}

TEST(CliSweepHostile, CollectOutIsNeverTheSweepNorInsideNorAboveIt) {
  TempDir dir("sweep-h-out");
  const fs::path sw = plan_tiny(dir);
  ASSERT_EQ(run_maxinfo("sweep run --quiet " + sw.string()).exit_code, 0);
  for (const std::string& out :
       {sw.string(), sw.string() + "/", sw.string() + "/.", (sw / "cells").string(),
        (sw / "cells" / "000").string(), dir.str(), (sw / "report" / "inner").string()}) {
    for (const char* force : {"", " --force"}) {
      const std::string what = "--out " + out + force;
      const CommandOutput r =
          run_maxinfo("sweep collect --quiet " + sw.string() + " --out " + out + force);
      EXPECT_EQ(r.exit_code, 2) << what << ": " << r.output;
      EXPECT_THAT(r.output, HasSubstr("--out '" + out + "': expected a folder outside")) << what;
      expect_sweep_intact(sw, what);
    }
  }
  // a symlink to the sweep is the sweep
  fs::create_directory_symlink(sw, dir.path() / "link");
  EXPECT_EQ(
      run_maxinfo("sweep collect --quiet " + sw.string() + " --out " + dir.str("link") + " --force")
          .exit_code,
      2);
  expect_sweep_intact(sw, "a symlink");
  // the default report, named or not, and a folder beside the sweep are fine
  EXPECT_EQ(run_maxinfo("sweep collect --quiet " + sw.string()).exit_code, 0);
  EXPECT_EQ(
      run_maxinfo("sweep collect --quiet " + sw.string() + " --out " + (sw / "report").string())
          .exit_code,
      0);
  EXPECT_EQ(
      run_maxinfo("sweep collect --quiet " + sw.string() + " --out " + dir.str("rep")).exit_code,
      0);
  EXPECT_TRUE(fs::exists(dir.path() / "rep" / "compare.csv"));
  expect_sweep_intact(sw, "after the good collects");
}

TEST(CliSweepHostile, ADamagedCellResultIsAnUnfinishedCell) {
  TempDir dir("sweep-h-result");
  const fs::path sw = plan_tiny(dir);
  ASSERT_EQ(run_maxinfo("sweep run --quiet " + sw.string()).exit_code, 0);
  const fs::path r0 = sw / "cells" / "000" / "sweep_result.json";
  const fs::path r1 = sw / "cells" / "001" / "sweep_result.json";
  std::ofstream(r0, std::ios::trunc).flush();  // empty
  nlohmann::json j = nlohmann::json::parse(read_file(r1));
  j["scores"][0]["mean"] = "NaN";
  std::ofstream(r1, std::ios::trunc) << j.dump() << "\n";
  const CommandOutput st = run_maxinfo("sweep status " + sw.string());
  EXPECT_THAT(st.output, HasSubstr("done 0 running 0 pending 0 failed 2")) << st.output;
  const CommandOutput col = run_maxinfo("sweep collect " + sw.string());
  ASSERT_EQ(col.exit_code, 0) << col.output;
  // the note names each file and what is wrong with it
  EXPECT_THAT(col.output, HasSubstr("cell 0 is left out: " + r0.string() + ": not valid JSON"));
  EXPECT_THAT(col.output, HasSubstr("cell 1 is left out: " + r1.string() +
                                    ": scores[0].mean = \"NaN\": expected a finite number"));
  EXPECT_THAT(col.output, HasSubstr("partial: 0 of 2 cells are done"));
  const core::CsvTable rank = core::read_csv(sw / "report" / "compare.csv");
  EXPECT_EQ(rank.rows.size(), 0u);
  EXPECT_THAT(read_file(sw / "report" / "cells.csv"), Not(HasSubstr("true")));
  // sweep cell and sweep run treat them as unfinished: rerun, and then done
  const CommandOutput cell = run_maxinfo("sweep cell --quiet " + sw.string() + " 0");
  ASSERT_EQ(cell.exit_code, 0) << cell.output;
  EXPECT_THAT(cell.output, HasSubstr("cell 0: done"));
  const CommandOutput run = run_maxinfo("sweep run " + sw.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("1 already done; running 1"));
  EXPECT_THAT(run_maxinfo("sweep status " + sw.string()).output, HasSubstr("done 2"));
  // a result whose curve lists do not match its x, or has no scores
  j = nlohmann::json::parse(read_file(r1));
  j["curves"][0]["mean"].push_back(1.0);
  std::ofstream(r1, std::ios::trunc) << j.dump() << "\n";
  std::ofstream(r0, std::ios::trunc) << "{\"scores\": [], \"curves\": []}\n";
  EXPECT_THAT(run_maxinfo("sweep status " + sw.string()).output, HasSubstr("done 0"));
}

// SIGTERM while collect draws (a gnuplot that signals it): the report folder says it is collect's
// and incomplete, collect again replaces it (with or without --force), and `maxinfo plot`
// redraws it as the message says.
TEST(CliSweepHostile, AnInterruptedCollectCanBeRedone) {
  TempDir dir("sweep-h-collect");
  const fs::path sw = plan_tiny(dir);
  ASSERT_EQ(run_maxinfo("sweep run --quiet " + sw.string()).exit_code, 0);
  fs::create_directories(dir.path() / "bin");
  std::ofstream(dir.path() / "bin" / "gnuplot") << "#!/bin/sh\nkill -TERM \"$COLLECT_PID\"\n";
  fs::permissions(dir.path() / "bin" / "gnuplot", fs::perms::owner_all);
  const std::string interrupted = "PATH=" + dir.str("bin") +
                                  ":/usr/bin:/bin bash -c 'export COLLECT_PID=$$; exec " +
                                  MAXINFO_BINARY + " sweep collect --quiet " + sw.string() + "'";
  const CommandOutput r = run_shell(interrupted);
  ASSERT_EQ(r.exit_code, 143) << r.output;
  EXPECT_THAT(r.output, HasSubstr("meta.json says complete: false"));
  const nlohmann::json meta = meta_of(sw / "report");
  EXPECT_EQ(meta.value("command", ""), "sweep collect") << meta.dump();
  EXPECT_EQ(meta.value("complete", true), false);
  EXPECT_TRUE(fs::exists(sw / "report" / "compare.csv"));
  EXPECT_TRUE(fs::exists(sw / "report" / "summary.md"));
  const CommandOutput plot = run_maxinfo("plot " + (sw / "report").string());
  EXPECT_EQ(plot.exit_code, 0) << plot.output;
  EXPECT_TRUE(fs::exists(sw / "report" / "comparison.png"));
  for (const char* redo : {"", " --force"}) {
    const CommandOutput again = run_maxinfo("sweep collect --quiet " + sw.string() + redo);
    ASSERT_EQ(again.exit_code, 0) << redo << again.output;
    EXPECT_EQ(meta_of(sw / "report").value("complete", false), true);
    EXPECT_TRUE(fs::exists(sw / "report" / "comparison.svg"));
  }
  // interrupted while replacing a complete report: that report stays as it was
  const std::string before = read_file(sw / "report" / "compare.csv");
  EXPECT_EQ(run_shell(interrupted).exit_code, 143);
  EXPECT_EQ(meta_of(sw / "report").value("complete", false), true);
  EXPECT_EQ(read_file(sw / "report" / "compare.csv"), before);
  EXPECT_EQ(run_maxinfo("sweep collect --quiet --force " + sw.string()).exit_code, 0);
}

TEST(CliSweepHostile, SbatchValuesMustBeOneToken) {
  TempDir dir("sweep-h-sbatch");
  const fs::path sw = plan_tiny(dir);
  struct Case {
    std::string args, key;
  };
  const std::vector<Case> cases = {
      {"--partition \"$(printf 'short\\nrm -rf /')\"", "--partition"},
      {"--partition 'short rm'", "--partition"},
      {"--account \"$(printf 'lab\\t1')\"", "--account"},
      {"--sbatch-arg=--qos=low --sbatch-arg \"$(printf -- '--qos=x\\nrm -rf /')\"", "--sbatch-arg"},
      {"--sbatch-arg '--qos=low --mail-user=x'", "--sbatch-arg"},
      {"--sbatch-arg ''", "--sbatch-arg"},
  };
  for (const Case& c : cases) {
    const CommandOutput r = run_maxinfo_env("PATH=/nonexistent",
                                            "sweep submit " + sw.string() + " --dry-run " + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr(c.key + " = '")) << c.args;
    EXPECT_THAT(r.output, HasSubstr("expected one token")) << c.args;
    EXPECT_FALSE(fs::exists(sw / "slurm" / "sweep.sbatch")) << c.args;
  }
  // a sweep folder whose name holds a line break cannot go into a job script
  const std::string odd = dir.str() + "/odd$(printf '\\nx')";
  ASSERT_EQ(
      run_maxinfo("sweep plan --quiet " + dir.str("s.yaml") + " --out \"" + odd + "\"").exit_code,
      0);
  const CommandOutput r =
      run_maxinfo_env("PATH=/nonexistent", "sweep submit --dry-run \"" + odd + "\"");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("line break"));
  EXPECT_FALSE(fs::exists(dir.path() / "odd\nx" / "slurm" / "sweep.sbatch"));
  // a space in the folder's name: the job name keeps one token
  ASSERT_EQ(run_maxinfo("sweep plan --quiet " + dir.str("s.yaml") + " --out '" +
                        dir.str("my sweep") + "'")
                .exit_code,
            0);
  ASSERT_EQ(
      run_maxinfo_env("PATH=/nonexistent", "sweep submit --dry-run '" + dir.str("my sweep") + "'")
          .exit_code,
      0);
  EXPECT_THAT(read_file(dir.path() / "my sweep" / "slurm" / "sweep.sbatch"),
              HasSubstr("\n#SBATCH --job-name=maxinfo-my_sweep\n"));
  // and the log path is one quoted value (sbatch splits #SBATCH lines at spaces outside quotes)
  EXPECT_THAT(
      read_file(dir.path() / "my sweep" / "slurm" / "sweep.sbatch"),
      HasSubstr("\n#SBATCH --output=\"" + dir.str("my sweep") + "/slurm/logs/%A_%a.out\"\n"));
  // one token each is written as before
  const CommandOutput ok = run_maxinfo_env(
      "PATH=/nonexistent",
      "sweep submit " + sw.string() + " --dry-run --partition short --sbatch-arg=--qos=low");
  ASSERT_EQ(ok.exit_code, 0) << ok.output;
  const std::string script = read_file(sw / "slurm" / "sweep.sbatch");
  EXPECT_THAT(script, HasSubstr("\n#SBATCH --partition=short\n"));
  EXPECT_THAT(script, HasSubstr("\n#SBATCH --qos=low\nset -u\n"));
}

TEST(CliSweepHostile, TooManyCellsAreRefusedBeforeAnythingIsBuilt) {
  TempDir dir("sweep-h-size");
  std::string values, commas;
  for (int i = 1; i <= 200; ++i) {
    values += (i > 1 ? ", " : "") + std::to_string(i);
    commas += (i > 1 ? "," : "") + std::to_string(i);
  }
  const auto start = std::chrono::steady_clock::now();
  const CommandOutput big =
      plan_text(dir, "big",
                "command: bandit\nvary:\n  horizon: [" + values + "]\n  replicates: [" + values +
                    "]\n  arms.count: [" + values + "]\n");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(big.exit_code, 2) << big.output;
  EXPECT_THAT(big.output, HasSubstr("horizon (200 values) x replicates (200 values) x arms.count "
                                    "(200 values) x 1 seeds is more than 1000 cells"));
  EXPECT_THAT(big.output, HasSubstr("at most 1000 cells"));
  EXPECT_LT(seconds, 5.0);  // nothing of the 8 million variants was built
  EXPECT_FALSE(fs::exists(dir.path() / "big"));
  // 2^64 variants: the product must not wrap round to 0 cells
  std::string keys;
  for (int k = 0; k < 64; ++k) keys += "  key" + std::to_string(k) + ": [1, 2]\n";
  const CommandOutput wide = plan_text(dir, "wide", "command: bandit\nvary:\n" + keys);
  EXPECT_EQ(wide.exit_code, 2) << wide.output;
  EXPECT_THAT(wide.output, HasSubstr("key0 (2 values) x key1 (2 values)"));
  EXPECT_THAT(wide.output, HasSubstr("(58 more keys) x 1 seeds is more than 1000 cells"));
  EXPECT_FALSE(fs::exists(dir.path() / "wide"));
  // the seeds count too
  const CommandOutput seeds =
      plan_text(dir, "seeds", "command: bandit\nvary: {horizon: [10, 20]}\nreplicates: 501\n");
  EXPECT_EQ(seeds.exit_code, 2) << seeds.output;
  EXPECT_THAT(seeds.output, HasSubstr("x 501 seeds is more than 1000 cells"));
  // compare's --vary is the same expansion
  std::ofstream(dir.path() / "base.yaml") << "experiment: bandit\n";
  const CommandOutput cmp =
      run_maxinfo("compare --base " + dir.str("base.yaml") + " --vary horizon=" + commas +
                  " --vary replicates=" + commas + " --out " + dir.str("c"));
  EXPECT_EQ(cmp.exit_code, 2) << cmp.output;
  EXPECT_THAT(cmp.output, HasSubstr("is more than 1000 cells"));
}

TEST(CliSweepHostile, SeedsNeverWrapAndAreReadAsPlainDecimal) {
  TempDir dir("sweep-h-seeds");
  const CommandOutput wrap =
      plan_text(dir, "wrap",
                "command: bandit\nbase: {seed: 18446744073709551615}\nvary: {horizon: [10]}\n"
                "replicates: 3\n");
  EXPECT_EQ(wrap.exit_code, 2) << wrap.output;
  EXPECT_THAT(wrap.output, HasSubstr("key 'replicates' = '3' from seed 18446744073709551615"));
  EXPECT_FALSE(fs::exists(dir.path() / "wrap"));
  // the last seeds that fit
  const CommandOutput edge =
      plan_text(dir, "edge",
                "command: bandit\nbase: {seed: 18446744073709551613}\nvary: {horizon: [10]}\n"
                "replicates: 3\n");
  ASSERT_EQ(edge.exit_code, 0) << edge.output;
  EXPECT_THAT(run_maxinfo("sweep status " + dir.str("edge")).output,
              HasSubstr("18446744073709551615"));
  for (const char* bad : {"-1", "0x10", "1e3", "18446744073709551616", "010"}) {
    const CommandOutput r = plan_text(
        dir, "bad", std::string("command: bandit\nvary: {horizon: [10]}\nseeds: [") + bad + "]\n");
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr(std::string("'") + bad + "' is not a seed")) << bad;
  }
  // replicates: plain decimal too
  for (const char* bad : {"0x10", "+3", "1e2", "010"}) {
    const CommandOutput r =
        plan_text(dir, "rep",
                  std::string("command: bandit\nvary: {horizon: [10]}\nreplicates: ") + bad + "\n");
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr("key 'replicates'")) << bad;
  }
  // an edited sweep.yaml: a seed of -1 is refused, not read as 2^64 - 1
  const fs::path sw = plan_tiny(dir);
  const std::string text = read_file(sw / "sweep.yaml");
  const std::vector<std::pair<std::string, std::string>> edits = {
      {std::regex_replace(text, std::regex("seed: \"?0\"?\n"), "seed: \"-1\"\n"),
       "key 'seed': '-1' is not a seed"},
      {std::regex_replace(text, std::regex("cpus: 1\n"), "cpus: 0x1\n"),
       "key 'resources.cpus' = '0x1': expected an integer in [1, 4096]"},
      {std::regex_replace(text, std::regex("id: 1\n"), "id: 0x1\n"),
       "key 'id' = '0x1': expected a non-negative integer"},
      {std::regex_replace(text, std::regex("id: 1\n"), "id: 01\n"),
       "key 'id' = '01': expected a non-negative integer written in plain decimal"}};
  for (const auto& [edited, expected] : edits) {
    ASSERT_NE(edited, text);
    std::ofstream(sw / "sweep.yaml", std::ios::trunc) << edited;
    const CommandOutput st = run_maxinfo("sweep status " + sw.string());
    EXPECT_EQ(st.exit_code, 2) << st.output;
    EXPECT_THAT(st.output, HasSubstr(expected)) << st.output;
  }
}

// A cell's lock held by another process (here: flock(1) for a second): sweep run waits for it and
// says so, then runs the cell itself since the holder left it unfinished; nothing is "failed".
TEST(CliSweepHostile, ACellHeldByAnotherProcessIsRunningElsewhereNotFailed) {
  TempDir dir("sweep-h-lock");
  const fs::path sw = plan_tiny(dir);
  fs::create_directories(sw / "state");
  const std::string hold =
      "flock -x " + (sw / "state" / "0.lock").string() + " sleep 1 > /dev/null 2>&1 &";
  ASSERT_EQ(std::system(hold.c_str()), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const CommandOutput held = run_maxinfo("sweep status " + sw.string());
  EXPECT_THAT(held.output, HasSubstr("running 1")) << held.output;
  const CommandOutput run = run_maxinfo("sweep run " + sw.string() + " --jobs 2");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("cell 0: running elsewhere"));
  EXPECT_THAT(run.output, Not(HasSubstr("failed")));
  EXPECT_THAT(run.output, HasSubstr("all 2 cells done"));
  EXPECT_THAT(run_maxinfo("sweep status " + sw.string()).output,
              HasSubstr("done 2 running 0 pending 0 failed 0"));
  // two runners on one folder: each cell runs once, and neither reports a failure
  TempDir two("sweep-h-two");
  const fs::path sw2 = plan_tiny(two, "seeds: [0, 1]\n");
  const std::string both = "(" + std::string(MAXINFO_BINARY) + " sweep run " + sw2.string() +
                           " > " + two.str("a.out") + " 2>&1; echo $? > " + two.str("a.rc") +
                           ") & " + MAXINFO_BINARY + " sweep run " + sw2.string() +
                           "; rc=$?; wait; exit $rc";
  const CommandOutput b = run_shell(both);
  EXPECT_EQ(b.exit_code, 0) << b.output;
  EXPECT_THAT(b.output, Not(HasSubstr("failed")));
  EXPECT_EQ(read_file(two.path() / "a.rc"), "0\n") << read_file(two.path() / "a.out");
  EXPECT_THAT(read_file(two.path() / "a.out"), Not(HasSubstr("failed")));
  EXPECT_THAT(run_maxinfo("sweep status " + sw2.string()).output, HasSubstr("done 4"));
}

// A sweep folder on a filesystem remounted read-only: each command names what it cannot write
// (the folder, never the binary) and exits 2, as every other writer does.
TEST(CliSweepHostile, AReadOnlySweepFolderNamesWhatCannotBeWritten) {
  TempDir dir("sweep-h-ro");
  const fs::path mnt = dir.path() / "ro";
  fs::create_directories(mnt);
  ASSERT_EQ(::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=4m"), 0) << "needs root";
  std::ofstream(dir.path() / "base.yaml") << kTinyBase;
  std::ofstream(dir.path() / "s.yaml")
      << "command: bandit\nconfig: base.yaml\nvary: {problem.noise_sd: [0.05]}\n";
  const fs::path sw = mnt / "sw";
  ASSERT_EQ(
      run_maxinfo("sweep plan --quiet " + dir.str("s.yaml") + " --out " + sw.string()).exit_code,
      0);
  // a second sweep whose logs/ and state/ exist already: the cell's log is what cannot be made
  const fs::path sw2 = mnt / "sw2";
  ASSERT_EQ(
      run_maxinfo("sweep plan --quiet " + dir.str("s.yaml") + " --out " + sw2.string()).exit_code,
      0);
  fs::create_directories(sw2 / "logs");
  fs::create_directories(sw2 / "state");
  ASSERT_EQ(::mount("tmpfs", mnt.c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY, "size=4m"), 0);
  const CommandOutput log = run_maxinfo("sweep run " + sw2.string());
  EXPECT_EQ(log.exit_code, 2) << log.output;
  EXPECT_THAT(log.output,
              HasSubstr("cannot write the log " + (sw2 / "logs" / "cell-0.log").string() +
                        ": Read-only file system"));
  EXPECT_THAT(log.output, Not(HasSubstr("cannot start")));
  const CommandOutput lock = run_maxinfo("sweep cell " + sw2.string() + " 0");
  EXPECT_EQ(lock.exit_code, 2) << lock.output;
  EXPECT_THAT(lock.output,
              HasSubstr("cannot write the cell's lock " + (sw2 / "state" / "0.lock").string() +
                        ": Read-only file system"));
  struct Case {
    std::string args, names;
  };
  for (const Case& c : {Case{"sweep run " + sw.string(), (sw / "logs").string()},
                        Case{"sweep cell " + sw.string() + " 0", (sw / "state").string()},
                        Case{"sweep submit --dry-run " + sw.string(), (sw / "slurm").string()}}) {
    const CommandOutput r = run_maxinfo_env("PATH=/nonexistent", c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr("Read-only file system")) << c.args;
    EXPECT_THAT(r.output, HasSubstr("cannot write to the sweep folder: cannot create " + c.names))
        << c.args;
    EXPECT_THAT(r.output, Not(HasSubstr("filesystem error"))) << c.args;
    EXPECT_THAT(r.output, Not(HasSubstr("cannot start"))) << c.args;
  }
  ::umount(mnt.c_str());
}

// The disk fills while a cell runs (after it started, before its first CSV): the reason still
// reaches state/ID.failed, the cell's log, status and sweep run's own message.
TEST(CliSweepHostile, AFullDiskKeepsTheCellsReason) {
  TempDir dir("sweep-h-full");
  const fs::path mnt = dir.path() / "full";
  fs::create_directories(mnt);
  ASSERT_EQ(::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=2m"), 0) << "needs root";
  std::ofstream(dir.path() / "s.yaml")
      << "command: bandit\nbase: {horizon: 4000, replicates: 4, policies: [eps-maxinfo, gp-ucb], "
         "arms: {count: 200}}\nvary: {problem.noise_sd: [0.1]}\n";
  const fs::path sw = mnt / "sw";
  ASSERT_EQ(
      run_maxinfo("sweep plan --quiet " + dir.str("s.yaml") + " --out " + sw.string()).exit_code,
      0);
  const std::string start = "(" + std::string(MAXINFO_BINARY) + " sweep run --quiet " +
                            sw.string() + " > " + dir.str("run.out") + " 2>&1; echo $? > " +
                            dir.str("rc") + ") &";
  ASSERT_EQ(std::system(start.c_str()), 0);
  const fs::path config = sw / "cells" / "000" / "config.yaml";
  for (int i = 0; i < 1000 && !fs::exists(config); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_TRUE(fs::exists(config));
  {
    std::ofstream fill(mnt / "filler", std::ios::binary);
    const std::string block(4096, 'x');
    while (fill.write(block.data(), block.size()) && fill.flush()) {
    }
  }
  for (int i = 0; i < 3000 && !fs::exists(dir.path() / "rc"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(fs::exists(dir.path() / "rc"));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(read_file(dir.path() / "rc"), "1\n") << read_file(dir.path() / "run.out");
  EXPECT_FALSE(fs::exists(sw / "cells" / "000" / "sweep_result.json"));
  EXPECT_THAT(read_file(sw / "state" / "0.failed"), HasSubstr("No space left on device"))
      << read_file(sw / "state" / "0.failed");
  EXPECT_THAT(read_file(sw / "logs" / "cell-0.log"), HasSubstr("No space left on device"));
  EXPECT_THAT(read_file(dir.path() / "run.out"), HasSubstr("\n  cell 0: cannot write"))
      << read_file(dir.path() / "run.out");
  const CommandOutput st = run_maxinfo("sweep status " + sw.string());
  EXPECT_THAT(st.output, HasSubstr("No space left on device")) << st.output;
  ::umount(mnt.c_str());
}

TEST(CliSweepHostile, SmallMessagesSayWhatIsWrong) {
  TempDir dir("sweep-h-small");
  // a sweep.yaml without cells is damaged: no id range of [0, 2^64 - 1], no --array=
  const fs::path sw = plan_tiny(dir);
  const std::string text = read_file(sw / "sweep.yaml");
  std::ofstream(sw / "sweep.yaml", std::ios::trunc)
      << text.substr(0, text.find("\ncells:")) << "\ncells: []\n";
  const CommandOutput cell = run_maxinfo("sweep cell " + sw.string() + " 0");
  EXPECT_EQ(cell.exit_code, 2) << cell.output;
  EXPECT_THAT(cell.output, HasSubstr("damaged sweep.yaml: it lists 0 cells"));
  EXPECT_THAT(cell.output, Not(HasSubstr("18446744073709551615")));
  const CommandOutput dry =
      run_maxinfo_env("PATH=/nonexistent", "sweep submit --dry-run " + sw.string());
  EXPECT_EQ(dry.exit_code, 2) << dry.output;
  EXPECT_THAT(dry.output, Not(HasSubstr("--array= ")));
  // a sweep whose cells are all done: the dry run says there is nothing to submit
  std::ofstream(sw / "sweep.yaml", std::ios::trunc) << text;
  ASSERT_EQ(run_maxinfo("sweep run --quiet " + sw.string()).exit_code, 0);
  const CommandOutput done =
      run_maxinfo_env("PATH=/nonexistent", "sweep submit --dry-run " + sw.string());
  EXPECT_EQ(done.exit_code, 0) << done.output;
  EXPECT_THAT(done.output, HasSubstr("nothing to submit"));
  EXPECT_THAT(done.output, Not(HasSubstr("--array= ")));
  // a cell folder a sweep.yaml points elsewhere is refused before anything is cleared
  std::ofstream(sw / "sweep.yaml", std::ios::trunc)
      << std::regex_replace(text, std::regex("folder: cells/001"), "folder: ../..");
  EXPECT_EQ(run_maxinfo("sweep cell " + sw.string() + " 1").exit_code, 2);
  EXPECT_TRUE(fs::exists(dir.path() / "base.yaml"));
  // a 20-digit time limit, and one past a year
  for (const char* t : {"99999999999999999999", "366-00:00:00", "527041"}) {
    const CommandOutput r = plan_text(dir, "time",
                                      std::string("command: bandit\nvary: {horizon: [10]}\n"
                                                  "resources: {time: '") +
                                          t + "'}\n");
    EXPECT_EQ(r.exit_code, 2) << t << ": " << r.output;
    EXPECT_THAT(r.output,
                HasSubstr(std::string("resources.time' = '") + t + "': expected a Slurm time"))
        << t;
    EXPECT_THAT(r.output, HasSubstr("at most 365 days")) << t;
  }
  EXPECT_EQ(plan_text(dir, "year",
                      "command: bandit\nvary: {horizon: [10]}\nresources: {time: '365-00:00:00'}\n")
                .exit_code,
            0);
  const CommandOutput submit =
      run_maxinfo_env("PATH=/nonexistent",
                      "sweep submit --dry-run " + sw.string() + " --time 99999999999999999999");
  EXPECT_EQ(submit.exit_code, 2) << submit.output;
  EXPECT_THAT(submit.output, HasSubstr("--time = '99999999999999999999'"));
  // command given, but not as a name
  const CommandOutput list = plan_text(dir, "list", "command: [bandit]\nvary: {horizon: [10]}\n");
  EXPECT_EQ(list.exit_code, 2) << list.output;
  EXPECT_THAT(list.output, HasSubstr("key 'command' = [bandit]: expected one of bandit, tabular "
                                     "run, deep train, got a list"));
  EXPECT_THAT(list.output, Not(HasSubstr("missing")));
}

#if MAXINFO_TEST_DEEP_BINARY
// A deep cell resumes only the run its plan asked for: a config.yaml edited (seed 5) or emptied
// (which would train the all-defaults run) is not this cell's, so the cell starts again with the
// plan's config; an untouched one resumes.
TEST(CliSweepHostile, ADeepCellWhoseConfigIsNotThePlansStartsAgain) {
  TempDir dir("sweep-h-deep");
  std::ofstream(dir.path() / "s.yaml")
      << "command: deep train\nbase: {env: {name: pendulum}, steps: 60, batch_size: 16, "
         "agent: {hidden: [8], ensemble: {hidden: [8]}}, eval: {every: 60, episodes: 1}}\n"
         "vary: {agent.name: [sac]}\nseeds: [0]\n";
  const fs::path sw = dir.path() / "sw";
  ASSERT_EQ(
      run_maxinfo("sweep plan --quiet " + dir.str("s.yaml") + " --out " + sw.string()).exit_code,
      0);
  const fs::path cell = sw / "cells" / "000";
  const CommandOutput first = run_maxinfo("sweep cell --quiet " + sw.string() + " 0");
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const std::string planned = read_file(cell / "config.yaml");
  ASSERT_THAT(planned, HasSubstr("\nseed: 0\n"));
  // untouched: resumes (every seed complete), no restart
  fs::remove(cell / "sweep_result.json");
  const CommandOutput resumed = run_maxinfo("sweep cell " + sw.string() + " 0");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_THAT(resumed.output, HasSubstr("resuming"));
  EXPECT_THAT(resumed.output, Not(HasSubstr("not the plan's")));
  // edited beside its checkpoint: refused, nothing touched (the training is not discarded)
  fs::remove(cell / "sweep_result.json");
  const std::string seed5 = std::regex_replace(planned, std::regex("\nseed: 0\n"), "\nseed: 5\n");
  std::ofstream(cell / "config.yaml", std::ios::trunc) << seed5;
  // (a 60-step run ends mid-episode, before its first checkpoint: one stands in for training)
  std::ofstream(cell / "checkpoint.pt") << "training";
  const CommandOutput kept = run_maxinfo("sweep cell " + sw.string() + " 0");
  EXPECT_EQ(kept.exit_code, 2) << kept.output;
  EXPECT_THAT(kept.output, HasSubstr("holds training of that config"));
  EXPECT_THAT(kept.output, HasSubstr("key 'seed' = 5 there, 0 in the plan"));
  EXPECT_TRUE(fs::exists(cell / "checkpoint.pt"));
  EXPECT_EQ(read_file(cell / "config.yaml"), seed5);
  for (const std::string& edited :
       {std::regex_replace(planned, std::regex("\nseed: 0\n"), "\nseed: 5\n"), std::string()}) {
    fs::remove(cell / "sweep_result.json");
    fs::remove(cell / "checkpoint.pt");
    std::ofstream(cell / "config.yaml", std::ios::trunc) << edited;
    const CommandOutput again = run_maxinfo("sweep cell " + sw.string() + " 0");
    ASSERT_EQ(again.exit_code, 0) << again.output;
    EXPECT_THAT(again.output, HasSubstr("its config.yaml is not the plan's"));
    EXPECT_THAT(again.output, HasSubstr(edited.empty() ? "key '"
                                                       : "key 'seed' = 5 there, 0 in "
                                                         "the plan"));
    EXPECT_THAT(again.output, Not(HasSubstr("resuming")));
    EXPECT_EQ(read_file(cell / "config.yaml"), planned);
    EXPECT_EQ(meta_of(cell)["seeds"]["master"], 0);
  }
}
#endif

}  // namespace
}  // namespace maxinfo::testing
