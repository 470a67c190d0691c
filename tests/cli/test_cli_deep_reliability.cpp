// The deep promises of docs/reliability.md end to end: multi-seed resume after a kill, checked
// checkpoints (checksum, config, logs), a full disk, a run marked complete only after its plots,
// and stop signals at random moments of training.
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>
#include <vector>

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

TEST_F(ResumeChecks, AnEmptiedChecksumFileIsReportedAsSuchNotAsACorruptedCheckpoint) {
  const fs::path run = copy("empty-sums");
  std::ofstream(run / "checkpoint.pt.fnv1a64", std::ios::trunc).close();
  const CommandOutput r = run_maxinfo("deep train --resume " + run.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("cannot be verified: its checksum file"));
  EXPECT_THAT(r.output, HasSubstr("is empty or holds no 'fnv1a64 HEX BYTES' line"));
  EXPECT_THAT(r.output, ::testing::Not(HasSubstr("is corrupted")));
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
  EXPECT_THAT(train, HasSubstr("\n100,100,1,,"));  // pendulum episodes are 200 steps long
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

// Starts maxinfo-deep ARGS (split on spaces) with its output to log; returns its pid.
pid_t spawn_deep(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd >= 0) {
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
  }
  std::vector<char*> argv{const_cast<char*>(MAXINFO_DEEP_BINARY)};
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  ::execv(MAXINFO_DEEP_BINARY, argv.data());
  ::_exit(127);
}

