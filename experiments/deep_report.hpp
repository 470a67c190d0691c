// The deep runs' report: learning curves (mean ± standard error over seeds), the temperature
// curves (α, β or λ, ε) and, on the pendulum tasks, the (θ, θ̇) coverage picture of the paper's
// Fig. 4 with the fraction of a 30×30 grid visited.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "experiments/experiment.hpp"
#include "maxinfo/core/run_folder.hpp"

namespace maxinfo::experiments {

/// One `maxinfo deep train` folder: where it is and what its config.yaml says.
struct DeepRun {
  std::filesystem::path dir;
  std::string agent, env;
  std::uint64_t seed = 0;
  std::int64_t steps = 0;
};

/// Reads dir/config.yaml; UsageError when dir is not a deep run folder.
DeepRun read_deep_run(const std::filesystem::path& dir);

/// Whether dir holds a deep run (config.yaml with experiment: deep and an eval.csv).
bool is_deep_run(const std::filesystem::path& dir);

/// Per-agent learning curves over runs: at every evaluation step all runs share, the mean over
/// seeds of each run's mean evaluation return, with the standard error over seeds (over
/// evaluation episodes when an agent has one seed).
std::vector<MethodCurve> learning_curves(const std::vector<DeepRun>& runs);

/// Fraction of the 30×30 grid over θ ∈ [−π, π), θ̇ ∈ [−8, 8) visited by a pendulum run's
/// training states up to each logged step (states outside the box count in no cell); rows
/// (step, fraction) every `every` steps.
std::vector<std::pair<std::int64_t, double>> coverage_fraction(const std::filesystem::path& dir,
                                                               std::int64_t every);

/// Writes learning_curve.{csv,dat,png,svg} for runs into out, plus temperatures.* from the first
/// run of each agent and, when runs are pendulum tasks, coverage.* (scatter by training phase
/// and visited fraction).
void render_deep_plots(const core::RunFolder& out, const std::vector<DeepRun>& runs);

}  // namespace maxinfo::experiments
