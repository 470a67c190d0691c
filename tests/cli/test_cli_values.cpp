// The value read is the value used, and hostile input is refused before anything is built:
// integers are plain decimal, nested YAML aliases are refused before any walk, an arm count is
// checked before the arms exist, --out and --env are what they say, and CSV headers as
// spreadsheets write them read as the plain file.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <string>

#include "cli_helpers.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define MAXINFO_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MAXINFO_TEST_ASAN 1
#endif
#endif
#ifndef MAXINFO_TEST_ASAN
#define MAXINFO_TEST_ASAN 0
#endif

namespace maxinfo::testing {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

const std::string kArms =
    "bandit --quiet --problem gaussian-arms --policies greedy -T 20 -R 2 --threads 1 ";
const std::string kNote = "written in plain decimal (no leading 0, no 0x, 0o or 0b";

// `maxinfo ARGS` that may not run past `seconds` (exit 124 if it does), so a hang fails the
// test instead of stalling it.
CommandOutput run_bounded(int seconds, const std::string& args) {
  return run_shell("timeout " + std::to_string(seconds) + " " + std::string(MAXINFO_BINARY) + " " +
                   args);
}

TEST(CliValues, OctalAndHexIntegersAreRefusedNamingKeyValueAndWhatIsAllowed) {
  TempDir dir("values-octal");
  // arms.count=010 ran 10 arms (decimal) while yaml-cpp's readers took 010 as 8: now refused.
  for (const char* v : {"010", "0x10", "0o10"}) {
    const CommandOutput r = run_maxinfo(kArms + "--set arms.count=" + v + " --out " + dir.str("x"));
    EXPECT_EQ(r.exit_code, 2) << v << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr("config key 'arms.count'")) << v;
    EXPECT_THAT(r.output, HasSubstr(std::string("got '") + v + "'")) << v;
    EXPECT_THAT(r.output, HasSubstr(kNote)) << v;
  }
  const CommandOutput dim =
      run_maxinfo("bandit --quiet --set problem.dim=02 -T 5 -R 1 --out " + dir.str("x"));
  EXPECT_EQ(dim.exit_code, 2) << dim.output;
  EXPECT_THAT(dim.output, HasSubstr("config key 'problem.dim'"));
  EXPECT_THAT(dim.output, HasSubstr(kNote));
  std::ofstream(dir.path() / "c.yaml") << "arms: {count: 020}\n";
  const CommandOutput file =
      run_maxinfo(kArms + "--config " + dir.str("c.yaml") + " --out " + dir.str("x"));
  EXPECT_EQ(file.exit_code, 2) << file.output;
  EXPECT_THAT(file.output, HasSubstr("config key 'arms.count'"));
  EXPECT_THAT(file.output, HasSubstr("got '020'"));
  const CommandOutput seed = run_maxinfo(kArms + "--seed 010 --out " + dir.str("x"));
  EXPECT_EQ(seed.exit_code, 2) << seed.output;
  EXPECT_THAT(seed.output, HasSubstr("'010' is not allowed"));
  EXPECT_THAT(seed.output, HasSubstr(kNote));
  const CommandOutput episodes =
      run_maxinfo("tabular run --quiet --set episodes=010 --out " + dir.str("x"));
  EXPECT_EQ(episodes.exit_code, 2) << episodes.output;
  EXPECT_THAT(episodes.output, HasSubstr("config key 'episodes'"));
  EXPECT_THAT(episodes.output, HasSubstr(kNote));
#if MAXINFO_TEST_DEEP_BINARY
  // The reproduction: [010] trained 8 hidden units, [0x10] 16.
  for (const char* v : {"[64, 010]"}) {
    const CommandOutput deep =
        run_maxinfo("deep train --quiet --steps 10 --set 'agent.hidden=" + std::string(v) +
                    "' --out " + dir.str("x"));
    EXPECT_EQ(deep.exit_code, 2) << v << ": " << deep.output;
    EXPECT_THAT(deep.output, HasSubstr("hidden[")) << v;
    EXPECT_THAT(deep.output, HasSubstr(kNote)) << v;
  }
#endif
  EXPECT_FALSE(fs::exists(dir.path() / "x"));
  // Plain decimal is read as before.
  const CommandOutput ok = run_maxinfo(kArms + "--set arms.count=10 --out " + dir.str("ok"));
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
}

// 8^10 nodes in about 450 bytes.
std::string alias_bomb() {
  std::string text = "l0: &l0 [x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 9; ++i) {
    text += "l" + std::to_string(i) + ": &l" + std::to_string(i) + " [";
    for (int j = 0; j < 8; ++j) text += (j ? ", *l" : "*l") + std::to_string(i - 1);
    text += "]\n";
  }
  return text;
}

