// The aggregate across tasks of `maxinfo sweep collect` (experiments/sweep_aggregate.hpp): the
// runs it reads from a deep sweep's cells, the files it writes against hand computations, and the
// command end to end on a planned deep sweep whose cell results are written by the test (no
// training: the aggregate reads only sweep_result.json).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_helpers.hpp"
#include "experiments/sweep.hpp"
#include "maxinfo/core/csv.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/score_aggregates.hpp"

namespace maxinfo::testing {
namespace {

namespace ex = maxinfo::experiments;
namespace fs = std::filesystem;
using ::testing::HasSubstr;

// A deep cell's result as write_cell_result writes it: one method, each replicate's final return,
// a curve over x = 1000, 2000 ending at the replicates' mean.
nlohmann::json deep_result(const std::string& method, const std::vector<double>& finals) {
  double mean = 0.0;
  for (double v : finals) mean += v / static_cast<double>(finals.size());
  nlohmann::json j = {{"metric", "final evaluation return"},
                      {"x_label", "agent steps"},
                      {"y_label", "evaluation return"},
                      {"higher_is_better", true}};
  j["scores"].push_back({{"method", method},
                         {"n", finals.size()},
                         {"mean", mean},
                         {"se", 0.0},
                         {"per_replicate", {{"final_return", finals}}}});
  j["curves"].push_back({{"method", method},
                         {"n", finals.size()},
                         {"x", {1000.0, 2000.0}},
                         {"mean", {mean / 2, mean}},
                         {"se", {0.0, 0.0}}});
  return j;
}

TEST(SweepAggregate, RunsCarryTheirTaskAndTheVariantWithoutTheTask) {
  TempDir dir("aggregate-runs");
  ex::SweepPlan plan;
  plan.spec.command = "deep train";
  plan.spec.base.push_back({YAML::Load("{env: {name: point_mass-easy}}"), "base"});
  plan.variants = {{"env.name=cartpole-swingup, agent.name=sac",
                    {"env.name=cartpole-swingup", "agent.name=sac"}},
                   {"agent.name=maxinfosac", {"agent.name=maxinfosac"}},
                   {"agent.name=redq", {"agent.name=redq"}}};
  plan.cells = {{0, 0, 0, "cells/0"}, {1, 1, 0, "cells/1"}, {2, 2, 0, "cells/2"}};
  // cell 2's run wrote its resolved config: its env.name wins
  fs::create_directories(dir.path() / "cells/2");
  std::ofstream(dir.path() / "cells/2/config.yaml") << "env: {name: reacher-hard}\n";
  const auto runs = ex::aggregate_runs(
      plan,
      {deep_result("sac", {100, 300}), deep_result("maxinfosac", {700}), deep_result("redq", {5})},
      dir.path());
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_EQ(runs[0].task, "cartpole-swingup");
  EXPECT_EQ(runs[0].method, "sac");
  EXPECT_EQ(runs[1].final_return, 300.0);
  // a cell of two replicates: its mean curve counts once, with its first replicate
  EXPECT_EQ(runs[0].curve.size(), 2u);
  EXPECT_TRUE(runs[1].curve.empty());
  EXPECT_TRUE(runs[0].mean_curve);
  // no env.name in the variant: the base's task
  EXPECT_EQ(runs[2].task, "point_mass-easy");
  EXPECT_EQ(runs[2].method, "maxinfosac");
  EXPECT_EQ(runs[3].task, "reacher-hard");
  // a given label loses its part named by the task
  plan.variants[0].label = "cartpole-swingup/sac";
  EXPECT_EQ(
      ex::aggregate_runs(plan, {deep_result("sac", {1}), std::nullopt, std::nullopt}, dir.path())[0]
          .method,
      "sac");
}

TEST(SweepAggregate, FilesMatchHandComputedAggregates) {
  TempDir dir("aggregate-files");
  core::RunFolder report = core::RunFolder::create(dir.path() / "report", false);
  // task t1 in [0, 10], t2 in [0, 100]; method a beats b on every run of both tasks
  std::vector<ex::AggregateRun> runs;
  for (double v : {6.0, 7.0, 8.0}) runs.push_back({"t1", "a", v, {{1, v / 2}, {2, v}}, false});
  for (double v : {60.0, 90.0}) runs.push_back({"t2", "a", v, {{1, v / 2}, {2, v}}, false});
  for (double v : {1.0, 2.0, 3.0}) runs.push_back({"t1", "b", v, {{1, v / 2}, {2, v}}, false});
  for (double v : {10.0, 20.0}) runs.push_back({"t2", "b", v, {{1, v / 2}, {2, v}}, false});
  ex::AggregateSettings settings;
  settings.resamples = 300;
  settings.normalize["t1"] = {"t1", 0.0, 10.0, "test"};
  settings.normalize["t2"] = {"t2", 0.0, 100.0, "test"};
  const ex::AggregateSummary sum = ex::write_aggregate(report, runs, settings);
  ASSERT_TRUE(sum.written);
  // a: normalised {.6, .7, .8} and {.6, .9}: IQM of 5 values cuts 1 each end: (.6+.7+.8)/3
  const core::CsvTable t = core::read_csv(dir.path() / "report" / "aggregate.csv");
  auto value = [&](const std::string& stat, const std::string& m, const std::string& vs,
                   const std::string& col) {
    for (std::size_t i = 0; i < t.rows.size(); ++i)
      if (t.rows[i][t.column("statistic")] == stat && t.rows[i][t.column("method")] == m &&
          t.rows[i][t.column("versus")] == vs)
        return std::stod(t.rows[i][t.column(col)]);
    ADD_FAILURE() << "no row " << stat << " " << m << " " << vs;
    return std::nan("");
  };
  EXPECT_NEAR(value("iqm", "a", "", "value"), 0.7, 1e-12);
  EXPECT_NEAR(value("mean", "a", "", "value"), (0.7 + 0.75) / 2, 1e-12);
  EXPECT_NEAR(value("median", "b", "", "value"), (0.2 + 0.15) / 2, 1e-12);
  // b's gaps: .9 .8 .7 .9 .8 over 5
  EXPECT_NEAR(value("optimality_gap", "b", "", "value"), 4.1 / 5, 1e-12);
  EXPECT_EQ(value("probability_of_improvement", "a", "b", "value"), 1.0);
  EXPECT_EQ(value("probability_of_improvement", "a", "b", "ci_lower"), 1.0);
  EXPECT_EQ(value("probability_of_improvement", "b", "a", "value"), 0.0);
  EXPECT_LE(value("iqm", "a", "", "ci_lower"), 0.7);
  EXPECT_GE(value("iqm", "a", "", "ci_upper"), 0.7);
  // the IQM over steps: at x = 1 every normalised return is halved
  const core::CsvTable c = core::read_csv(dir.path() / "report" / "aggregate_curves.csv");
  ASSERT_EQ(c.rows.size(), 4u);
  EXPECT_EQ(c.rows[0][c.column("x")], "1");
  EXPECT_NEAR(std::stod(c.rows[0][c.column("iqm")]), 0.35, 1e-12);
  EXPECT_EQ(c.rows[0][c.column("runs")], "5");
  // the profile at tau = 0 holds every run, and falls
  const core::CsvTable p = core::read_csv(dir.path() / "report" / "aggregate_profiles.csv");
  EXPECT_EQ(std::stod(p.rows[0][p.column("fraction")]), 1.0);
  const std::string md = read_file(dir.path() / "report" / "aggregate.md");
  EXPECT_THAT(md, HasSubstr("| a | 2 | 5 |"));
  EXPECT_THAT(md, HasSubstr("a has fewer than 5 runs on t1 (3), t2 (2): the intervals"));
  EXPECT_TRUE(fs::exists(dir.path() / "report" / "aggregate_profiles.png"));
  EXPECT_TRUE(fs::exists(dir.path() / "report" / "aggregate_iqm.svg"));
}

TEST(SweepAggregate, ATaskWithoutARangeWritesNothingAndIsNamed) {
  TempDir dir("aggregate-unknown");
  core::RunFolder report = core::RunFolder::create(dir.path() / "report", false);
  const ex::AggregateSummary sum =
      ex::write_aggregate(report, {{"my-task", "a", 1.0, {}, false}}, {});
  EXPECT_FALSE(sum.written);
  EXPECT_EQ(sum.unnormalised, std::vector<std::string>{"my-task"});
  EXPECT_FALSE(fs::exists(dir.path() / "report" / "aggregate.csv"));
  // every built-in dm_control task spans [0, 1000]
  EXPECT_EQ(ex::find_score_range("cheetah-run")->high, 1000.0);
}

TEST(SweepAggregate, BadNormalizeEntriesAreRefusedNamingTheKey) {
  auto refusal = [](const std::string& text) {
    try {
      ex::parse_normalize(YAML::Load(text), "sweep file 'f.yaml'");
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_THAT(refusal("{t: [5, 1]}"), HasSubstr("key 'normalize.t': expected finite LOW < HIGH"));
  EXPECT_THAT(refusal("{t: [0, x]}"), HasSubstr("key 'normalize.t': expected two numbers"));
  EXPECT_THAT(refusal("{t: 3}"), HasSubstr("key 'normalize.t': expected [LOW, HIGH]"));
  EXPECT_THAT(refusal("[1, 2]"), HasSubstr("key 'normalize': expected a map"));
  EXPECT_EQ(ex::parse_normalize(YAML::Load("{t: [-1, 1.5]}"), "f").at("t").low, -1.0);
}

// Planning a deep sweep hands over to maxinfo-deep, which the sanitizer build does not build.
#if MAXINFO_TEST_DEEP_BINARY
// Plans a deep sweep from `text` into dir/name and writes every cell's result with final
// returns finals(variant, seed).
template <class Finals>
void plan_with_results(const TempDir& dir, const std::string& name, const std::string& text,
                       Finals finals) {
  std::ofstream(dir.path() / (name + ".yaml")) << text;
  const CommandOutput plan =
      run_maxinfo("sweep plan " + dir.str(name + ".yaml") + " --out " + dir.str(name));
  ASSERT_EQ(plan.exit_code, 0) << plan.output;
  const YAML::Node y = YAML::LoadFile(dir.str(name + "/sweep.yaml"));
  for (const YAML::Node& c : y["cells"]) {
    const auto v = c["variant"].as<std::size_t>();
    const auto seed = c["seed"].as<std::uint64_t>();
    const std::string label = y["variants"][v]["label"].as<std::string>();
    const std::string method = label.substr(label.rfind('/') + 1);
    std::ofstream(dir.path() / name / c["folder"].as<std::string>() / "sweep_result.json")
        << deep_result(method, {finals(v, seed)}).dump() << "\n";
  }
}

TEST(SweepAggregate, CollectAggregatesADeepSweepAcrossTasksAndWithAnotherSweep) {
  TempDir dir("aggregate-cli");
  const std::string text =
      "command: deep train\nbase: {steps: 2000}\n"
      "vary:\n  env.name: [pendulum-swingup, cartpole-swingup]\n  agent.name: [sac, maxinfosac]\n"
      "labels: [pendulum-swingup/sac, pendulum-swingup/maxinfosac, cartpole-swingup/sac, "
      "cartpole-swingup/maxinfosac]\nseeds: [0, 1, 2, 3, 4]\n";
  // variant 1 and 3 (maxinfosac) score 500 + 10 seed, sac 100 + 10 seed
  plan_with_results(dir, "sw", text, [](std::size_t v, std::uint64_t seed) {
    return (v % 2 == 1 ? 500.0 : 100.0) + 10.0 * static_cast<double>(seed);
  });
  const CommandOutput col = run_maxinfo("sweep collect --bootstrap 500 " + dir.str("sw"));
  ASSERT_EQ(col.exit_code, 0) << col.output;
  EXPECT_THAT(col.output, HasSubstr("aggregate across 2 tasks"));
  const fs::path report = dir.path() / "sw" / "report";
  const core::CsvTable t = core::read_csv(report / "aggregate.csv");
  std::map<std::string, double> iqm, poi;
  for (const auto& row : t.rows) {
    if (row[t.column("statistic")] == "iqm")
      iqm[row[t.column("method")]] = std::stod(row[t.column("value")]);
    if (row[t.column("statistic")] == "probability_of_improvement")
      poi[row[t.column("method")] + ">" + row[t.column("versus")]] =
          std::stod(row[t.column("value")]);
  }
  // 10 runs of {.5, .51, ..., .54} twice: cut 2 each end of the sorted 10 -> mean of the middle
  // six (.51, .51, .52, .52, .53, .53) = .52
  EXPECT_NEAR(iqm.at("maxinfosac"), 0.52, 1e-12);
  EXPECT_NEAR(iqm.at("sac"), 0.12, 1e-12);
  EXPECT_EQ(poi.at("maxinfosac>sac"), 1.0);
  const std::string md = read_file(report / "aggregate.md");
  EXPECT_THAT(md, HasSubstr("across 2 tasks"));
  EXPECT_THAT(md, HasSubstr("| pendulum-swingup | 0 | 1000 | dm_control"));
  EXPECT_THAT(md, ::testing::Not(HasSubstr("fewer than 5")));
  // the same collect gives the same file; another bootstrap seed other intervals
  const std::string first = read_file(report / "aggregate.csv");
  ASSERT_EQ(run_maxinfo("sweep collect --quiet --bootstrap 500 " + dir.str("sw")).exit_code, 0);
  EXPECT_EQ(read_file(report / "aggregate.csv"), first);
  ASSERT_EQ(run_maxinfo("sweep collect --quiet --bootstrap 500 --bootstrap-seed 9 " + dir.str("sw"))
                .exit_code,
            0);
  EXPECT_NE(read_file(report / "aggregate.csv"), first);

  // a second sweep on a task of its own (normalised by its sweep file) joins with --with
  plan_with_results(dir, "other",
                    "command: deep train\nbase: {steps: 2000, env: {name: pendulum}}\n"
                    "vary: {agent.name: [sac, maxinfosac]}\nlabels: [sac, maxinfosac]\n"
                    "seeds: [0, 1, 2]\nnormalize: {pendulum: [-1000, 0]}\n",
                    [](std::size_t v, std::uint64_t) { return v == 1 ? -100.0 : -900.0; });
  const CommandOutput both = run_maxinfo("sweep collect --quiet --bootstrap 200 " + dir.str("sw") +
                                         " --with " + dir.str("other"));
  ASSERT_EQ(both.exit_code, 0) << both.output;
  const std::string md3 = read_file(report / "aggregate.md");
  EXPECT_THAT(md3, HasSubstr("across 3 tasks"));
  EXPECT_THAT(md3, HasSubstr("| pendulum | -1000 | 0 | the sweep's normalize: |"));
  EXPECT_THAT(md3, HasSubstr("maxinfosac has fewer than 5 runs on pendulum (3):"));
  // a folder that is not a sweep is refused
  EXPECT_EQ(
      run_maxinfo("sweep collect " + dir.str("sw") + " --with " + dir.path().string()).exit_code,
      2);
}

// Every registered task has a score range, so a sweep over it gets its aggregate.
TEST(SweepAggregate, EveryRegisteredTaskHasAScoreRange) {
  const CommandOutput list = run_maxinfo("list envs --markdown");
  ASSERT_EQ(list.exit_code, 0) << list.output;
  std::size_t tasks = 0;
  std::istringstream rows(list.output);
  for (std::string row; std::getline(rows, row);) {
    if (row.rfind("| `", 0) != 0) continue;
    const std::string task = row.substr(3, row.find('`', 3) - 3);
    ++tasks;
    EXPECT_TRUE(ex::find_score_range(task).has_value()) << task;
  }
  EXPECT_EQ(tasks, ex::score_ranges().size());
}
#endif  // MAXINFO_TEST_DEEP_BINARY

TEST(SweepAggregate, ABadNormalizeInASweepFileExitsTwoNamingTheKey) {
  TempDir dir("aggregate-bad");
  std::ofstream(dir.path() / "s.yaml") << "command: deep train\nvary: {agent.name: [sac]}\n"
                                          "normalize: {pendulum: [0, -5]}\n";
  const CommandOutput r = run_maxinfo("sweep plan " + dir.str("s.yaml") + " --out " + dir.str("s"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output,
              HasSubstr("key 'normalize.pendulum': expected finite LOW < HIGH, got [0, -5]"));
}

}  // namespace
}  // namespace maxinfo::testing
