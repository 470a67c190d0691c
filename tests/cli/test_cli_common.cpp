// The CliCommon tests: what every command shares (seed and thread ranges, duplicate keys, paths,
// unknown commands, whether the deep commands are built). A binary of its own, so that the build
// without deep/ compiles only these beside maxinfo.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "cli_helpers.hpp"

namespace maxinfo::testing {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

TEST(CliCommon, SeedsAndThreadsOutOfRangeAreRefusedWithTheRange) {
  TempDir dir("common-seed");
  const std::string range = "[0, 18446744073709551615]";
  for (const std::string& arg :
       {std::string("--seed -1"), std::string("--seed=-1"),
        std::string("--seed 18446744073709551616"), std::string("--seed 1.5")}) {
    const CommandOutput r = run_maxinfo(kSmallBandit + arg + " --out " + dir.str("x"));
    EXPECT_EQ(r.exit_code, 2) << arg << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr("--seed")) << arg;
    EXPECT_THAT(r.output, HasSubstr(range)) << arg;
  }
  const CommandOutput threads = run_maxinfo(kSmallBandit + "--threads -1 --out " + dir.str("x"));
  EXPECT_EQ(threads.exit_code, 2) << threads.output;
  EXPECT_THAT(threads.output, HasSubstr("--threads"));
  EXPECT_THAT(threads.output, HasSubstr("'-1' is not allowed; expected an integer in [0, 4096]"));
  // the same range for the config key, from --set and from a file
  const CommandOutput set = run_maxinfo(kSmallBandit + "--set seed=-1 --out " + dir.str("x"));
  EXPECT_EQ(set.exit_code, 2) << set.output;
  EXPECT_THAT(set.output,
              HasSubstr("config key 'seed': expected an integer in " + range + ", got '-1'"));
  std::ofstream(dir.path() / "seed.yaml") << "seed: -1\n";
  const CommandOutput file =
      run_maxinfo(kSmallBandit + "--config " + dir.str("seed.yaml") + " --out " + dir.str("x"));
  EXPECT_EQ(file.exit_code, 2) << file.output;
  EXPECT_THAT(file.output, HasSubstr("config key 'seed': expected an integer in " + range));
  // compare's own --seed and --threads use the same checks
  std::ofstream(dir.path() / "base.yaml") << "experiment: bandit\nhorizon: 20\n";
  const CommandOutput cmp = run_maxinfo("compare --base " + dir.str("base.yaml") +
                                        " --vary horizon=10,20 --seed -1 --out " + dir.str("x"));
  EXPECT_EQ(cmp.exit_code, 2) << cmp.output;
  EXPECT_THAT(cmp.output, HasSubstr(range));
  EXPECT_FALSE(fs::exists(dir.path() / "x"));
  // the largest seed is accepted and recorded as given
  const CommandOutput big = run_maxinfo(
      kSmallBandit + "--policies greedy --seed 18446744073709551615 --out " + dir.str("ok"));
  ASSERT_EQ(big.exit_code, 0) << big.output;
  EXPECT_THAT(read_file(dir.path() / "ok/config.yaml"), HasSubstr("seed: 18446744073709551615"));
}