TEST(CliValues, NestedYamlAliasesAreRefusedBeforeAnyWalkWhereverYamlIsRead) {
  TempDir dir("values-aliases");
  const std::string bomb = alias_bomb();
  std::ofstream(dir.path() / "bomb.yaml") << bomb;
  std::ofstream(dir.path() / "mdp.yaml") << "states: 2\nactions: 1\n" << bomb;
  std::ofstream(dir.path() / "sweep.yaml") << "command: bandit\n" << bomb;
  std::string flow = "{a: &a0 [x,x,x,x,x,x,x,x]";
  for (int i = 1; i <= 8; ++i) {
    flow += ", k" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int j = 0; j < 8; ++j) flow += (j ? ",*a" : "*a") + std::to_string(i - 1);
    flow += "]";
  }
  flow += "}";
  const auto start = std::chrono::steady_clock::now();
  const std::vector<std::string> commands = {
      kArms + "--config " + dir.str("bomb.yaml") + " --out " + dir.str("x"),
      kArms + "--set 'problem.lengthscale=" + flow + "' --out " + dir.str("x"),
      "tabular solve --quiet --mdp " + dir.str("mdp.yaml") + " --out " + dir.str("x"),
      "sweep plan --quiet " + dir.str("sweep.yaml") + " --out " + dir.str("x"),
  };
  for (const std::string& c : commands) {
    const CommandOutput r = run_bounded(20, c);
    EXPECT_EQ(r.exit_code, 2) << c << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr("the alias at ")) << c;
    EXPECT_THAT(r.output, HasSubstr("more than 1048576 nodes (the limit)")) << c;
  }
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10));
  EXPECT_FALSE(fs::exists(dir.path() / "x"));
}

