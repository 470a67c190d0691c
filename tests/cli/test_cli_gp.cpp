// End-to-end: `maxinfo gp` as a user runs it; and, in process, its keys' declaration
// (gp_options, experiments/gp_options.cpp) against its parse.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>
#include <vector>

#include "cli_helpers.hpp"
#include "experiments/gp_options.hpp"
#include "experiments/key_tables.hpp"
#include "maxinfo/core/config.hpp"
#include "maxinfo/core/csv.hpp"
#include "maxinfo/core/error.hpp"

namespace maxinfo::testing {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

nlohmann::json read_json(const fs::path& p) {
  return nlohmann::json::parse(read_file(p));
}

TEST(CliGp, BuiltInDataFitsAndWritesEverything) {
  TempDir dir("gp-builtin");
  const CommandOutput r = run_maxinfo("gp --quiet --out " + dir.str("run"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("log marginal likelihood"));
  for (const char* f : {"summary.json", "posterior_data.csv", "posterior_grid.csv", "posterior.png",
                        "posterior.svg", "posterior.gp", "config.yaml", "meta.json", "data.csv"}) {
    EXPECT_TRUE(fs::exists(dir.path() / "run" / f)) << f;
  }
  for (const auto& e : fs::directory_iterator(dir.path() / "run")) {
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();  // nothing half-written left behind
  }
  const nlohmann::json s = read_json(dir.path() / "run/summary.json");
  EXPECT_EQ(s["n"], 60);
  EXPECT_EQ(s["kernel"], "matern52");
  ASSERT_EQ(s["lengthscales"].size(), 1u);
  const double l = s["lengthscales"][0];
  EXPECT_GT(l, 0.1);  // sin(3x) has a length scale of a few tenths
  EXPECT_LT(l, 2.0);
  // The synthetic noise sd is 0.2 (variance 0.04): the fit should find it within a factor 2.
  const double noise = s["noise_variance"];
  EXPECT_GT(noise, 0.02);
  EXPECT_LT(noise, 0.08);
  EXPECT_LT(static_cast<double>(s["rmse_at_data"]), 0.3);
  EXPECT_TRUE(std::isfinite(static_cast<double>(s["log_marginal_likelihood"])));
  EXPECT_EQ(s["fit"]["starts"].size(), 6u);  // the initial guess + 5 restarts
  const core::CsvTable grid = core::read_csv(dir.path() / "run/posterior_grid.csv");
  EXPECT_EQ(grid.rows.size(), 200u);
  EXPECT_EQ(grid.header, (std::vector<std::string>{"x", "mean", "sd", "sd_predictive"}));
  const nlohmann::json meta = read_json(dir.path() / "run/meta.json");
  EXPECT_TRUE(meta.contains("git_commit"));
  ASSERT_GE(meta["command_line"].size(), 2u);
  EXPECT_EQ(meta["command_line"][1], "gp");  // the command is recorded as run
  EXPECT_EQ(meta["seeds"]["master"], 0);
}

TEST(CliGp, SameSeedSameResultForAnyThreadCountOtherSeedOtherData) {
  TempDir dir("gp-seed");
  ASSERT_EQ(run_maxinfo("gp --quiet --threads 1 --out " + dir.str("a")).exit_code, 0);
  ASSERT_EQ(run_maxinfo("gp --quiet --threads 2 --out " + dir.str("b")).exit_code, 0);
  ASSERT_EQ(run_maxinfo("gp --quiet --seed 7 --out " + dir.str("c")).exit_code, 0);
  EXPECT_EQ(read_file(dir.path() / "a/summary.json"), read_file(dir.path() / "b/summary.json"));
  EXPECT_NE(read_file(dir.path() / "a/data.csv"), read_file(dir.path() / "c/data.csv"));
}

TEST(CliGp, UserCsvInTwoDimensions) {
  TempDir dir("gp-csv");
  {
    std::ofstream f(dir.path() / "points.csv");
    f << "x1,x2,other,target\n";
    for (int i = 0; i < 80; ++i) {
      const double a = (i % 9) / 8.0, b = (i / 9) / 8.0;
      f << a << "," << b << ",99," << std::sin(3 * a) + b << "\n";
    }
  }
  const CommandOutput r =
      run_maxinfo("gp --quiet --data " + dir.str("points.csv") +
                  " --x x1,x2 --y target --kernel rbf --restarts 2 --out " + dir.str("run"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json s = read_json(dir.path() / "run/summary.json");
  EXPECT_EQ(s["lengthscales"].size(), 2u);
  EXPECT_EQ(s["kernel"], "rbf");
  EXPECT_EQ(s["inputs"], (std::vector<std::string>{"x1", "x2"}));
  EXPECT_LT(static_cast<double>(s["rmse_at_data"]), 0.05);    // noise-free smooth data
  EXPECT_TRUE(fs::exists(dir.path() / "run/posterior.png"));  // mean and sd maps in 2-D
  EXPECT_TRUE(fs::exists(dir.path() / "run/posterior.svg"));
  EXPECT_THAT(read_file(dir.path() / "run/posterior.gp"), HasSubstr("with image"));
  const core::CsvTable grid = core::read_csv(dir.path() / "run/posterior_grid.csv");
  EXPECT_EQ(grid.rows.size(), 2500u);  // 50 × 50
}

TEST(CliGp, ThreeDimensionsGetAGridButNoPlot) {
  TempDir dir("gp-3d");
  {
    std::ofstream f(dir.path() / "p.csv");
    f << "a,b,c,y\n";
    for (int i = 0; i < 30; ++i)
      f << (i % 3) * 0.5 << "," << (i % 5) * 0.25 << "," << i / 30.0 << "," << i % 7 << "\n";
  }
  const CommandOutput r = run_maxinfo("gp --quiet --restarts 1 --data " + dir.str("p.csv") +
                                      " --out " + dir.str("run"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(dir.path() / "run/posterior.png"));
  EXPECT_EQ(core::read_csv(dir.path() / "run/posterior_grid.csv").rows.size(),
            27u * 27u * 27u);  // ⌊20000^⅓⌋ per axis
}

TEST(CliGp, ConfigFileThenSetOverrides) {
  TempDir dir("gp-config");
  const std::string config =
      std::string(MAXINFO_SOURCE_DIR) + "/experiments/configs/gp-example.yaml";
  const CommandOutput r = run_maxinfo("gp --quiet --config " + config +
                                      " --set synthetic.n=150 --out " + dir.str("run"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json s = read_json(dir.path() / "run/summary.json");
  EXPECT_EQ(s["kernel"], "rbf");             // from the file
  EXPECT_EQ(s["n"], 150);                    // --set beats the file's 200
  EXPECT_EQ(s["fit"]["starts"].size(), 9u);  // the file's restarts: 8
  const std::string resolved = read_file(dir.path() / "run/config.yaml");
  EXPECT_THAT(resolved, HasSubstr("n: 150"));
  EXPECT_THAT(resolved, HasSubstr("noise_sd: 0.1"));
  const nlohmann::json meta = read_json(dir.path() / "run/meta.json");
  EXPECT_EQ(meta["seeds"]["master"], 1);
}

TEST(CliGp, BadInputExitsTwoWithAClearMessage) {
  TempDir dir("gp-bad");
  {
    std::ofstream f(dir.path() / "bad.csv");
    f << "x,y\n0.1,1\n0.2,abc\n";
  }
  CommandOutput r = run_maxinfo("gp --data " + dir.str("bad.csv") + " --out " + dir.str("o1"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("bad.csv:3:2 'y': 'abc' is not a number"));
  EXPECT_FALSE(fs::exists(dir.path() / "o1"));  // no folder for a run that never started

  r = run_maxinfo("gp --no-such-flag");
  EXPECT_EQ(r.exit_code, 2);
  r = run_maxinfo("gp --data " + dir.str("missing.csv"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("missing.csv"));
  r = run_maxinfo("gp --kernel cubic --out " + dir.str("o2"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("valid kernels: rbf, matern12, matern32, matern52"));
  r = run_maxinfo("gp --set restarts=-1 --out " + dir.str("o2"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("'restarts'"));
  r = run_maxinfo("gp --set no_such_key=1 --out " + dir.str("o2"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("no_such_key"));
  r = run_maxinfo("gp --data " + dir.str("bad.csv") + " --y nope --out " + dir.str("o2"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("no column 'nope'"));
}

TEST(CliGp, DuplicateColumnsInTheHeaderOrInXAreRefusedNamingTheColumn) {
  TempDir dir("gp-dup");
  std::ofstream(dir.path() / "dup.csv") << "x,x,y\n0.1,0.5,1\n0.2,0.7,2\n0.3,0.1,3\n";
  CommandOutput r =
      run_maxinfo("gp --quiet --data " + dir.str("dup.csv") + " --out " + dir.str("o1"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("dup.csv:1: duplicate column name 'x' (columns 1 and 2)"));
  std::ofstream(dir.path() / "ok.csv") << "a,b,y\n0.1,0.5,1\n0.2,0.7,2\n0.3,0.1,3\n";
  r = run_maxinfo("gp --quiet --data " + dir.str("ok.csv") + " --x a,a --out " + dir.str("o1"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("config key 'x': column 'a' is listed twice"));
  EXPECT_FALSE(fs::exists(dir.path() / "o1"));
}

TEST(CliGp, NegativeRestartsAreRefusedNotTakenAsTheDefault) {
  TempDir dir("gp-restarts");
  const CommandOutput r = run_maxinfo("gp --quiet --restarts -1 --out " + dir.str("o"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output,
              HasSubstr("config key 'restarts': expected an integer in [0, 1000], got '-1'"));
  EXPECT_FALSE(fs::exists(dir.path() / "o"));
  const CommandOutput text = run_maxinfo("gp --quiet --restarts many --out " + dir.str("o"));
  EXPECT_EQ(text.exit_code, 2) << text.output;
  EXPECT_THAT(text.output, HasSubstr("config key 'restarts'"));
  EXPECT_THAT(text.output, HasSubstr("'many'"));
  const CommandOutput zero = run_maxinfo("gp --quiet --restarts 0 --out " + dir.str("z"));
  ASSERT_EQ(zero.exit_code, 0) << zero.output;
  EXPECT_EQ(read_json(dir.path() / "z/summary.json")["fit"]["starts"].size(), 1u);
}

TEST(CliGp, ADirectoryOrFifoAsDataIsNamedForWhatItIs) {
  TempDir dir("gp-notfile");
  CommandOutput r = run_maxinfo("gp --quiet --data " + dir.str() + " --out " + dir.str("o"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("is a directory, not a file"));
  EXPECT_THAT(r.output, ::testing::Not(HasSubstr("does not exist")));
  ASSERT_EQ(run_shell("mkfifo " + dir.str("fifo")).exit_code, 0);
  r = run_maxinfo("gp --quiet --data " + dir.str("fifo") + " --out " + dir.str("o"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("is not a regular file (it is a FIFO)"));
}

TEST(CliGp, RefusesANonEmptyFolderWithoutForce) {
  TempDir dir("gp-force");
  ASSERT_EQ(run_maxinfo("gp --quiet --out " + dir.str("run")).exit_code, 0);
  const std::string before = read_file(dir.path() / "run/summary.json");
  const CommandOutput r = run_maxinfo("gp --quiet --seed 3 --out " + dir.str("run"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("--force"));
  EXPECT_EQ(read_file(dir.path() / "run/summary.json"), before);  // untouched
  EXPECT_EQ(run_maxinfo("gp --quiet --seed 3 --force --out " + dir.str("run")).exit_code, 0);
  EXPECT_NE(read_file(dir.path() / "run/summary.json"), before);
}

TEST(CliGp, APlotFailureExitsOneAndKeepsTheFinishedCsvs) {
  TempDir dir("gp-fail");
  // Without gnuplot on the PATH the plot step fails after the fit: exit 1, and the CSVs the
  // fit finished stay (a later failure never deletes a complete CSV).
  const CommandOutput r =
      run_maxinfo_env("PATH=/nonexistent", "gp --quiet --out " + dir.str("run"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("gnuplot not found: install the Debian package gnuplot-nox"));
  EXPECT_THAT(r.output, HasSubstr("the CSVs it finished are kept in " + dir.str("run")));
  EXPECT_TRUE(fs::exists(dir.path() / "run" / "summary.json"));
  EXPECT_THAT(read_file(dir.path() / "run" / "meta.json"), HasSubstr("\"complete\": false"));
}

TEST(CliGp, HelpExplainsAndListWorks) {
  CommandOutput r = run_maxinfo("gp --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("--kernel"));
  EXPECT_THAT(r.output, HasSubstr("summary.json"));
  r = run_maxinfo("list schedules");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* name : {"constant", "power", "inverse-log", "linear", "explore-first"}) {
    EXPECT_THAT(r.output, HasSubstr(name));
  }
  EXPECT_EQ(run_maxinfo("").exit_code, 2);  // a subcommand is required
}

// ---- the declaration of `maxinfo gp`'s keys (gp_options()) against its parse ----

using experiments::gp_options;
using experiments::GpSettings;

YAML::Node gp_defaults_node() {
  return gp_options().defaults(core::NestedStyle::block);
}

// The message of the UsageError that parsing block throws ("" when it parses).
std::string gp_refusal(const YAML::Node& block) {
  try {
    gp_options().parse(block, "");
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

void expect_same_settings(const GpSettings& a, const GpSettings& b) {
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.data, b.data);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.kernel, b.kernel);
  EXPECT_EQ(a.fit_noise, b.fit_noise);
  EXPECT_EQ(a.noise_init, b.noise_init);
  EXPECT_EQ(a.restarts, b.restarts);
  EXPECT_EQ(a.max_evaluations, b.max_evaluations);
  EXPECT_EQ(a.grid_points, b.grid_points);
  EXPECT_EQ(a.synthetic_n, b.synthetic_n);
  EXPECT_EQ(a.synthetic_noise_sd, b.synthetic_noise_sd);
}

TEST(CliGpOptions, ParsingTheDeclaredDefaultsGivesTheSettingsOwnInitialValues) {
  // Parsed from a start whose every member differs, so that a key the parse skips shows too.
  GpSettings other;
  other.x = {"q"};
  other.y = "q";
  other.synthetic_n = 3;
  other.synthetic_noise_sd = 3.0;
  GpSettings builtin = gp_options().parse(gp_defaults_node(), "");
  expect_same_settings(builtin, GpSettings{});
  // With data, x and y are read (and synthetic.* are not: they keep the start's values).
  YAML::Node with_data = gp_defaults_node();
  with_data["data"] = "points.csv";
  const GpSettings csv = gp_options().parse(with_data, "", other);
  EXPECT_EQ(csv.x, GpSettings{}.x);
  EXPECT_EQ(csv.y, GpSettings{}.y);
  EXPECT_EQ(csv.synthetic_n, 3);
  EXPECT_EQ(csv.restarts, GpSettings{}.restarts);
}

TEST(CliGpOptions, TheDefaultsKeepTheConfigYamlLayout) {
  // config.yaml as `maxinfo gp` has always written it: the nested keys as a block of their own.
  EXPECT_EQ(core::Config(gp_defaults_node()).to_yaml_string(),
            "seed: 0\ndata: \"\"\nx: []\ny: y\nkernel: matern52\nfit_noise: true\n"
            "noise_init: 0.1\nrestarts: 5\nmax_evaluations: 200\ngrid_points: 0\n"
            "synthetic:\n  n: 60\n  noise_sd: 0.2\n");
}

TEST(CliGpOptions, EachKeyReadsIntoItsOwnMember) {
  YAML::Node b = YAML::Load(
      "{seed: 18446744073709551615, data: p.csv, x: [a, b], y: t, kernel: rbf, fit_noise: false,"
      " noise_init: 0.25, restarts: 7, max_evaluations: 33, grid_points: 9,"
      " synthetic: {n: 11, noise_sd: 0.5}}");
  const GpSettings s = gp_options().parse(b, "");
  EXPECT_EQ(s.seed, 18446744073709551615u);
  EXPECT_EQ(s.data, "p.csv");
  EXPECT_EQ(s.x, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(s.y, "t");
  EXPECT_EQ(s.kernel, gp::KernelType::rbf);
  EXPECT_FALSE(s.fit_noise);
  EXPECT_EQ(s.noise_init, 0.25);
  EXPECT_EQ(s.restarts, 7);
  EXPECT_EQ(s.max_evaluations, 33);
  EXPECT_EQ(s.grid_points, 9);
  EXPECT_EQ(s.synthetic_n, GpSettings{}.synthetic_n);  // with data, synthetic.* are not read
  b["data"] = "";
  const GpSettings builtin = gp_options().parse(b, "");
  EXPECT_EQ(builtin.synthetic_n, 11);
  EXPECT_EQ(builtin.synthetic_noise_sd, 0.5);
  EXPECT_EQ(builtin.y, GpSettings{}.y);  // without data, x and y are not read
}

TEST(CliGpOptions, ABadValueIsRefusedNamingTheFullKeyAndWhatItAccepts) {
  const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
      {"restarts", "2.5", "config key 'restarts': expected an integer in [0, 1000], got '2.5'"},
      {"restarts", "1001", "config key 'restarts': expected an integer in [0, 1000], got '1001'"},
      {"max_evaluations", "0",
       "config key 'max_evaluations': expected an integer in [1, 1000000], got '0'"},
      {"noise_init", "0", "config key 'noise_init': expected a number > 0, got '0'"},
      {"grid_points", "1",
       "config key 'grid_points': expected 0 (automatic) or an integer >= 2, got '1'"},
      {"grid_points", "2.5",
       "config key 'grid_points': expected 0 (automatic) or an integer >= 2, got '2.5'"},
      {"grid_points", "0x10",
       "config key 'grid_points': expected 0 (automatic) or an integer >= 2"
       " written in plain decimal"},
      {"fit_noise", "maybe", "config key 'fit_noise': expected true or false, got 'maybe'"},
      {"seed", "-1",
       "config key 'seed': expected an integer in [0, 18446744073709551615], got '-1'"},
      {"kernel", "cubic",
       "config key 'kernel': unknown kernel 'cubic'; valid kernels: rbf, matern12, matern32, "
       "matern52"},
      {"synthetic.n", "1", "config key 'synthetic.n': expected an integer in [2, 20000], got '1'"},
      {"synthetic.noise_sd", "-1",
       "config key 'synthetic.noise_sd': expected a number >= 0, got '-1'"},
  };
  for (const auto& [key, value, message] : cases) {
    YAML::Node b = gp_defaults_node();
    const auto dot = key.find('.');
    if (dot == std::string::npos)
      b[key] = value;
    else
      b[key.substr(0, dot)][key.substr(dot + 1)] = value;
    EXPECT_THAT(gp_refusal(b), HasSubstr(message)) << key << "=" << value;
  }
  YAML::Node columns = gp_defaults_node();
  columns["data"] = "p.csv";
  columns["x"] = YAML::Load("[a, [b]]");
  EXPECT_EQ(gp_refusal(columns), "config key 'x[1]': expected a string, got a list");
  columns["data"] = "";  // without data the columns are not read
  EXPECT_EQ(gp_refusal(columns), "");
}

TEST(CliGpOptions, TheKeyTableIsTheDeclaration) {
  const experiments::KeyTable* table = experiments::find_key_table("gp");
  ASSERT_NE(table, nullptr);
  std::vector<std::string> keys, declared;
  for (const core::OptionDoc& d : table->keys()) keys.push_back(d.key);
  for (const core::OptionDoc& d : gp_options().docs()) declared.push_back(d.key);
  EXPECT_EQ(keys, declared);
  EXPECT_EQ(keys.size(), 12u);
  const CommandOutput md = run_maxinfo("list keys gp --markdown");
  ASSERT_EQ(md.exit_code, 0) << md.output;
  EXPECT_THAT(md.output, HasSubstr("| `synthetic.noise_sd` | 0.2 | a number >= 0 |"));
  EXPECT_THAT(md.output, HasSubstr("| `restarts` | 5 | an integer in [0, 1000] |"));
  EXPECT_THAT(run_maxinfo("gp --help").output, HasSubstr("maxinfo list keys gp"));
}

TEST(CliGp, EveryValueIsCheckedBeforeTheRunFolderExists) {
  TempDir dir("gp-early");
  // fit_noise was once read only inside the fit, after the folder and data.csv were written.
  for (const char* set : {"fit_noise=maybe", "max_evaluations=2.5", "seed=abc"}) {
    const CommandOutput r =
        run_maxinfo(std::string("gp --quiet --set ") + set + " --out " + dir.str("o"));
    EXPECT_EQ(r.exit_code, 2) << set << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr("config key '")) << set;
    EXPECT_FALSE(fs::exists(dir.path() / "o")) << set;
  }
}

}  // namespace
}  // namespace maxinfo::testing
