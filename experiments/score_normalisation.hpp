#pragma once
// The score ranges that normalise each task's evaluation return to [0, 1] for the aggregates
// across tasks (sweep collect's aggregate.*): one table, each entry naming its source.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace maxinfo::experiments {

/// A task's return range: a normalised score is (return − low) / (high − low).
struct ScoreRange {
  std::string task;
  double low = 0.0, high = 1.0;
  std::string source;  // where the range comes from
};

/// Every built-in task's range, in the order `maxinfo list envs` shows the tasks.
const std::vector<ScoreRange>& score_ranges();

/// The built-in range of task, or nullopt when the table has none.
std::optional<ScoreRange> find_score_range(const std::string& task);

/// (value − low) / (high − low).
inline double normalised_score(double value, const ScoreRange& r) {
  return (value - r.low) / (r.high - r.low);
}

/// The sweep file's `normalize:` map ({TASK: [LOW, HIGH], ...}) as ranges; origin names the
/// file in errors (a non-list, a non-number, HIGH ≤ LOW).
std::map<std::string, ScoreRange> parse_normalize(const YAML::Node& node,
                                                  const std::string& origin);

}  // namespace maxinfo::experiments