TEST(CliCommon, DuplicateConfigKeysAreRefusedWithFileAndLine) {
  TempDir dir("common-dup");
  std::ofstream(dir.path() / "dup.yaml") << "horizon: 20\nreplicates: 2\nhorizon: 30\n";
  const CommandOutput r =
      run_maxinfo(kSmallBandit + "--config " + dir.str("dup.yaml") + " --out " + dir.str("x"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("duplicate key 'horizon' at " + dir.str("dup.yaml") + ":3"));
  EXPECT_THAT(r.output, HasSubstr("first given at " + dir.str("dup.yaml") + ":1"));
  std::ofstream(dir.path() / "nested.yaml")
      << "problem:\n  dim: 1\n  noise_sd: 0.1\n  noise_sd: 0.2\n";
  const CommandOutput n =
      run_maxinfo(kSmallBandit + "--config " + dir.str("nested.yaml") + " --out " + dir.str("x"));
  EXPECT_EQ(n.exit_code, 2) << n.output;
  EXPECT_THAT(n.output,
              HasSubstr("duplicate key 'problem.noise_sd' at " + dir.str("nested.yaml") + ":4"));
  const CommandOutput set =
      run_maxinfo(kSmallBandit + "--set 'problem={dim: 1, dim: 2}' --out " + dir.str("x"));
  EXPECT_EQ(set.exit_code, 2) << set.output;
  EXPECT_THAT(set.output, HasSubstr("duplicate key 'dim'"));
  // compare's --base goes through the same loader
  std::ofstream(dir.path() / "base.yaml") << "experiment: bandit\nhorizon: 20\nhorizon: 30\n";
  const CommandOutput cmp = run_maxinfo("compare --base " + dir.str("base.yaml") +
                                        " --vary replicates=2,3 --out " + dir.str("x"));
  EXPECT_EQ(cmp.exit_code, 2) << cmp.output;
  EXPECT_THAT(cmp.output, HasSubstr("duplicate key 'horizon' at " + dir.str("base.yaml") + ":3"));
  EXPECT_FALSE(fs::exists(dir.path() / "x"));
}

TEST(CliCommon, HorizonAsTextNamesTheKeysOwnRange) {
  TempDir dir("common-text");
  const CommandOutput r = run_maxinfo("bandit -T twenty --out " + dir.str("x"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output,
              HasSubstr("config key 'horizon': expected an integer in [1, 1000000], got 'twenty'"));
  EXPECT_THAT(r.output, ::testing::Not(HasSubstr("9223372036854775808")));
  std::ofstream(dir.path() / "t.yaml") << "horizon: twenty\n";
  const CommandOutput f =
      run_maxinfo("bandit --config " + dir.str("t.yaml") + " --out " + dir.str("x"));
  EXPECT_EQ(f.exit_code, 2) << f.output;
  EXPECT_THAT(f.output, HasSubstr("expected an integer in [1, 1000000], got 'twenty'"));
  const CommandOutput reps = run_maxinfo("bandit -R -5 --out " + dir.str("x"));
  EXPECT_EQ(reps.exit_code, 2) << reps.output;
  EXPECT_THAT(reps.output,
              HasSubstr("config key 'replicates': expected an integer in [1, 100000], got '-5'"));
  EXPECT_FALSE(fs::exists(dir.path() / "x"));
}

TEST(CliCommon, PathsThatAreNotFilesOrLoopAreNamedAndExitTwo) {
  TempDir dir("common-paths");
  CommandOutput r = run_maxinfo("bandit --config " + dir.str() + " --out " + dir.str("x"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("config file '" + dir.str() + "' is a directory, not a file"));
  ASSERT_EQ(run_shell("mkfifo " + dir.str("fifo")).exit_code, 0);
  r = run_maxinfo("bandit --config " + dir.str("fifo") + " --out " + dir.str("x"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("is not a regular file (it is a FIFO)"));
  fs::create_symlink(dir.path() / "loop", dir.path() / "loop");
  r = run_maxinfo("bandit --config " + dir.str("loop"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("too many levels of symbolic links (a symlink loop)"));
  r = run_maxinfo(kSmallBandit + "--out " + dir.str("loop") + "/x");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("output folder '" + dir.str("loop") + "/x'"));
  EXPECT_THAT(r.output, HasSubstr("too many levels of symbolic links (a symlink loop)"));
  EXPECT_FALSE(fs::exists(dir.path() / "x"));
}

TEST(CliCommon, AnUnknownCommandIsNamedWithTheCommands) {
  const CommandOutput r = run_maxinfo("frobnicate");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("error: unknown command 'frobnicate'; known: "));
  for (const char* c : {"bandit", "tabular", "gp", "compare", "plot", "list", "deep"})
    EXPECT_THAT(r.output, HasSubstr(c)) << c;
  EXPECT_THAT(r.output, ::testing::Not(HasSubstr("A subcommand is required")));
  const CommandOutput typo = run_maxinfo("bandt --quiet");
  EXPECT_EQ(typo.exit_code, 2);
  EXPECT_THAT(typo.output, HasSubstr("error: unknown command 'bandt'; did you mean 'bandit'? "
                                     "known: "));
  const CommandOutput none = run_maxinfo("");
  EXPECT_EQ(none.exit_code, 2);  // no command at all: CLI11's usage, still exit 2
}

// Built with -DMAXINFO_WITH_DEEP=OFF, the deep commands exist and say they are not built; with
// deep, `maxinfo deep --help` reaches maxinfo-deep; with deep configured but maxinfo-deep not
// built (the sanitizer build, or the target maxinfo built alone), they name the target to build.
TEST(CliCommon, DeepCommandsSayWhetherTheyAreBuilt) {
  const CommandOutput help = run_maxinfo("deep train --help");
  const CommandOutput envs = run_maxinfo("list envs");
#if MAXINFO_TEST_WITH_DEEP && !MAXINFO_TEST_DEEP_BINARY
  for (const CommandOutput* r : {&help, &envs}) {
    EXPECT_EQ(r->exit_code, 1) << r->output;
    EXPECT_THAT(r->output, HasSubstr("lives in the maxinfo-deep binary"));
    EXPECT_THAT(r->output, HasSubstr("(build the maxinfo-deep target)"));
  }
#elif MAXINFO_TEST_WITH_DEEP
  EXPECT_EQ(help.exit_code, 0) << help.output;
  EXPECT_THAT(help.output, HasSubstr("--agent"));
  EXPECT_EQ(envs.exit_code, 0) << envs.output;
  EXPECT_THAT(envs.output, HasSubstr("pendulum-swingup"));
#else
  for (const CommandOutput* r : {&help, &envs}) {
    EXPECT_EQ(r->exit_code, 1) << r->output;
    EXPECT_THAT(r->output, HasSubstr("deep commands are not built"));
    EXPECT_THAT(r->output, HasSubstr("-DMAXINFO_WITH_DEEP=ON"));
  }
#endif
}

TEST(CliCommon, CompareErrorsNameVaryForAVaryValue) {
  TempDir dir("common-vary");
  std::ofstream(dir.path() / "base.yaml")
      << "experiment: bandit\nhorizon: 20\nreplicates: 2\narms: {count: 20}\n";
  const CommandOutput r = run_maxinfo("compare --base " + dir.str("base.yaml") +
                                      " --vary problem.nope=1,2 --out " + dir.str("c"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output,
              HasSubstr("unknown config key 'problem.nope' (from --vary problem.nope=1)"));
  EXPECT_THAT(r.output, ::testing::Not(HasSubstr("--set")));
  const CommandOutput bad = run_maxinfo("compare --base " + dir.str("base.yaml") +
                                        " --vary 'problem={a: [1}' --out " + dir.str("c"));
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_THAT(bad.output, HasSubstr("--vary 'problem={a: [1}'"));
  EXPECT_THAT(bad.output, ::testing::Not(HasSubstr("--set")));
  EXPECT_FALSE(fs::exists(dir.path() / "c"));
}

}  // namespace
}  // namespace maxinfo::testing
