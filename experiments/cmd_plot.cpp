// `maxinfo plot DIR`: redraw a run folder's plots from its CSVs (after editing them, or to
// restyle).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <tuple>

#include "experiments/bandit_report.hpp"
#include "experiments/commands.hpp"
#include "experiments/common.hpp"
#include "experiments/deep_report.hpp"
#include "experiments/plot.hpp"
#include "maxinfo/core/error.hpp"

namespace maxinfo::experiments {
namespace {

std::string run_command(const std::filesystem::path& dir) {
  std::ifstream in(dir / "meta.json");
  if (!in) return "";
  try {
    const nlohmann::json meta = nlohmann::json::parse(in);
    return meta.value("command", "");
  } catch (const nlohmann::json::exception&) {
    return "";
  }
}

// Deep runs: one folder redraws its own plots; several (e.g. the seeds and agents of an
// experiment) are drawn together into --out.
int run_deep_plot(const std::vector<std::string>& dirs, const std::string& out) {
  std::vector<DeepRun> runs;
  for (const std::string& d : dirs) {
    if (is_deep_run(d)) {
      runs.push_back(read_deep_run(d));
      continue;
    }
    // A multi-seed folder: its seed-* sub-folders.
    bool any = false;
    for (const auto& e : std::filesystem::directory_iterator(d))
      if (e.is_directory() && e.path().filename().string().rfind("seed-", 0) == 0 &&
          is_deep_run(e.path())) {
        runs.push_back(read_deep_run(e.path()));
        any = true;
      }
    if (!any) usage_fail("plot: '" + d + "' is not a deep run folder");
  }
  std::sort(runs.begin(), runs.end(), [](const DeepRun& a, const DeepRun& b) {
    return std::tie(a.agent, a.seed, a.dir) < std::tie(b.agent, b.seed, b.dir);
  });
  std::string target = out;
  if (target.empty()) {
    if (dirs.size() > 1) usage_fail("plot: several run folders need --out DIR for the plots");
    target = dirs.front();
  }
  std::filesystem::create_directories(target);
  const core::RunFolder folder = core::RunFolder::open_existing(target);
  render_deep_plots(folder, runs);
  for (const MethodCurve& c : learning_curves(runs))
    if (!c.x.empty())
      std::cout << c.method << ": final evaluation return " << c.mean.back() << " +- "
                << c.se.back() << " at step " << c.x.back() << "\n";
  std::cout << "drew learning_curve, temperatures"
            << (std::filesystem::exists(std::filesystem::path(target) / "coverage.png")
                    ? ", coverage"
                    : "")
            << " in " << target << "\n";
  return 0;
}

bool looks_deep(const std::string& dir) {
  if (is_deep_run(dir)) return true;
  if (!std::filesystem::is_directory(dir)) return false;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_directory() && e.path().filename().string().rfind("seed-", 0) == 0 &&
        is_deep_run(e.path()))
      return true;
  return false;
}

int run_plot(const std::vector<std::string>& dirs, const std::string& out) {
  for (const std::string& d : dirs)
    if (!std::filesystem::is_directory(d)) usage_fail("plot: '" + d + "' is not a folder");
  if (looks_deep(dirs.front())) return run_deep_plot(dirs, out);
  if (dirs.size() > 1) usage_fail("plot: several folders are only supported for deep runs");
  const std::string& dir = dirs.front();
  const std::string command = run_command(dir);
  if (command == "bandit" || (command.empty() && std::filesystem::exists(dir + "/steps.csv"))) {
    const BanditReport report = read_report(dir);
    const core::RunFolder folder = core::RunFolder::open_existing(dir);
    write_report_csvs(folder, report);
    render_bandit_plots(folder, report);
    print_summary_table(std::cout, report.summary);
    std::cout << "redrew regret, regret_loglog, simple_regret, exploration in " << dir << "\n";
    return 0;
  }
  // Any other run folder (tabular, gp, compare): its kept gnuplot scripts over its data files.
  if (core::is_run_folder(dir)) {
    const core::RunFolder folder = core::RunFolder::open_existing(dir);
    const std::vector<std::string> stems = redraw_plot_scripts(folder);
    if (stems.empty())
      usage_fail("plot: '" + dir + "' (" + command + ") has no plot scripts (*.gp)");
    std::string list;
    for (const std::string& s : stems) list += (list.empty() ? "" : ", ") + s;
    std::cout << "redrew " << list << " in " << dir << "\n";
    return 0;
  }
  usage_fail("plot: '" + dir + "' is not a maxinfo run folder (no meta.json naming its command)");
}

}  // namespace

void add_plot_command(CLI::App& app, CommandRunner& runner) {
  auto* cmd = app.add_subcommand("plot", "Redraw a run folder's plots from its CSVs");
  auto dirs = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  cmd->add_option("dirs", *dirs,
                  "A run folder of maxinfo bandit or deep train; for deep runs, several folders "
                  "(seeds, agents) are drawn together as mean +- s.e. over seeds")
      ->required();
  cmd->add_option("--out", *out, "Where several deep runs' plots go")
      ->check(non_empty_validator("--out", "a folder"));
  cmd->callback([=, &runner] { runner = [=] { return run_plot(*dirs, *out); }; });
}

}  // namespace maxinfo::experiments
