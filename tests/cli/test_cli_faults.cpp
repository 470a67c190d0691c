// Fault injection for every writer: each command on a full tmpfs, on a read-only
// filesystem, and under SIGINT, SIGTERM and SIGKILL at several moments. The promise each time:
// a clear error and exit code, no truncated file under a final name, no temporary left by a
// signal that can be caught, and a rerun with --force that completes (and clears what a
// SIGKILL left).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "cli_helpers.hpp"

namespace maxinfo::testing {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

struct Writer {
  std::string name;
  std::string args;  // the command; --out DIR is appended
};

// Each command at a size that runs for about a second, so the kills land mid-run.
std::vector<Writer> writers(const fs::path& scratch) {
  std::ofstream(scratch / "base.yaml")
      << "experiment: bandit\nhorizon: 300\nreplicates: 4\npolicies: [eps-greedy]\n"
         "problem: {name: gaussian-arms, means: [0.1, 0.5, 0.9]}\n";
  return {
      {"bandit",
       "bandit --quiet --problem gaussian-arms --set 'problem.means=[0.1, 0.5, 0.9]' "
       "--policies ucb1,greedy,ts -T 3000 -R 20 --threads 1"},
      {"gp", "gp --quiet --set synthetic.n=300 --threads 1"},
      {"tabular-check", "tabular check --quiet --env riverswim --set gamma=0.99"},
      {"tabular-run", "tabular run --quiet --env deepsea --set env.size=8 --set episodes=300"},
      {"compare", "compare --quiet --base " + (scratch / "base.yaml").string() +
                      " --vary policy.eps-greedy.epsilon=0.1,0.2 --threads 1"},
  };
}

// Every CSV and JSON under dir is complete: it ends with a line break (CSV rows are written
// whole and renamed into place) and none is left under a temporary name.
void expect_no_truncated_file(const fs::path& dir, const std::string& what, bool allow_tmp) {
  if (!fs::exists(dir)) return;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string ext = e.path().extension().string();
    if (ext == ".tmp") {
      EXPECT_TRUE(allow_tmp) << what << ": a temporary was left: " << e.path();
      continue;
    }
    if (ext == ".csv" || ext == ".json") {
      const std::string text = read_file(e.path());
      EXPECT_TRUE(!text.empty() && text.back() == '\n') << what << ": truncated " << e.path();
    }
  }
}

TEST(CliFaults, EveryWriterOnAFullDiskGivesANoSpaceErrorAndLeavesNoTruncatedFile) {
  TempDir dir("faults-full");
  const fs::path mnt = dir.path() / "full";
  fs::create_directories(mnt);
  ASSERT_EQ(::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=48k"), 0) << "needs root";
  for (const Writer& w : writers(dir.path())) {
    const fs::path out = mnt / w.name;
    const CommandOutput r = run_maxinfo(w.args + " --out " + out.string());
    EXPECT_EQ(r.exit_code, 1) << w.name << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr("No space left on device")) << w.name;
    EXPECT_THAT(r.output, ::testing::Not(HasSubstr("terminate"))) << w.name;
    expect_no_truncated_file(out, w.name, false);
    std::error_code ec;
    fs::remove_all(out, ec);
  }
  ::umount(mnt.c_str());
}

TEST(CliFaults, EveryWriterOnAReadOnlyFilesystemExitsTwoNamingIt) {
  TempDir dir("faults-ro");
  const fs::path mnt = dir.path() / "ro";
  fs::create_directories(mnt);
  ASSERT_EQ(::mount("tmpfs", mnt.c_str(), "tmpfs", MS_RDONLY, "size=1m"), 0) << "needs root";
  for (const Writer& w : writers(dir.path())) {
    const CommandOutput r = run_maxinfo(w.args + " --out " + (mnt / w.name).string());
    EXPECT_EQ(r.exit_code, 2) << w.name << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr("Read-only file system")) << w.name;
  }
  ::umount(mnt.c_str());
}

TEST(CliFaults, EveryWriterKilledAtSeveralMomentsLeavesCompleteFilesAndRerunsWithForce) {
  TempDir dir("faults-kill");
  for (const Writer& w : writers(dir.path())) {
    // SIGKILL early (folder and meta.json being made) and late (CSVs or plots); the catchable
    // signals late, where a temporary is open.
    for (const auto& [sig, delay_ms] : {std::pair{SIGKILL, 50}, std::pair{SIGKILL, 400},
                                        std::pair{SIGINT, 400}, std::pair{SIGTERM, 400}}) {
      const std::string what =
          w.name + " sig " + std::to_string(sig) + " at " + std::to_string(delay_ms) + " ms";
      const fs::path out = dir.path() / "out";
      std::error_code ec;
      fs::remove_all(out, ec);
      const fs::path pid_file = dir.path() / "pid";
      fs::remove(pid_file, ec);
      const std::string cmd = std::string(MAXINFO_BINARY) + " " + w.args + " --out " +
                              out.string() + " > /dev/null 2>&1 & echo $! > " + pid_file.string();
      ASSERT_EQ(std::system(cmd.c_str()), 0);
      const pid_t pid = read_pid(pid_file);
      ASSERT_GT(pid, 0);
      std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
      ::kill(pid, sig);
      for (int i = 0; i < 1000 && ::kill(pid, 0) == 0; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      // gnuplot may outlive a killed parent by a moment; its temporaries are its own.
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      expect_no_truncated_file(out, what, /*allow_tmp=*/sig == SIGKILL);
      // Whatever the kill left, the same command with --force completes.
      const CommandOutput again = run_maxinfo(w.args + " --force --out " + out.string());
      EXPECT_EQ(again.exit_code, 0) << what << ": " << again.output;
      expect_no_truncated_file(out, what + " (rerun)", false);
    }
  }
}

}  // namespace
}  // namespace maxinfo::testing
