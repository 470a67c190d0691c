// A sweep: a base experiment, a grid of variants and a list of seeds, expanded into cells (one
// (variant, seed) pair, run as one ordinary run folder) and collected into compare's report.
// `maxinfo compare` and `maxinfo sweep` share this expansion and this collection. The public face
// of its stages: the sweep file (sweep_file.hpp), the plan (sweep_plan.hpp), the cell
// (sweep_cell.hpp) and collect (declared here, in sweep_report.cpp).
#pragma once

#include <cstddef>
#include <filesystem>

#include "experiments/sweep_aggregate.hpp"
#include "experiments/sweep_cell.hpp"
#include "experiments/sweep_file.hpp"
#include "experiments/sweep_plan.hpp"
#include "maxinfo/core/run_folder.hpp"

namespace maxinfo::experiments {

/// What collect prints and writes.
struct CollectSummary {
  std::size_t cells_done = 0, cells_planned = 0;
  AggregateSummary aggregate;
};

/// The aggregate across tasks collect adds for a deep sweep (sweep_aggregate.hpp).
struct CollectAggregate {
  AggregateSettings settings;  // bootstrap resamples and seed; ranges beyond the sweeps' own
  std::vector<std::filesystem::path> with;  // other sweep folders whose runs join the aggregate
};
/// Pools every finished cell's result per (variant, method) over all its replicates and seeds
/// (mean ± s.e. by exact pooling of each cell's mean, s.e. and count), reading one cell file at
/// a time, and writes compare.csv (the ranking), curves.csv (tidy), metrics.csv (each
/// per-replicate value pooled: simple regret, final coverage, ...), paired.csv (each pair of
/// methods compared on the same replicates: mean difference, s.e., t, two-sided p), cells.csv,
/// summary.md (those tables as markdown), comparison.dat and the comparison plot into `report`;
/// prints the ranking table to stdout. With `aggregate`, also the aggregate across tasks of this
/// sweep's runs and those of aggregate->with (aggregate.csv, aggregate.md, ...).
CollectSummary collect_sweep(const std::filesystem::path& sweep_dir, const SweepPlan& plan,
                             const core::RunFolder& report, bool quiet,
                             const CollectAggregate* aggregate = nullptr);

}  // namespace maxinfo::experiments
