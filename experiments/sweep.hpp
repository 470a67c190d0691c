// A sweep: a base experiment, a grid of variants and a list of seeds, expanded into cells (one
// (variant, seed) pair, run as one ordinary run folder) and collected into compare's report.
// `maxinfo compare` and `maxinfo sweep` share this expansion and this collection.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "experiments/experiment.hpp"
#include "maxinfo/core/config.hpp"
#include "maxinfo/core/run_folder.hpp"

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
  std::string origin;  // where it came from, for messages ("sweep file 'x.yaml'")
  std::string
      vary_flag;  // how a grid value is named in messages ("--vary"; default origin + " vary")
};

/// One point of the grid: its KEY=VALUE assignments and a label built from them.
struct SweepVariant {
  std::string label;
  std::vector<std::string> sets;
};

/// One (variant, seed) pair; its run folder is cells/<folder> of the sweep folder.
struct SweepCell {
  std::size_t id = 0;
  std::size_t variant = 0;
  std::uint64_t seed = 0;
  std::string folder;  // relative to the sweep folder, e.g. "cells/007"
};

/// A spec with its variants and cells expanded (variants in grid order, the last axis fastest;
/// cells variant-major, seeds in the listed order).
struct SweepPlan {
  SweepSpec spec;
  std::vector<SweepVariant> variants;
  std::vector<SweepCell> cells;
};

/// The sweep commands a spec may name, and the experiment each runs.
std::string experiment_of_command(const std::string& command, const std::string& origin);

/// Parses a sweep file (command, config, base, vary, zip, seeds | replicates, resources); unknown
/// keys, an empty grid, a key varied twice and duplicate seeds throw UsageError naming the key.
SweepSpec read_sweep_file(const std::filesystem::path& file);
/// Parses one --vary KEY=V1,V2,... (top-level commas split; brackets, braces, quotes kept).
SweepAxis parse_vary_option(const std::string& text);
/// The most cells one sweep may hold (Slurm's default MaxArraySize is 1001: ids 0..1000).
inline constexpr std::size_t kMaxSweepCells = 1000;
/// Points per curve a cell keeps for collect (evenly spaced, and the last).
inline constexpr std::size_t kCellCurvePoints = 250;

/// Expands a spec against the experiment's config defaults: every axis is checked (non-empty,
/// no key twice, no `seed`: seeds are listed), every variant's config resolved (unknown keys
/// and wrong types throw UsageError), the seeds fixed.
SweepPlan expand_sweep(SweepSpec spec, const YAML::Node& defaults);

/// A seed written as text: an integer in [0, 2^64 - 1], or UsageError naming `where`.
std::uint64_t parse_seed_text(const std::string& text, const std::string& where);
/// --cpus-per-task / resources.cpus: an integer in [1, 4096]; `where` names it in errors.
std::int64_t parse_cpus(const std::string& text, const std::string& where);
/// Slurm memory (500M, 4G, 16000) or UsageError naming `where`; returns text.
std::string check_slurm_memory(const std::string& text, const std::string& where);
/// The longest time limit a cell may ask for.
inline constexpr std::int64_t kMaxSlurmDays = 365;
/// Slurm time (30, 01:30:00, 1-12:00:00) of at most kMaxSlurmDays, or UsageError naming `where`;
/// returns text.
std::string check_slurm_time(const std::string& text, const std::string& where);
/// A cell's resolved config: defaults, base, the spec's sets, the variant's sets, its seed.
core::Config cell_config(const SweepPlan& plan, const SweepCell& cell, YAML::Node defaults);

/// sweep.yaml of a planned sweep folder (everything needed to run and collect it).
YAML::Node plan_to_yaml(const SweepPlan& plan);
/// Reads DIR/sweep.yaml; a folder without one throws UsageError ("not a sweep folder").
SweepPlan read_plan(const std::filesystem::path& dir);

/// Where a cell stands, from its folder (no scheduler involved).
enum class CellFolderState { done, started, empty };
/// done: its sweep_result.json is in place and valid (cell_result_problem); started: it has
/// files (a run began, or its result is damaged); empty.
CellFolderState cell_folder_state(const std::filesystem::path& sweep_dir, const SweepCell& cell);

/// The file in a finished cell's folder that collect reads: its curves (thinned) and scores.
inline constexpr const char* kCellResultFile = "sweep_result.json";
/// Why the cell result in `file` cannot be used, "" when it can: "missing", not valid JSON, or a
/// field collect reads absent or of the wrong type (each score's mean must be a finite number).
std::string cell_result_problem(const std::filesystem::path& file);
/// Writes kCellResultFile of a finished cell from what its experiment returned.
void write_cell_result(const std::filesystem::path& cell_dir, const ExperimentOutput& out);

/// Runs one cell in this process: skipped when done; a deep cell that has begun resumes
/// (experiment.resume: every seed from its checkpoint) when its config.yaml is the plan's config
/// for the cell; any other unfinished cell (and a deep one whose config.yaml differs: a note on
/// stderr names the key) is cleared and run from the start. Returns true if it ran (false: it was
/// already done).
bool run_cell_here(const std::filesystem::path& sweep_dir, const SweepPlan& plan,
                   const SweepCell& cell, const Experiment& experiment, const RunContext& ctx);

/// What collect prints and writes.
struct CollectSummary {
  std::size_t cells_done = 0, cells_planned = 0;
};
/// Pools every finished cell's result per (variant, method) over all its replicates and seeds
/// (mean ± s.e. by exact pooling of each cell's mean, s.e. and count), reading one cell file at
/// a time, and writes compare.csv (the ranking), curves.csv (tidy), metrics.csv (each
/// per-replicate value pooled: simple regret, final coverage, ...), paired.csv (each pair of
/// methods compared on the same replicates: mean difference, s.e., t, two-sided p), cells.csv,
/// summary.md (those tables as markdown), comparison.dat and the comparison plot into `report`;
/// prints the ranking table to stdout.
CollectSummary collect_sweep(const std::filesystem::path& sweep_dir, const SweepPlan& plan,
                             const core::RunFolder& report, bool quiet);

}  // namespace maxinfo::experiments
