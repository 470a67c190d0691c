// Issue 14's deep promises end to end: multi-seed resume after a kill, checked checkpoints
// (checksum, config, logs), a full disk, and a run marked complete only after its plots.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "cli_helpers.hpp"

namespace maxinfo::testing {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

const std::string kSmall =
    "deep train --quiet --env pendulum --agent sac --set batch_size=32 "
    "--set 'agent.hidden=[32,32]' --set eval.every=200 --set eval.episodes=1 "
    "--set checkpoint_every=200 --set log_every=100 ";

// Starts `maxinfo ARGS` in the background; returns its pid.
pid_t start_background(const std::string& args, const fs::path& pid_file) {
  const std::string cmd = std::string(MAXINFO_DEEP_BINARY) + " " + args +
                          " > /dev/null 2>&1 & echo $! > " + pid_file.string();
  if (std::system(cmd.c_str()) != 0) return 0;
  return read_pid(pid_file);
}

bool wait_for(const std::function<bool()>& cond, int seconds = 120) {
  const auto start = std::chrono::steady_clock::now();
  while (!cond()) {
    if (std::chrono::steady_clock::now() - start > std::chrono::seconds(seconds)) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

TEST(CliDeepReliability, AMultiSeedRunKilledInItsSecondSeedResumesToTheUninterruptedResult) {
  TempDir dir("deep-multiseed");
  const std::string args = kSmall + "--steps 1000 --set replicates=2 --seed 3 ";
  ASSERT_EQ(run_maxinfo(args + "--out " + dir.str("whole")).exit_code, 0);
  // The top config.yaml is the base config, not the last seed's copy.
  EXPECT_THAT(read_file(dir.path() / "whole" / "config.yaml"), HasSubstr("replicates: 2"));
  EXPECT_THAT(read_file(dir.path() / "whole" / "config.yaml"), HasSubstr("seed: 3"));

  const fs::path killed = dir.path() / "killed";
  const pid_t pid = start_background(args + "--out " + killed.string(), dir.path() / "pid");
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(wait_for([&] { return fs::exists(killed / "seed-4" / "checkpoint.pt"); }));
  ::kill(pid, SIGKILL);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_FALSE(meta_of(killed / "seed-4").value("complete", false)) << "finished before the kill";

  const CommandOutput r = run_maxinfo("deep train --resume " + killed.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("seed 3: complete, skipped"));
  for (const char* seed : {"seed-3", "seed-4"}) {
    EXPECT_EQ(read_file(dir.path() / "whole" / seed / "eval.csv"),
              read_file(killed / seed / "eval.csv"))
        << seed;
    EXPECT_EQ(read_file(dir.path() / "whole" / seed / "train.csv").size() > 0, true);
  }
  EXPECT_TRUE(meta_of(killed).value("complete", false));
  // Resuming the finished multi-seed folder is a no-op that succeeds.
  const CommandOutput again = run_maxinfo("deep train --resume " + killed.string());
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_THAT(again.output, HasSubstr("seed 4: complete, skipped"));
}

// One finished 400-step run (checkpoints at the episode ends at steps 200 and 400). Each case
// copies it, asks for 600 steps (a longer budget is the one change resume allows), damages
// one file, and expects --resume to refuse.
class ResumeChecks : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("deep-resume-checks");
    // buffer_size below both budgets, so the buffer's capacity does not change with steps.
    const CommandOutput r =
        run_maxinfo(kSmall + "--steps 400 --set buffer_size=300 --out " + dir_->str("base"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static void TearDownTestSuite() { delete dir_; }
  // A copy of the base run whose config asks for 600 steps (so --resume trains on).
  fs::path copy(const std::string& name) {
    const fs::path to = dir_->path() / name;
    fs::remove_all(to);
    fs::copy(dir_->path() / "base", to, fs::copy_options::recursive);
    std::string cfg = read_file(to / "config.yaml");
    const auto at = cfg.find("steps: 400");
    EXPECT_NE(at, std::string::npos);
    cfg.replace(at, 10, "steps: 600");
    std::ofstream(to / "config.yaml") << cfg;
    std::ofstream(to / "meta.json") << "{\"command\": \"deep train\", \"complete\": false}\n";
    return to;
  }
  static TempDir* dir_;
};
TempDir* ResumeChecks::dir_ = nullptr;

TEST_F(ResumeChecks, AnUndamagedCopyWithALargerBudgetResumes) {
  const fs::path run = copy("ok");
  const CommandOutput r = run_maxinfo("deep train --resume " + run.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(meta_of(run).value("steps", 0), 600);
}

TEST_F(ResumeChecks, ACorruptedCheckpointIsRefusedNamingTheFile) {
  const fs::path run = copy("corrupt");
  std::fstream f(run / "checkpoint.pt", std::ios::in | std::ios::out | std::ios::binary);
  const auto size = fs::file_size(run / "checkpoint.pt");
  f.seekp(static_cast<std::streamoff>(size / 2));
  f.put('\x5a');
  f.put('\xa5');
  f.close();
  const CommandOutput r = run_maxinfo("deep train --resume " + run.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("is corrupted"));
  EXPECT_THAT(r.output, HasSubstr((run / "checkpoint.pt").string()));
}

TEST_F(ResumeChecks, ATruncatedCheckpointIsRefusedNamingTheFile) {
  const fs::path run = copy("truncated");
  fs::resize_file(run / "checkpoint.pt", fs::file_size(run / "checkpoint.pt") / 3);
  const CommandOutput r = run_maxinfo("deep train --resume " + run.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr((run / "checkpoint.pt").string()));
}

TEST_F(ResumeChecks, ADeletedTrainLogIsRefused) {
  const fs::path run = copy("no-train");
  fs::remove(run / "train.csv");
  const CommandOutput r = run_maxinfo("deep train --resume " + run.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("train.csv is missing"));
}

TEST_F(ResumeChecks, EvalRowsCutOutAreRefused) {
  const fs::path run = copy("cut-eval");
  const std::string text = read_file(run / "eval.csv");
  const auto second_line = text.find('\n') + 1;
  std::ofstream(run / "eval.csv") << text.substr(0, second_line)
                                  << text.substr(text.find('\n', second_line) + 1);
  const CommandOutput r = run_maxinfo("deep train --resume " + run.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("eval.csv holds"));
  EXPECT_THAT(r.output, HasSubstr("the checkpoint counted"));
}

TEST_F(ResumeChecks, AnEditedSeedOrEnvironmentIsRefusedNamingTheKey) {
  for (const auto& [name, from, to, key] :
       {std::tuple<std::string, std::string, std::string, std::string>{"seed", "seed: 0", "seed: 7",
                                                                       "seed"},
        {"env", "name: pendulum\n", "name: pendulum-swingup\n", "env.name"},
        {"hidden", "hidden: [32, 32]", "hidden: [64, 64]", "agent.hidden"}}) {
    const fs::path run = copy("edited-" + name);
    std::string cfg = read_file(run / "config.yaml");
    const auto at = cfg.find(from);
    ASSERT_NE(at, std::string::npos) << name << "\n" << cfg;
    cfg.replace(at, from.size(), to);
    std::ofstream(run / "config.yaml") << cfg;
    const CommandOutput r = run_maxinfo("deep train --resume " + run.string());
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr("differs from the checkpoint's config")) << name;
    EXPECT_THAT(r.output, HasSubstr(key + ": checkpoint")) << name;
  }
}

TEST(CliDeepReliability, TrainCsvLeavesEpisodeReturnEmptyBeforeTheFirstEpisodeEnds) {
  TempDir dir("deep-empty-return");
  ASSERT_EQ(run_maxinfo(kSmall + "--steps 400 --out " + dir.str("a")).exit_code, 0);
  const std::string train = read_file(dir.path() / "a" / "train.csv");
  EXPECT_THAT(train, ::testing::Not(HasSubstr("nan")));
  EXPECT_THAT(train, HasSubstr("\n100,1,,"));  // pendulum episodes are 200 steps long
}

TEST(CliDeepReliability, AFullDiskStopsWithANoSpaceErrorAndKeepsTheLastCheckpoint) {
  TempDir dir("deep-full-disk");
  const fs::path mnt = dir.path() / "small";
  fs::create_directories(mnt);
  // 1 MiB: room for the first checkpoint of a tiny run, not for a second beside it.
  ASSERT_EQ(::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=1m"), 0)
      << "tmpfs mount failed (the deep tests run as root)";
  const CommandOutput r = run_maxinfo(kSmall +
                                      "--steps 5000 --set checkpoint_every=100 --set "
                                      "'agent.hidden=[96,96]' --set log_every=1 --out " +
                                      (mnt / "run").string());
  const std::string listing = [&] {
    std::string s;
    for (const auto& e : fs::directory_iterator(mnt / "run"))
      s += e.path().filename().string() + " ";
    return s;
  }();
  ::umount(mnt.c_str());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("No space left on device"));
  EXPECT_THAT(r.output, ::testing::Not(HasSubstr("c10::Error")));
  EXPECT_THAT(listing, HasSubstr("checkpoint.pt "));
  EXPECT_THAT(listing, ::testing::Not(HasSubstr(".tmp")));
}

TEST(CliDeepReliability, ARunKilledWhilePlottingIsNotCompleteAndResumeDrawsItsPlots) {
  TempDir dir("deep-plot-kill");
  // A gnuplot that never finishes: the run is killed while it "draws".
  const fs::path bin = dir.path() / "bin";
  fs::create_directories(bin);
  std::ofstream(bin / "gnuplot") << "#!/bin/sh\nsleep 600\n";
  fs::permissions(bin / "gnuplot", fs::perms::owner_all);
  const fs::path run = dir.path() / "run";
  const std::string env = "PATH=" + bin.string() + ":$PATH";
  const std::string cmd = env + " " + std::string(MAXINFO_DEEP_BINARY) + " " + kSmall +
                          "--steps 400 --out " + run.string() + " > /dev/null 2>&1 & echo $! > " +
                          (dir.path() / "pid").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  ASSERT_TRUE(wait_for([&] { return fs::exists(run / "learning_curve.gp"); }));
  ::kill(read_pid(dir.path() / "pid"), SIGKILL);
  std::system("pkill -f 'sleep 600' > /dev/null 2>&1");
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_TRUE(meta_of(run).value("training_complete", false));
  EXPECT_FALSE(meta_of(run).value("complete", true));
  const CommandOutput r = run_maxinfo("deep train --resume " + run.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(run / "coverage.png"));
  EXPECT_TRUE(meta_of(run).value("complete", false));
}

TEST(CliDeepReliability, SigtermOrSigusr1CheckpointsAtTheNextEpisodeEndAndResumesIdentically) {
  TempDir dir("deep-sigterm");
  const std::string args = kSmall + "--steps 1000 --set checkpoint_every=100000 ";
  ASSERT_EQ(run_maxinfo(args + "--out " + dir.str("whole")).exit_code, 0);
  for (const auto& [name, sig] :
       {std::pair<std::string, int>{"term", SIGTERM}, {"usr1", SIGUSR1}}) {
    const fs::path run = dir.path() / name;
    const fs::path pid_file = dir.path() / (name + ".pid"), rc_file = dir.path() / (name + ".rc");
    const std::string inner = std::string(MAXINFO_DEEP_BINARY) + " " + args + "--out " +
                              run.string() + " > " + (dir.path() / (name + ".log")).string() +
                              " 2>&1 & echo $! > " + pid_file.string() + "; wait $!; echo $? > " +
                              rc_file.string();
    std::ofstream(dir.path() / (name + ".sh")) << inner << "\n";
    ASSERT_EQ(std::system(("sh " + (dir.path() / (name + ".sh")).string() + " &").c_str()), 0);
    // No checkpoint is due before the end (checkpoint_every is huge): only the signal makes one.
    ASSERT_TRUE(
        wait_for([&] { return read_file(run / "train.csv").find("\n300,") != std::string::npos; }));
    const pid_t pid = read_pid(pid_file);
    ASSERT_GT(pid, 0);
    ::kill(pid, sig);
    ASSERT_TRUE(wait_for([&] { return !read_file(rc_file).empty(); }));
    EXPECT_EQ(std::stoi(read_file(rc_file)), 128 + sig) << name;
    EXPECT_THAT(read_file(dir.path() / (name + ".log")), HasSubstr("after writing its checkpoint"));
    ASSERT_TRUE(fs::exists(run / "checkpoint.pt")) << name;
    const CommandOutput r = run_maxinfo("deep train --resume " + run.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(read_file(dir.path() / "whole" / "eval.csv"), read_file(run / "eval.csv")) << name;
    EXPECT_EQ(read_file(dir.path() / "whole" / "episodes.csv"), read_file(run / "episodes.csv"))
        << name;
  }
}

TEST(CliDeepReliability, ARunOnAReadOnlyFilesystemExitsTwoNamingIt) {
  TempDir dir("deep-ro");
  const fs::path mnt = dir.path() / "ro";
  fs::create_directories(mnt);
  ASSERT_EQ(::mount("tmpfs", mnt.c_str(), "tmpfs", MS_RDONLY, "size=1m"), 0) << "needs root";
  const CommandOutput r = run_maxinfo(kSmall + "--steps 400 --out " + (mnt / "run").string());
  ::umount(mnt.c_str());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("Read-only file system"));
}

}  // namespace
}  // namespace maxinfo::testing
