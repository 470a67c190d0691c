#pragma once
// The report stage of a sweep (`maxinfo sweep collect`): read each cell's result, pool them per
// (variant, method) — a pure function, tested on its own — rank, then write each output.
#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/sweep.hpp"

namespace maxinfo::experiments {

/// The cell result in file, validated (cell_result_problem's checks); problem says why it
/// cannot be used ("" when it can; "missing" when there is no file), and then the result is null.
nlohmann::json read_cell_result(const std::filesystem::path& file, std::string& problem);

/// Pooled count, mean and sum of squared deviations of summaries (n, mean, se), merged with
/// Chan et al.'s parallel update: the same as the mean and s.e. over every underlying value.
struct Pool {
  double n = 0.0, mean = 0.0, ss = 0.0;
  std::size_t cells = 0;  // summaries added
  /// Adds a summary of n_b values with mean mean_b and standard error se_b.
  void add(double n_b, double mean_b, double se_b);
  /// The standard error of the pooled mean (0 for fewer than two values).
  double se() const;
};

/// One method's pools within a variant: its score, its curve per x, its per-replicate metrics.
struct MethodPools {
  std::string method;
  Pool score;
  std::map<double, Pool> curve;
  std::map<std::string, Pool> metrics;  // per-replicate values (R_T, simple_regret, ...)
};

/// Every done cell pooled: methods[v] in first-seen order, paired[v][(metric, a, b)] the
/// differences a − b of the same replicate of the same cell (same problem draw).
struct SweepPools {
  std::vector<std::vector<MethodPools>> methods;
  std::vector<std::map<std::tuple<std::string, std::size_t, std::size_t>, Pool>> paired;
  std::vector<std::size_t> planned, done;  // cells per variant
  std::string x_label = "x", y_label = "value", metric = "score";
  bool higher_is_better = false;  // labels and direction from the first done cell
  std::size_t cells_done = 0, cells_planned = 0;
};

/// Pools the cells' results; results[i] is plan.cells[i]'s validated result, or nullopt when
/// the cell is not done.
SweepPools pool_cell_results(const SweepPlan& plan,
                             const std::vector<std::optional<nlohmann::json>>& results);

/// A (variant, method) row with its 95% t interval of the score.
struct RankedRow {
  std::size_t variant;
  const MethodPools* pools;
  double lower, upper;
};

/// A paired difference with its t statistic and two-sided p-value (NaN below two pairs).
struct PairRow {
  std::size_t variant;
  std::string metric, a, b;
  double n, mean, se, t, p;
};

/// The rows in variant order, the ranking by score (order[k] indexes rows), the paired rows.
struct SweepRanking {
  std::vector<RankedRow> rows;
  std::vector<std::size_t> order;
  std::vector<PairRow> pairs;
};

/// Ranks the pooled rows by score (stable: ties keep variant order); refers into pools.
SweepRanking rank_pools(const SweepPools& pools);

/// summary.md: the ranking, the curves at up to 6 x, the per-replicate metrics and the paired
/// differences as markdown tables.
std::string summary_markdown(const SweepPlan& plan, const SweepPools& pools,
                             const SweepRanking& ranking);

}  // namespace maxinfo::experiments