TEST(CliValues, AHugeArmCountIsRefusedBeforeAnyArmIsBuilt) {
  TempDir dir("values-arms");
  // Under 1 GiB of address space: 10^8 arms took 2.4 GB before failing with bad_alloc (exit 1).
  // (The sanitizer build reserves terabytes of address space for its shadow memory, so it runs
  // without the limit.)
#if MAXINFO_TEST_ASAN
  const std::string limit;
#else
  const std::string limit = "ulimit -v 1048576; ";
#endif
  const CommandOutput r = run_shell(limit + std::string(MAXINFO_BINARY) + " " + kArms +
                                    "--set arms.count=100000000 --out " + dir.str("x"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("config key 'arms.count': expected at most 1000000 arms"));
  EXPECT_THAT(r.output, HasSubstr("got '100000000'"));
  EXPECT_FALSE(fs::exists(dir.path() / "x"));
  // the RKHS test function's centres likewise (their Gram matrix is c x c)
  const CommandOutput rkhs = run_shell(limit + std::string(MAXINFO_BINARY) +
                                       " bandit --quiet -T 5 --set problem.name=rkhs "
                                       "--set problem.rkhs_centers=1000000 --out " +
                                       dir.str("y"));
  EXPECT_EQ(rkhs.exit_code, 2) << rkhs.output;
  EXPECT_THAT(rkhs.output, HasSubstr("config key 'problem.rkhs_centers': expected an integer in "
                                     "[1, 10000], got '1000000'"));
  EXPECT_FALSE(fs::exists(dir.path() / "y"));
}

TEST(CliValues, OutputFolderAndEnvironmentEdgeCases) {
  TempDir dir("values-out");
  // A symlink to nothing is named as such, not "File exists", and nothing is made at its target.
  fs::create_symlink(dir.path() / "missing", dir.path() / "link");
  const CommandOutput link = run_maxinfo(kArms + "--out " + dir.str("link"));
  EXPECT_EQ(link.exit_code, 2) << link.output;
  EXPECT_THAT(link.output,
              HasSubstr("is a symlink to '" + dir.str("missing") + "', which does not exist"));
  EXPECT_THAT(link.output, ::testing::Not(HasSubstr("File exists")));
  EXPECT_FALSE(fs::exists(dir.path() / "missing"));

  // An empty --out or --env is refused, not read as "use the default".
  const std::string in_dir = "cd " + dir.str() + " && " + std::string(MAXINFO_BINARY) + " ";
  std::ofstream(dir.path() / "base.yaml") << "experiment: bandit\nhorizon: 10\n";
  for (const std::string& c :
       {kArms + "--out ''", std::string("compare --base base.yaml --vary horizon=5,10 --out ''"),
        std::string("sweep plan base.yaml --out ''"), std::string("sweep collect . --out ''"),
        std::string("plot . --out ''")}) {
    const CommandOutput out = run_shell(in_dir + c);
    EXPECT_EQ(out.exit_code, 2) << c << ": " << out.output;
    EXPECT_THAT(out.output, HasSubstr("--out: expected a folder, got ''")) << c;
  }
  for (const char* c : {"tabular run --quiet --episodes 2 --env ''",
                        "tabular check --quiet --env ''", "tabular solve --quiet --env ''"}) {
    const CommandOutput env = run_shell(in_dir + c);
    EXPECT_EQ(env.exit_code, 2) << c << ": " << env.output;
    EXPECT_THAT(env.output, HasSubstr("--env")) << c;
    EXPECT_THAT(env.output, HasSubstr("expected an environment name, got ''")) << c;
  }
#if MAXINFO_TEST_DEEP_BINARY
  const CommandOutput deep = run_shell(in_dir + "deep train --quiet --steps 10 --env ''");
  EXPECT_EQ(deep.exit_code, 2) << deep.output;
  EXPECT_THAT(deep.output, HasSubstr("expected an environment name, got ''"));
#endif
  EXPECT_FALSE(fs::exists(dir.path() / "results"));
}

// A run that fails before it finished a CSV removes the folder it made, but only empties an
// empty folder that was there before: that folder is not the run's to delete.
TEST(CliValues, AFailedRunLeavesAnEmptyOutputFolderItDidNotCreate) {
  TempDir dir("values-failed");
  fs::create_directories(dir.path() / "mine");
  // Files over 4 KiB (ulimit -f counts 512-byte blocks in sh) cannot be written: meta.json is
  // written, steps.csv fails (EFBIG, SIGXFSZ ignored) before any CSV is finished.
  const std::string limited = "trap '' XFSZ; ulimit -f 8; " + std::string(MAXINFO_BINARY) +
                              " bandit --quiet --problem gaussian-arms --policies greedy -T 2000 "
                              "-R 2 --threads 1 --out ";
  const CommandOutput kept = run_shell(limited + dir.str("mine"));
  EXPECT_EQ(kept.exit_code, 1) << kept.output;
  EXPECT_TRUE(fs::is_directory(dir.path() / "mine"));
  EXPECT_TRUE(fs::is_empty(dir.path() / "mine"));
  const CommandOutput made = run_shell(limited + dir.str("made"));
  EXPECT_EQ(made.exit_code, 1) << made.output;
  EXPECT_FALSE(fs::exists(dir.path() / "made"));
}

// What spreadsheets write (a UTF-8 byte order mark, CR-only or CRLF line ends, a space after
// each comma of the header) reads as the plain file, for gp --data and for arm files.
TEST(CliValues, CsvHeadersWithAByteOrderMarkSpacesAndCrLineEndsReadAsThePlainFile) {
  TempDir dir("values-csv");
  std::string plain = "x,y\n", odd = "\xEF\xBB\xBFx, y\r";
  for (int i = 0; i < 12; ++i) {
    const std::string row = std::to_string(i / 11.0) + "," + std::to_string((i * 7) % 5 / 4.0);
    plain += row + "\n";
    odd += row + "\r";
  }
  std::ofstream(dir.path() / "plain.csv", std::ios::binary) << plain;
  std::ofstream(dir.path() / "odd.csv", std::ios::binary) << odd;
  for (const char* name : {"plain", "odd"}) {
    const std::string data = dir.str(std::string(name) + ".csv");
    const CommandOutput gp = run_maxinfo("gp --quiet --restarts 1 --threads 1 --data " + data +
                                         " --y y --out " + dir.str(std::string("gp-") + name));
    EXPECT_EQ(gp.exit_code, 0) << name << ": " << gp.output;
    const CommandOutput arms = run_maxinfo(
        "bandit --quiet --policies greedy -T 20 -R 2 --threads 1 --set arms.type=file --set "
        "arms.file=" +
        data + " --out " + dir.str(std::string("arms-") + name));
    EXPECT_EQ(arms.exit_code, 0) << name << ": " << arms.output;
  }
  EXPECT_EQ(read_file(dir.path() / "gp-odd/posterior_data.csv"),
            read_file(dir.path() / "gp-plain/posterior_data.csv"));
  EXPECT_EQ(read_file(dir.path() / "arms-odd/steps.csv"),
            read_file(dir.path() / "arms-plain/steps.csv"));
}

}  // namespace
}  // namespace maxinfo::testing
