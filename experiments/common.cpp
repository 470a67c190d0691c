#include "experiments/common.hpp"

#include <chrono>
#include <ctime>
#include <iostream>
#include <limits>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/files.hpp"
#include "maxinfo/core/numeric_text.hpp"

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

// A validator accepting the integers in [0, max], described as `range` in its message.
CLI::Validator unsigned_validator(std::uint64_t max, const std::string& range,
                                  const std::string& name) {
  return CLI::Validator(
      [max, range](std::string& text) -> std::string {
        const auto v = core::parse_uint64(text);
        const bool decimal = !core::is_non_decimal_integer(text);
        if (v && *v <= max && decimal) return "";
        return "'" + text + "' is not allowed; expected " + range +
               (decimal ? "" : core::kPlainDecimalNote);
      },
      "UINT", name);
}

}  // namespace

CLI::Validator seed_validator() {
  const auto max = std::numeric_limits<std::uint64_t>::max();
  return unsigned_validator(max, "an integer in [0, " + std::to_string(max) + "]", "SEED");
}

CLI::Validator threads_validator() {
  return unsigned_validator(
      kMaxThreads, "an integer in [0, " + std::to_string(kMaxThreads) + "] (0 = all cores)",
      "THREADS");
}

CLI::Validator non_empty_validator(const std::string& flag, const std::string& what) {
  return CLI::Validator(
      [flag, what](std::string& text) -> std::string {
        if (!text.empty()) return "";
        return "expected " + what + ", got '' (an empty value; leave " + flag +
               " out for the default)";
      },
      "", "NON_EMPTY");
}

CLI::Validator regular_file_validator(const std::string& what) {
  return CLI::Validator(
      [what](std::string& path) -> std::string {
        try {
          core::require_regular_file(path, what);
        } catch (const UsageError& e) {
          return e.what();
        }
        return "";
      },
      "FILE", "FILE");
}

CLI::Option* add_seed_option(CLI::App& app, std::uint64_t& seed, const std::string& description,
                             bool* given) {
  CLI::Option* opt = app.add_option("--seed", seed, description)->check(seed_validator());
  if (given != nullptr) opt->each([given](const std::string&) { *given = true; });
  return opt;
}

CLI::Option* add_threads_option(CLI::App& app, std::size_t& threads,
                                const std::string& description) {
  return app.add_option("--threads", threads, description)->check(threads_validator());
}

void add_common_options(CLI::App& app, CommonOptions& options) {
  app.add_option("--config", options.config_file,
                 "YAML config file; keys override the built-in defaults")
      ->check(regular_file_validator("config file"));
  app.add_option("--set", options.sets, "Override one config key, e.g. --set seed=3 (repeatable)");
  app.add_option("--out", options.out, "Output folder (default: results/<command>-<UTC time>)")
      ->check(non_empty_validator("--out", "a folder"));
  // A command's --env (registered before these) reads an empty value as "not given": refuse it.
  if (CLI::Option* env = app.get_option_no_throw("--env"))
    env->check(non_empty_validator("--env", "an environment name"));
  add_seed_option(app, options.seed, "Master seed; every random stream is derived from it",
                  &options.seed_given);
  add_threads_option(app, options.threads,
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
  namespace fs = std::filesystem;
  fs::path dir = options.out;
  if (options.out.empty()) {
    const fs::path results = "results";
    core::require_resolvable_path(results, "output folder");
    std::error_code ec;
    fs::create_directories(results, ec);
    if (ec) {
      throw UsageError("cannot create output folder '" + results.string() + "': " + ec.message());
    }
    const std::string stem = name + "-" + compact_timestamp();
    for (int k = 1;; ++k) {
      dir = results / (k == 1 ? stem : stem + "-" + std::to_string(k));
      // create_directory is atomic: false means another run holds the name, so try the next
      if (fs::create_directory(dir, ec)) break;
      if (ec)
        throw UsageError("cannot create output folder '" + dir.string() + "': " + ec.message());
    }
  } else {
    core::require_resolvable_path(dir, "output folder");
  }
  // A default folder was made empty just above, for this run: a failure removes it.
  core::RunFolder folder = core::RunFolder::create(dir, options.force, options.out.empty());
  folder.set_command_line(options.command_line);
  folder.write_meta({{"command", name_of_command(options.command_line)}, {"complete", false}});
  return folder;
}

void keep_or_discard_failed_run(const core::RunFolder& folder) {
  std::error_code ec;
  if (!core::has_finished_csv(folder.path())) {
    if (folder.created()) {
      std::filesystem::remove_all(folder.path(), ec);
      return;
    }
    // The folder was there, empty, before the run: everything in it is the run's, the folder
    // itself is not.
    for (const auto& e : std::filesystem::directory_iterator(folder.path(), ec))
      std::filesystem::remove_all(e.path(), ec);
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
