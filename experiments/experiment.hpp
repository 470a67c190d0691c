// An experiment that `maxinfo compare` can run many variants of: its config defaults, and a
// run that writes a folder and returns each method's curve and final score.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "maxinfo/core/config.hpp"
#include "maxinfo/core/run_folder.hpp"

namespace maxinfo::experiments {

/// How a run is executed (not part of its results): threads, quietness, a progress label.
struct RunContext {
  std::size_t threads = 0;  // 0 = every hardware thread
  bool quiet = false;
  std::string label;  // prefix for progress lines, e.g. "variant 2/6"
};

/// One method's (policy's, agent's) mean curve with its standard error, for a combined plot.
struct MethodCurve {
  std::string method;
  std::vector<double> x, mean, se;
};

/// One method's final score over replicates (e.g. R_T), with its standard error and 95% interval.
struct MethodScore {
  std::string method;
  double mean = 0.0, se = 0.0, lower = 0.0, upper = 0.0;
  std::size_t replicates = 0;
  /// Per-replicate values by name ("R_T", "simple_regret", ...), replicate r of every method
  /// on the same problem draw, so methods can be compared paired (sweep collect's paired.csv).
  std::map<std::string, std::vector<double>> per_replicate;
};

/// What a run returns to compare: curves for one plot and scores for the ranking (lower is better).
struct ExperimentOutput {
  std::string x_label;            // e.g. "t" or "episode"
  std::string y_label;            // e.g. "cumulative regret R_t"
  std::string metric_name;        // e.g. "R_T"
  bool higher_is_better = false;  // e.g. a final return (the ranking then sorts descending)
  std::vector<MethodCurve> curves;
  std::vector<MethodScore> scores;
};

/// A registered experiment kind ("bandit", "tabular").
struct Experiment {
  std::string name;
  std::string description;
  std::function<YAML::Node()> defaults;  // every key the config accepts, with its default
  /// Runs the resolved config into an existing, empty folder (writes config.yaml, CSVs, plots).
  std::function<ExperimentOutput(const core::Config&, const core::RunFolder&, const RunContext&)>
      run;
  /// If set, compare calls it as soon as it picks this experiment, before it writes anything:
  /// the `maxinfo` binary, built without libtorch, re-runs the command in maxinfo-deep there.
  std::function<void()> handoff;
  /// If set, continues an interrupted run in dir from its checkpoint (deep training); a sweep
  /// cell without one reruns from the start.
  std::function<ExperimentOutput(const std::filesystem::path& dir, const RunContext&)> resume;
  /// If set, the CPU seconds one run of cfg is estimated to take (rates measured on the
  /// reference machine, docs/performance.md); sweep plan sums them.
  std::function<double(const core::Config&)> estimate_cpu_seconds;
};

/// The experiments compare knows, passed from main (no global registry).
using ExperimentRegistry = std::vector<Experiment>;

}  // namespace maxinfo::experiments