std::vector<std::string> split_words(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

// One try of the random-signal test: train, signal after delay_ms, then resume if stopped; the
// run must then equal the uninterrupted one. Returns "" or what went wrong; *stopped says
// whether the signal stopped the run (rather than arriving after its end).
std::string signal_try(const std::string& args, const fs::path& whole, const fs::path& run, int sig,
                       double delay_ms, bool* stopped) {
  const fs::path log = run.string() + ".log";
  const pid_t pid = spawn_deep(split_words(args + "--out " + run.string()), log);
  if (pid <= 0) return "cannot start maxinfo-deep";
  // The handlers hold a graceful stop once train.csv exists (train() takes it first).
  if (!wait_for([&] { return fs::exists(run / "train.csv"); })) return "no train.csv";
  std::this_thread::sleep_for(
      std::chrono::microseconds(static_cast<std::int64_t>(1000 * delay_ms)));
  ::kill(pid, sig);
  int status = 0;
  if (::waitpid(pid, &status, 0) != pid) return "waitpid failed";
  const std::string out = read_file(log);
  // After training and plotting (the last meta.json) the signal ends the process as it would
  // any program: allowed. A crash (SIGABRT, SIGSEGV, exit 134) is not.
  const bool by_our_signal = WIFSIGNALED(status) && WTERMSIG(status) == sig;
  if (!WIFEXITED(status) && !by_our_signal)
    return "ended by signal " + std::to_string(WTERMSIG(status)) + "\n" + out;
  const int rc = by_our_signal ? 128 + sig : WEXITSTATUS(status);
  if (rc != 0 && rc != 128 + sig) return "exit " + std::to_string(rc) + "\n" + out;
  *stopped = rc != 0;
  if (*stopped) {
    if (!fs::exists(run / "checkpoint.pt")) return "no checkpoint\n" + out;
    const CommandOutput r = run_maxinfo("deep train --resume " + run.string());
    if (r.exit_code != 0) return "resume failed\n" + out + r.output;
  }
  for (const char* file : {"eval.csv", "episodes.csv", "states.csv"})
    if (read_file(whole / file) != read_file(run / file))
      return std::string(file) + " differs from the uninterrupted run's\n" + out;
  if (!meta_of(run).value("complete", false)) return "meta.json is not complete\n" + out;
  fs::remove_all(run);
  return "";
}

// A stop signal at a random moment of a MaxInfoSAC run (during updates, evaluation, a checkpoint
// or the plots) ends it with 128 + the signal after a checkpoint, or lets it finish; never a
// crash. The checkpoint is valid and --resume reaches the uninterrupted result byte for byte.
// (DeepNetsSignals.AStopSignalDuringProductsChangesNoNumberAndNoHeap is the product-level test
// that crashed on the first try before the handler had its own stack; here a signal rarely lands
// inside a large product, so this test is about the whole run.) It runs on
// whichever product path the environment selects (the ci tests: oneDNN; the torch products
// phase: MAXINFO_SGEMM=torch). MAXINFO_SIGNAL_TRIES sets the number of tries (50), two at a time.
TEST(CliDeepReliability, StopSignalsAtRandomMomentsCheckpointCleanlyAndResumeIdentically) {
  TempDir dir("deep-signals");
  const std::string args =
      "deep train --quiet --threads 1 --env pendulum --steps 400 --set batch_size=32 "
      "--set agent.hidden=[128,128] --set agent.ensemble.hidden=[32,32] "
      "--set agent.ensemble.members=3 --set eval.every=200 --set eval.episodes=1 "
      "--set checkpoint_every=100000 --set log_every=100 ";
  const auto start = std::chrono::steady_clock::now();
  const CommandOutput whole = run_maxinfo(args + "--out " + dir.str("whole"));
  ASSERT_EQ(whole.exit_code, 0) << whole.output;
  const double run_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  int tries = 50;
  if (const char* env = std::getenv("MAXINFO_SIGNAL_TRIES")) tries = std::atoi(env);
  // Delays from the first line of train.csv to past the run's end, so that every phase
  // (updates, evaluation, the checkpoint, the plots, the exit) is hit.
  std::mt19937_64 rng(20261221);
  std::uniform_real_distribution<double> delay_ms(0.0, 1.1 * run_ms);
  const int signals[] = {SIGTERM, SIGUSR1, SIGINT};
  int stopped_count = 0;
  for (int i = 0; i < tries; i += 2) {
    std::string err[2];
    bool stopped[2] = {false, false};
    std::vector<std::thread> pair;
    for (int j = 0; j < 2 && i + j < tries; ++j) {
      const double d = delay_ms(rng);
      pair.emplace_back([&, j, d] {
        const int n = i + j;
        err[j] = signal_try(args, dir.path() / "whole", dir.path() / ("try" + std::to_string(n)),
                            signals[n % 3], d, &stopped[j]);
      });
    }
    for (std::thread& t : pair) t.join();
    for (int j = 0; j < 2 && i + j < tries; ++j) {
      ASSERT_EQ(err[j], "") << "try " << i + j << " (signal " << signals[(i + j) % 3] << ")";
      stopped_count += stopped[j];
    }
  }
  // Most delays land inside the run (about two thirds here), so many tries must have been
  // stopped by their signal; a quarter leaves room for a reference run slowed by load.
  std::cout << stopped_count << " of " << tries << " tries were stopped by their signal\n";
  EXPECT_GE(stopped_count, tries / 4);
}

// Checks before any folder exists, each naming the key that is wrong.
TEST(CliDeepReliability, BadSizesSeedsAndModelPathsAreRefusedNamingTheKey) {
  TempDir dir("deep-refusals");
  const CommandOutput wide =
      run_maxinfo(kSmall + "--steps 400 --set 'agent.hidden=[100000000]' --out " + dir.str("a"));
  EXPECT_EQ(wide.exit_code, 2) << wide.output;
  EXPECT_THAT(wide.output, HasSubstr("agent.hidden has a layer of 100000000 units"));
  EXPECT_THAT(wide.output, ::testing::Not(HasSubstr("error: batch_size")));
  const CommandOutput batch =
      run_maxinfo(kSmall + "--steps 400 --set batch_size=2000000000 --out " + dir.str("b"));
  EXPECT_EQ(batch.exit_code, 2) << batch.output;
  EXPECT_THAT(batch.output, HasSubstr("error: batch_size = 2000000000"));
  const CommandOutput wrap = run_maxinfo(
      kSmall + "--steps 400 --seed 18446744073709551614 --set replicates=3 --out " + dir.str("c"));
  EXPECT_EQ(wrap.exit_code, 2) << wrap.output;
  EXPECT_THAT(wrap.output, HasSubstr("seed = 18446744073709551614: with replicates = 3"));
  EXPECT_THAT(wrap.output, HasSubstr("expected a seed <= 18446744073709551613"));
  const CommandOutput folder =
      run_maxinfo("deep train --quiet --env pendulum-swingup --set env.model=" + dir.str() +
                  " --steps 10 --out " + dir.str("d"));
  EXPECT_EQ(folder.exit_code, 2) << folder.output;
  EXPECT_THAT(folder.output, HasSubstr("is a folder, expected an MJCF (.xml) file"));
  for (const char* out : {"a", "b", "c", "d"}) EXPECT_FALSE(fs::exists(dir.path() / out)) << out;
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
