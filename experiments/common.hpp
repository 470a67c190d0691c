// What every `maxinfo` subcommand shares: the common flags, config loading and the run folder.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "core/run_folder.hpp"

namespace maxinfo::experiments {

/// Flags shared by the experiment subcommands.
struct CommonOptions {
  std::string config_file;
  std::vector<std::string> sets;
  std::string out;
  std::uint64_t seed = 0;
  bool seed_given = false;
  std::size_t threads = 0;
  bool force = false;
  bool quiet = false;
};

/// Adds --config, --set, --out, --seed, --force, --quiet and (where work runs in parallel)
/// --threads.
void add_common_options(CLI::App& app, CommonOptions& options, bool with_threads = true);

/// Defaults → --config file → the subcommand's own flags → --set → --seed; unknown keys are errors.
core::Config load_config(YAML::Node defaults, const CommonOptions& options,
                         const YAML::Node& flags = YAML::Node());

/// The run folder: --out, or results/<name>-<UTC timestamp> when none was given.
core::RunFolder create_run_folder(const CommonOptions& options, const std::string& name);

/// The process's command line, for meta.json.
const std::vector<std::string>& command_line();
/// Records the command line (called once from main).
void set_command_line(int argc, char** argv);

}  // namespace maxinfo::experiments
