#pragma once

// The environment loop of `maxinfo deep train` (CleanRL's loop, Acme's pieces): one env step,
// one replay add, one agent update per step; deterministic evaluation every eval.every steps on
// a separately seeded environment; train.csv / eval.csv / episodes.csv (and states.csv on the
// pendulum tasks) in the run folder; atomic checkpoints; resume.
//
// Checkpoints are written at the end of the first training episode that finishes at or after
// each multiple of checkpoint_every steps, so the environment itself never has to be saved: a
// resumed run starts the next episode exactly as the uninterrupted run would.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "maxinfo/core/config.hpp"

namespace maxinfo::deep {

// Every key of a deep run's config with its default.
YAML::Node deep_defaults();

// Whether the task's registry entry logs the pendulum's (θ, θ̇) to states.csv for coverage.
bool logs_pendulum_states(const std::string& env_name);

// One evaluation: the deterministic policy's return on each of M episodes.
struct EvalResult {
  // The agent step count at which the policy was evaluated.
  std::int64_t step = 0;
  // The undiscounted return of each episode, in episode order.
  std::vector<double> returns;
};

// What a finished (or stopped) train() call reports.
struct TrainSummary {
  std::int64_t steps_done = 0;    // agent steps completed
  std::vector<EvalResult> evals;  // every evaluation of this call (resumed runs: the new ones)
  double steps_per_second = 0.0;  // over this call
  std::string last_checkpoint;    // the checkpoint file, empty if none was written
};

// Hooks for callers and tests.
struct TrainHooks {
  // Called after every agent step with the step count; return false to stop at once (as a kill
  // would: no checkpoint is written on the way out).
  std::function<bool(std::int64_t)> keep_going;
  // Called after every evaluation; return false to stop the run there (e.g. a target reached).
  std::function<bool(const EvalResult&)> after_eval;
  bool quiet = false;  // no progress bar
  int threads = 1;  // compute threads for the agent's independent learners (results do not change)
};

// Reads and checks the loop's settings of cfg (ranges, the memory one update would need);
// bad values throw UsageError, so the CLI can refuse them before a run folder exists.
void check_run_settings(const core::Config& cfg);

// Every check a run of cfg passes before a run folder exists: the product path (MAXINFO_SGEMM),
// the run settings, the environment and its model file, the device and every agent option
// (parsed, no network built). Bad values throw UsageError naming the key.
void check_config(const core::Config& cfg);

// Trains the agent of cfg into folder (a fresh run folder holding config.yaml). With resume, the
// folder's checkpoint is loaded and the logs are cut back to its step first.
TrainSummary train(const core::Config& cfg, const std::filesystem::path& folder, bool resume,
                   const TrainHooks& hooks = {});

// Evaluates the checkpoint in folder over episodes episodes (seeded from seed) and returns
// the returns.
EvalResult evaluate_checkpoint(const std::filesystem::path& folder, std::int64_t episodes,
                               std::uint64_t seed);

}  // namespace maxinfo::deep
