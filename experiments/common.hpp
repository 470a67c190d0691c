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
  std::vector<std::string> command_line;  // the process's arguments, recorded in meta.json
};

/// Adds --config, --set, --out, --seed, --threads, --force and --quiet to a subcommand.
void add_common_options(CLI::App& app, CommonOptions& options);

/// Defaults → --config file → the subcommand's own flags → --set → --seed; unknown keys are errors.
core::Config load_config(YAML::Node defaults, const CommonOptions& options,
                         const YAML::Node& flags = YAML::Node());

/// The run folder: --out, or results/<name>-<UTC timestamp> when none was given.
core::RunFolder create_run_folder(const CommonOptions& options, const std::string& name);

}  // namespace maxinfo::experiments
