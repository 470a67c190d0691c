// The sweep-file reader's counts (replicates, resources.cpus) go through core::OptionsReader:
// 2.5, 0x10, 010, 1e3 and +3 are refused with the standard "config key 'KEY': expected WHAT, got
// 'VALUE'" after the file's name, and `maxinfo sweep plan` exits 2 on them without a folder.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli_helpers.hpp"
#include "experiments/sweep_file.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"

namespace maxinfo::testing {
namespace {

namespace ex = maxinfo::experiments;
namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

// The sweep file of one axis with `extra` appended, written into dir as name.
fs::path sweep_file(const TempDir& dir, const std::string& name, const std::string& extra) {
  const fs::path f = dir.path() / name;
  std::ofstream(f) << "command: bandit\nvary: {horizon: [10, 20]}\n" << extra;
  return f;
}

// The message read_sweep_file refuses the file with ("" if it reads it).
std::string refusal(const fs::path& file) {
  try {
    ex::read_sweep_file(file);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(SweepFile, ReplicatesAreReadAsEveryConfigIntegerIs) {
  TempDir dir("sweep-file-replicates");
  EXPECT_EQ(ex::read_sweep_file(sweep_file(dir, "ok.yaml", "replicates: 7\n")).replicates, 7);
  EXPECT_EQ(ex::read_sweep_file(sweep_file(dir, "q.yaml", "replicates: \"3\"\n")).replicates, 3);
  EXPECT_EQ(ex::read_sweep_file(sweep_file(dir, "max.yaml", "replicates: 100000\n")).replicates,
            100000);
  const std::string what = "config key 'replicates': expected an integer in [1, 100000]";
  for (const char* bad : {"2.5", "1e3", "+3", "0", "100001", "-2", "many"}) {
    const fs::path f = sweep_file(dir, "bad.yaml", std::string("replicates: ") + bad + "\n");
    const std::string msg = refusal(f);
    EXPECT_THAT(msg, StartsWith("sweep file '" + f.string() + "': " + what + ", got '" + bad + "'"))
        << bad;
  }
  // written in another base: the note says how to write it
  for (const char* bad : {"0x10", "010", "0o7", "0b11"}) {
    const std::string msg =
        refusal(sweep_file(dir, "base.yaml", std::string("replicates: ") + bad + "\n"));
    EXPECT_THAT(msg, HasSubstr(what + core::kPlainDecimalNote + ", got '" + bad + "'")) << bad;
  }
  EXPECT_THAT(refusal(sweep_file(dir, "list.yaml", "replicates: [2]\n")),
              HasSubstr(what + ", got a list"));
}

TEST(SweepFile, ResourcesCpusAreReadAsEveryConfigIntegerIs) {
  TempDir dir("sweep-file-cpus");
  EXPECT_EQ(
      ex::read_sweep_file(sweep_file(dir, "ok.yaml", "resources: {cpus: 4}\n")).resources.cpus, 4);
  EXPECT_EQ(
      ex::read_sweep_file(sweep_file(dir, "max.yaml", "resources: {cpus: 4096}\n")).resources.cpus,
      4096);
  const std::string what = "config key 'resources.cpus': expected an integer in [1, 4096]";
  for (const char* bad : {"2.5", "1e3", "+2", "0", "4097"}) {
    const fs::path f = sweep_file(dir, "bad.yaml", std::string("resources: {cpus: ") + bad + "}\n");
    EXPECT_THAT(refusal(f),
                StartsWith("sweep file '" + f.string() + "': " + what + ", got '" + bad + "'"))
        << bad;
  }
  for (const char* bad : {"0x10", "010"}) {
    const std::string msg =
        refusal(sweep_file(dir, "base.yaml", std::string("resources: {cpus: ") + bad + "}\n"));
    EXPECT_THAT(msg, HasSubstr(what + core::kPlainDecimalNote + ", got '" + bad + "'")) << bad;
  }
}

// --cpus-per-task, --max-running and sweep.yaml's resources.cpus keep their own wording.
TEST(SweepFile, CpusFlagsKeepTheirWording) {
  EXPECT_EQ(ex::parse_cpus("12", "--cpus-per-task"), 12);
  for (const char* bad : {"2.5", "0x3", "1e3", "0", "4097", "", "99999999999999999999"}) {
    try {
      ex::parse_cpus(bad, "--cpus-per-task");
      ADD_FAILURE() << bad << " was read";
    } catch (const UsageError& e) {
      EXPECT_EQ(std::string(e.what()),
                std::string("--cpus-per-task = '") + bad + "': expected an integer in [1, 4096]");
    }
  }
}

TEST(SweepFile, PlanExitsTwoOnAnIntegerItRefuses) {
  TempDir dir("sweep-file-plan");
  for (const std::string& extra :
       {std::string("replicates: 2.5\n"), std::string("replicates: 1e3\n"),
        std::string("resources: {cpus: 0x10}\n")}) {
    const fs::path f = sweep_file(dir, "bad.yaml", extra);
    const CommandOutput r = run_maxinfo("sweep plan " + f.string() + " --out " + dir.str("out"));
    EXPECT_EQ(r.exit_code, 2) << extra << r.output;
    EXPECT_THAT(r.output, HasSubstr("error: sweep file '" + f.string() + "': config key '"))
        << extra;
    EXPECT_FALSE(fs::exists(dir.path() / "out")) << extra;
  }
}

}  // namespace
}  // namespace maxinfo::testing
