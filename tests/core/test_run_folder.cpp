#include "maxinfo/core/run_folder.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "maxinfo/core/error.hpp"

namespace {

namespace fs = std::filesystem;
using maxinfo::core::AtomicFile;
using maxinfo::core::RunFolder;

class RunFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("maxinfo_test_run_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  static std::string read(const fs::path& p) {
    std::ifstream in(p);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  fs::path dir_;
};

TEST_F(RunFolderTest, CreatesAndRefusesNonEmptyWithoutForce) {
  const RunFolder f = RunFolder::create(dir_ / "nested", false);
  EXPECT_TRUE(fs::is_directory(dir_ / "nested"));
  EXPECT_EQ(f.path(), dir_ / "nested");
  RunFolder::create(dir_ / "nested", false);  // empty: accepted
  f.write_text("a.txt", "x");
  try {
    RunFolder::create(dir_ / "nested", false);
    FAIL() << "non-empty folder accepted";
  } catch (const maxinfo::UsageError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("is not empty; pass --force to overwrite"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr((dir_ / "nested").string()));
  }
  EXPECT_TRUE(fs::exists(dir_ / "nested" / "a.txt"));
}

TEST_F(RunFolderTest, ForceRefusesAFolderThatIsNotARunFolder) {
  fs::create_directories(dir_ / "sub");
  std::ofstream(dir_ / "old.csv") << "1";
  std::ofstream(dir_ / "sub" / "x") << "1";
  try {
    RunFolder::create(dir_, true);
    FAIL() << "a folder without meta.json was accepted for --force";
  } catch (const maxinfo::UsageError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("is not a maxinfo run folder"));
  }
  EXPECT_TRUE(fs::exists(dir_ / "old.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "sub" / "x"));
}

TEST_F(RunFolderTest, ForceStagesTheNewRunAndCommitReplacesOnlyTheOldRunsFiles) {
  {
    RunFolder old = RunFolder::create(dir_, false);
    old.write_text("steps.csv", "old\n");
    old.write_text("only_old.csv", "old\n");
    old.write_meta({{"command", "bandit"}, {"complete", true}});
  }
  std::ofstream(dir_ / "notes.txt") << "mine";  // not a file of the run
  RunFolder f = RunFolder::create(dir_, true);
  ASSERT_TRUE(f.staged());
  EXPECT_NE(f.path(), dir_);
  EXPECT_EQ(f.target(), dir_);
  f.write_text("steps.csv", "new\n");
  f.write_meta({{"command", "bandit"}, {"complete", true}});
  // Until commit, the old results are as they were.
  EXPECT_EQ(read(dir_ / "steps.csv"), "old\n");
  const fs::path stage = f.path();
  f.commit();
  EXPECT_EQ(f.path(), dir_);
  EXPECT_FALSE(f.staged());
  EXPECT_FALSE(fs::exists(stage));
  EXPECT_EQ(read(dir_ / "steps.csv"), "new\n");
  EXPECT_FALSE(fs::exists(dir_ / "only_old.csv"));  // the old run's, not the new run's
  EXPECT_EQ(read(dir_ / "notes.txt"), "mine");
  EXPECT_THAT(read(dir_ / "meta.json"), ::testing::HasSubstr("\"complete\": true"));
  EXPECT_TRUE(maxinfo::core::is_run_folder(dir_));
  EXPECT_EQ(maxinfo::core::run_folder_files(dir_), std::vector<std::string>{"steps.csv"});
}

TEST_F(RunFolderTest, WriteTextIsAtomicAndLeavesNoTmp) {
  const RunFolder f = RunFolder::create(dir_, false);
  f.write_text("config.yaml", "seed: 1\n");
  f.write_text("config.yaml", "seed: 2\n");
  f.write_text("plots/a.svg", "<svg/>");
  EXPECT_EQ(read(dir_ / "config.yaml"), "seed: 2\n");
  EXPECT_EQ(read(dir_ / "plots" / "a.svg"), "<svg/>");
  for (const auto& e : fs::recursive_directory_iterator(dir_)) {
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  }
  EXPECT_THROW(f.write_text("../escape", "x"), maxinfo::Error);
}

TEST_F(RunFolderTest, AtomicFileWithoutCommitLeavesNothing) {
  fs::create_directories(dir_);
  {
    AtomicFile file(dir_ / "steps.csv");
    file.stream() << "a,b\n1,2\n";
    EXPECT_TRUE(fs::exists(dir_ / "steps.csv.tmp"));
    EXPECT_FALSE(fs::exists(dir_ / "steps.csv"));
  }
  EXPECT_TRUE(fs::is_empty(dir_));
  {
    AtomicFile file(dir_ / "steps.csv");
    file.stream() << "a,b\n";
    file.commit();
  }
  EXPECT_EQ(read(dir_ / "steps.csv"), "a,b\n");
  EXPECT_FALSE(fs::exists(dir_ / "steps.csv.tmp"));
}

TEST_F(RunFolderTest, OpenExistingRequiresTheFolder) {
  EXPECT_THROW(RunFolder::open_existing(dir_ / "missing"), maxinfo::UsageError);
  fs::create_directories(dir_);
  EXPECT_EQ(RunFolder::open_existing(dir_).path(), dir_);
}

TEST_F(RunFolderTest, MetaJsonHasTheFields) {
  RunFolder f = RunFolder::create(dir_, false);
  f.set_command_line({"maxinfo", "bandit", "--out", dir_.string()});
  f.write_meta({{"seeds", {{"master", 42}}}, {"threads", 3}, {"experiment", "bandit"}});
  const auto meta = nlohmann::json::parse(read(dir_ / "meta.json"));
  for (const char* key : {"version", "git_commit", "command_line", "start_time", "end_time",
                          "wall_time_s", "threads", "seeds", "host"}) {
    EXPECT_TRUE(meta.contains(key)) << key;
  }
  EXPECT_EQ(meta["version"], maxinfo::core::version());
  EXPECT_EQ(meta["seeds"]["master"], 42);
  EXPECT_EQ(meta["threads"], 3);
  EXPECT_EQ(meta["experiment"], "bandit");
  EXPECT_EQ(meta["command_line"][1], "bandit");
  EXPECT_GE(meta["wall_time_s"].get<double>(), 0.0);
  const std::string start = meta["start_time"];
  EXPECT_EQ(start.size(), 20u);  // 2024-05-01T12:34:56Z
  EXPECT_EQ(start.back(), 'Z');
  EXPECT_EQ(start[10], 'T');
  EXPECT_LE(start, meta["end_time"].get<std::string>());
}

}  // namespace

namespace {

// A symlink to nothing as the folder is named as such (not "File exists"), and nothing is made.
TEST_F(RunFolderTest, ADanglingSymlinkIsRefusedSayingWhatItIs) {
  fs::create_directories(dir_);
  fs::create_symlink(dir_ / "missing", dir_ / "link");
  try {
    RunFolder::create(dir_ / "link", false);
    FAIL() << "a dangling symlink was accepted";
  } catch (const maxinfo::UsageError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("output path '" + (dir_ / "link").string() +
                                               "' is a symlink to '" + (dir_ / "missing").string() +
                                               "', which does not exist"));
  }
  EXPECT_FALSE(fs::exists(dir_ / "missing"));
  // A symlink to a folder is that folder.
  fs::create_directories(dir_ / "real");
  fs::create_symlink(dir_ / "real", dir_ / "good");
  EXPECT_TRUE(RunFolder::create(dir_ / "good", false).created() == false);
}

// Whether the run made its folder: a fresh one and a staging folder yes, an empty folder that
// was there before no (unless the caller claimed it just now).
TEST_F(RunFolderTest, CreatedSaysWhetherTheRunMadeItsFolder) {
  EXPECT_TRUE(RunFolder::create(dir_ / "fresh", false).created());
  EXPECT_FALSE(RunFolder::create(dir_ / "fresh", false).created());
  EXPECT_TRUE(RunFolder::create(dir_ / "fresh", false, true).created());
  {
    RunFolder old = RunFolder::create(dir_ / "fresh", false);
    old.write_meta({{"command", "test"}});
  }
  const RunFolder staged = RunFolder::create(dir_ / "fresh", true);
  EXPECT_TRUE(staged.staged());
  EXPECT_TRUE(staged.created());
  fs::remove_all(staged.path());
}

}  // namespace
