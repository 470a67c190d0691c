#include "experiments/common.hpp"

#include <chrono>
#include <ctime>
#include <iostream>

namespace maxinfo::experiments {
namespace {

// The command a run folder records before its run writes the final meta.json: the
// subcommand words of the command line ("bandit", "tabular check"), or "maxinfo".
std::string name_of_command(const std::vector<std::string>& command_line) {
  std::string name;
  for (std::size_t i = 1; i < command_line.size() && i < 3; ++i) {
    const std::string& a = command_line[i];
    if (a.empty() || a[0] == '-') break;
    name += (name.empty() ? "" : " ") + a;
  }
  return name.empty() ? "maxinfo" : name;
}

std::string compact_timestamp() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", &tm);
  return buf;
}

}  // namespace

void add_common_options(CLI::App& app, CommonOptions& options) {
  app.add_option("--config", options.config_file,
                 "YAML config file; keys override the built-in defaults")
      ->check(CLI::ExistingFile);
  app.add_option("--set", options.sets, "Override one config key, e.g. --set seed=3 (repeatable)");
  app.add_option("--out", options.out, "Output folder (default: results/<command>-<UTC time>)");
  app.add_option("--seed", options.seed, "Master seed; every random stream is derived from it")
      ->each([&options](const std::string&) { options.seed_given = true; });
  app.add_option("--threads", options.threads,
                 "Worker threads (0 = all cores); results do not depend on it");
  app.add_flag("--force", options.force, "Overwrite a non-empty output folder");
  app.add_flag("--quiet", options.quiet, "No progress output");
}

core::Config load_config(YAML::Node defaults, const CommonOptions& options,
                         const YAML::Node& flags) {
  core::Config config(std::move(defaults));
  if (!options.config_file.empty()) config.merge_file(options.config_file);
  if (flags.IsMap() && flags.size() > 0) config.merge_node(flags, "command-line flags");
  for (const std::string& s : options.sets) config.set(s);
  if (options.seed_given) config.set("seed=" + std::to_string(options.seed));
  return config;
}

core::RunFolder create_run_folder(const CommonOptions& options, const std::string& name) {
  const std::filesystem::path dir =
      options.out.empty() ? std::filesystem::path("results") / (name + "-" + compact_timestamp())
                          : std::filesystem::path(options.out);
  core::RunFolder folder = core::RunFolder::create(dir, options.force);
  folder.set_command_line(options.command_line);
  folder.write_meta({{"command", name_of_command(options.command_line)}, {"complete", false}});
  return folder;
}

void keep_or_discard_failed_run(const core::RunFolder& folder) {
  std::error_code ec;
  if (!core::has_finished_csv(folder.path())) {
    std::filesystem::remove_all(folder.path(), ec);
    return;
  }
  std::cerr << "the run failed; the CSVs it finished are kept in " << folder.path().string()
            << " (its meta.json says complete: false)";
  if (folder.staged())
    std::cerr << "; the results it was to replace, in " << folder.target().string()
              << ", are untouched";
  std::cerr << "\n";
}

}  // namespace maxinfo::experiments
