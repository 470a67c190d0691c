// `maxinfo plot DIR`: redraw a run folder's plots from its CSVs (after editing them, or to
// restyle).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "experiments/bandit_report.hpp"
#include "experiments/commands.hpp"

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

int run_plot(const std::string& dir) {
  if (!std::filesystem::is_directory(dir)) usage_fail("plot: '" + dir + "' is not a folder");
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
  usage_fail("plot: '" + dir + "' is not a run folder plot knows (meta.json command '" + command +
             "'; known: bandit)");
}

}  // namespace

void add_plot_command(CLI::App& app, CommandRunner& runner) {
  auto* cmd = app.add_subcommand("plot", "Redraw a run folder's plots from its CSVs");
  auto dir = std::make_shared<std::string>();
  cmd->add_option("dir", *dir, "A run folder written by maxinfo bandit")->required();
  cmd->callback([dir, &runner] { runner = [dir] { return run_plot(*dir); }; });
}

}  // namespace maxinfo::experiments
