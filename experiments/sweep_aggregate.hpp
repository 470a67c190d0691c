#pragma once
// The aggregate across tasks that `maxinfo sweep collect` writes beside its per-variant tables
// for deep sweeps: each run's final return normalised per task, then rliable's statistics
// (core/score_aggregates.hpp) per method with stratified bootstrap intervals, the probability of
// improvement of each method over each other, performance profiles and the IQM over training
// steps (aggregate.csv, aggregate.md, aggregate_profiles.csv, aggregate_curves.csv and two plots).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "experiments/score_normalisation.hpp"
#include "experiments/sweep_plan.hpp"
#include "maxinfo/core/run_folder.hpp"

namespace maxinfo::experiments {

/// One training run: its task, its method (the variant without the task), its final evaluation
/// return and its learning curve (x, return); mean_curve when the curve is the mean of several
/// replicates of one cell rather than the run's own.
struct AggregateRun {
  std::string task, method;
  double final_return = 0.0;
  std::vector<std::pair<double, double>> curve;
  bool mean_curve = false;
};

/// The runs of a deep sweep's done cells (results[i] is cell i's validated result, or nullopt),
/// one per replicate. A cell's task is env.name of the config.yaml in its folder (what its run
/// resolved), else of its variant's sets, else of the sweep's sets and base; a cell whose task
/// none names is left out with a note.
std::vector<AggregateRun> aggregate_runs(const SweepPlan& plan,
                                         const std::vector<std::optional<nlohmann::json>>& results,
                                         const std::filesystem::path& sweep_dir);

/// How the aggregate is computed.
struct AggregateSettings {
  std::size_t resamples = 2000;                 // bootstrap resamples
  std::uint64_t seed = 0;                       // the bootstrap's master seed
  std::map<std::string, ScoreRange> normalize;  // per-task ranges over the built-in table
};

/// What the aggregate found: the tasks without a range (then nothing is written) and notes.
struct AggregateSummary {
  std::vector<std::string> tasks, methods, unnormalised;
  std::vector<std::string> notes;
  bool written = false;
};

/// Writes aggregate.csv (each method's mean, median, IQM and optimality gap, and each pair's
/// probability of improvement, with 95% stratified bootstrap intervals), aggregate.md (the same
/// with the ranges and notes), aggregate_profiles.csv and aggregate_curves.csv, and the plots
/// aggregate_profiles.png/svg and aggregate_iqm.png/svg into report. Writes nothing and names
/// the tasks when a task has no range (neither built in nor in settings.normalize).
AggregateSummary write_aggregate(const core::RunFolder& report,
                                 const std::vector<AggregateRun>& runs,
                                 const AggregateSettings& settings);

}  // namespace maxinfo::experiments
