// What every `maxinfo` subcommand shares: the common flags, config loading and the run folder.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <string>
#include <type_traits>
#include <vector>

#include "maxinfo/core/config.hpp"
#include "maxinfo/core/run_folder.hpp"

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

/// The largest --threads value accepted (0 = all cores).
inline constexpr std::size_t kMaxThreads = 4096;

/// Accepts an integer in [0, 2^64 - 1] (a seed); -1, 2^64, 1.5 or text are refused with the
/// value and that range, so a seed never wraps round.
CLI::Validator seed_validator();
/// Accepts an integer in [0, kMaxThreads] (0 = all cores); -1 and the like are refused.
CLI::Validator threads_validator();
/// Refuses an empty value, which an option whose default is "not given" would otherwise read as
/// the default: "expected WHAT, got '' ..." (CLI11 puts the flag in front).
CLI::Validator non_empty_validator(const std::string& flag, const std::string& what);
/// Accepts the path of an existing regular file (or a symlink to one); a missing path, a
/// directory, a FIFO or a symlink loop is refused saying which. `what` names it ("config file").
CLI::Validator regular_file_validator(const std::string& what);

/// Adds a validated --seed option writing `seed` (see seed_validator); exit 2 on a bad value.
/// `given`, if not null, is set when the option appears.
CLI::Option* add_seed_option(CLI::App& app, std::uint64_t& seed, const std::string& description,
                             bool* given = nullptr);
/// Adds a validated --threads option writing `threads` (see threads_validator).
CLI::Option* add_threads_option(CLI::App& app, std::size_t& threads,
                                const std::string& description);

/// Adds --config, --set, --out, --seed, --threads, --force and --quiet to a subcommand; an
/// empty --out, and an empty --env when the subcommand has one already, are refused.
void add_common_options(CLI::App& app, CommonOptions& options);

/// Defaults → --config file → the subcommand's own flags → --set → --seed; unknown keys are errors.
core::Config load_config(YAML::Node defaults, const CommonOptions& options,
                         const YAML::Node& flags = YAML::Node());

/// The run folder: --out, or results/<name>-<UTC timestamp> when none was given; when that name
/// is taken (another run started in the same second) the first free one of <name>-<time>-2,
/// -3, ... is claimed (by an atomic mkdir, so two processes never get the same folder).
/// Its meta.json is written at once (`complete: false`, the command), marking it as a maxinfo
/// run folder.
core::RunFolder create_run_folder(const CommonOptions& options, const std::string& name);

/// After a run failed: a folder holding no finished CSV is removed (only the run wrote to it);
/// one that holds finished CSVs is kept, and stderr says where and how to continue. A staged
/// (--force) run's old results are untouched either way.
void keep_or_discard_failed_run(const core::RunFolder& folder);

/// Runs body on a fresh folder; on success commits it (see RunFolder::commit), on failure
/// calls keep_or_discard_failed_run and rethrows.
template <class Body>
auto run_in_folder(core::RunFolder& folder, Body&& body) {
  try {
    if constexpr (std::is_void_v<decltype(body())>) {
      body();
      folder.commit();
    } else {
      auto result = body();
      folder.commit();
      return result;
    }
  } catch (...) {
    keep_or_discard_failed_run(folder);
    throw;
  }
}

}  // namespace maxinfo::experiments
