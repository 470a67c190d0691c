// The sweep file: what a sweep asks for (SweepSpec) and its reader, which checks every key of the
// YAML (command, config, base, vary, zip, labels, seeds | replicates, resources) before any plan.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "experiments/score_normalisation.hpp"

namespace maxinfo::experiments {

/// One grid axis: keys varied together (one key, or a `zip:` group) and their points; point i
/// sets keys[k] = points[i][k] (YAML text, as --set parses it).
struct SweepAxis {
  std::vector<std::string> keys;
  std::vector<std::vector<std::string>> points;
};

/// What each cell asks of a scheduler (Slurm's --cpus-per-task, --mem, --time).
struct SweepResources {
  std::int64_t cpus = 1;
  std::string mem;   // e.g. "2G" (empty: the site's default)
  std::string time;  // e.g. "01:00:00" (empty: the site's default)
};

/// A sweep as written: which experiment, its base config, the grid and the seeds.
struct SweepSpec {
  std::string command;     // "bandit", "tabular run" or "deep train"
  std::string experiment;  // the registry name: bandit, tabular or deep
  struct Layer {
    YAML::Node config;   // a map of config keys
    std::string origin;  // its source, for messages ("file 'base.yaml'")
  };
  std::vector<Layer> base;           // config layers every cell starts from, in order
  std::vector<std::string> sets;     // KEY=VALUE applied to every cell after base
  std::vector<SweepAxis> axes;       // the grid: the product of the axes
  std::vector<std::string> labels;   // names of the variants in grid order (empty: KEY=VALUE, ...)
  std::vector<std::uint64_t> seeds;  // empty: `replicates` seeds from the base's seed on
  std::int64_t replicates = 0;       // how many seeds when none are listed (0: one)
  SweepResources resources;
  std::map<std::string, ScoreRange> normalize;  // per-task score ranges for collect's aggregate
  std::string origin;  // where it came from, for messages ("sweep file 'x.yaml'")
  std::string
      vary_flag;  // how a grid value is named in messages ("--vary"; default origin + " vary")
};

/// The sweep commands a spec may name, and the experiment each runs.
std::string experiment_of_command(const std::string& command, const std::string& origin);

/// Parses a sweep file (command, config, base, vary, zip, seeds | replicates, resources); unknown
/// keys, an empty grid, a key varied twice and duplicate seeds throw UsageError naming the key.
/// Its counts (replicates, resources.cpus) are read by core::OptionsReader::integer: a refusal is
/// "SWEEP FILE: config key 'KEY': expected WHAT, got 'VALUE'".
SweepSpec read_sweep_file(const std::filesystem::path& file);
/// Parses one --vary KEY=V1,V2,... (top-level commas split; brackets, braces, quotes kept).
SweepAxis parse_vary_option(const std::string& text);
/// The grid's axes are usable: at least one, none empty, no key twice, no `seed` (seeds are
/// listed) and no key inside another varied key; UsageError names the key and origin.
void check_sweep_axes(const std::vector<SweepAxis>& axes, const std::string& origin);

/// A YAML value as the text --set parses back into the same value (flow style, quoted if needed).
std::string sweep_yaml_text(const YAML::Node& node);

/// A seed written as text: an integer in [0, 2^64 - 1], or UsageError naming `where`.
std::uint64_t parse_seed_text(const std::string& text, const std::string& where);
/// --cpus-per-task / sweep.yaml's resources.cpus: an integer in [1, 4096]; `where` names it in
/// errors.
std::int64_t parse_cpus(const std::string& text, const std::string& where);
/// Slurm memory (500M, 4G, 16000) or UsageError naming `where`; returns text.
std::string check_slurm_memory(const std::string& text, const std::string& where);
/// The longest time limit a cell may ask for.
inline constexpr std::int64_t kMaxSlurmDays = 365;
/// Slurm time (30, 01:30:00, 1-12:00:00) of at most kMaxSlurmDays, or UsageError naming `where`;
/// returns text.
std::string check_slurm_time(const std::string& text, const std::string& where);

}  // namespace maxinfo::experiments
