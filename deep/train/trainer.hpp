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
#include "maxinfo/deep/agents/maxinfosac.hpp"
#include "maxinfo/deep/agents/registry.hpp"
#include "maxinfo/deep/render/episode_recorder.hpp"

namespace maxinfo::deep {

struct RunSettings;

// The loop's keys of a deep run's config, declared once (seed, device, env.*, steps, replay,
// eval.*, logging, checkpoints); parse_run_settings reads them through it.
const core::OptionSchema<RunSettings>& run_options();

// The run's keys of a deep config as doc rows, dotted from its root: experiment, run_options()
// and replicates (`maxinfo list keys deep`; the agent block's are agent_options()).
std::vector<core::OptionDoc> deep_run_keys();

// Every key of a deep run's config with its default: deep_run_keys(), then the agent block
// (agent_defaults()).
YAML::Node deep_defaults();

// Whether the task's registry entry logs the pendulum's (θ, θ̇) to states.csv for coverage.
bool logs_pendulum_states(const std::string& env_name);

// One evaluation: the deterministic policy's return on each of M episodes.
struct EvalResult {
  // The agent step count at which the policy was evaluated.
  std::int64_t step = 0;
  // The undiscounted return of each episode, in episode order.
  std::vector<double> returns;
  // The videos recorded of it (deep eval --video, eval.video_every), in episode order.
  std::vector<std::filesystem::path> videos;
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

// Every setting of one run, parsed (deep_defaults() gives the same defaults as YAML).
struct RunSettings {
  std::uint64_t seed = 0;                     // master seed: networks, replay, episodes, evaluation
  std::string device = "cpu";                 // cpu | cuda | cuda:N
  std::string env_name = "pendulum-swingup";  // a registered task
  std::string env_model;                      // a user MJCF replacing the task's, or empty
  int action_repeat = 2;             // env steps per agent step (the task's default resolved)
  double action_cost = 0.0;          // r -= action_cost ||a||_2 per physics step, >= 0
  std::int64_t steps = 50000;        // agent steps, >= 1
  std::int64_t batch_size = 256;     // transitions per update, >= 1
  std::int64_t buffer_size = 50000;  // replay capacity, 1 <= buffer_size <= steps
  std::int64_t random_steps = 0;     // uniform random actions first, >= 0
  std::int64_t eval_every = 10000;   // agent steps between evaluations, >= 1
  std::int64_t eval_episodes = 5;    // deterministic episodes per evaluation, >= 1
  std::int64_t video_every = 0;      // record the first episode of every N-th evaluation; 0: never
  RecordingSettings video;           // eval.video_size and eval.video_camera
  std::int64_t log_every = 1000;     // agent steps between train.csv rows, >= 1
  std::int64_t checkpoint_every = 10000;  // checkpoint at the first episode end past each multiple
  AgentSpec agent = agent_spec(MaxInfoSacOptions{});  // the parsed agent (parse_agent, agent_spec)
  // The resolved config as sorted "key: value" lines without steps: what a resumed checkpoint
  // must have been written with. Empty: not checked (settings built in code).
  std::string identity;
};

// Parses and checks every setting of cfg once, before a run folder exists: the product path
// (MAXINFO_SGEMM), the loop's ranges and the memory one update would need, the environment and
// its model file, the device, and the agent block through its registry entry (no network is
// built). Bad values throw UsageError naming the key.
RunSettings parse_run_settings(const core::Config& cfg);

// Trains the agent of settings into folder (a fresh run folder; the caller writes config.yaml).
// With resume, the folder's checkpoint is loaded (refused unless written with the same identity)
// and the logs are cut back to its step first.
TrainSummary train(const RunSettings& settings, const std::filesystem::path& folder, bool resume,
                   const TrainHooks& hooks = {});

// Evaluates the checkpoint in folder (a run of settings) over episodes episodes seeded from
// seed, and returns the returns. With video_folder, every episode is also recorded, as
// video_folder/episode-E.mp4 (or the PNG frames of episode-E/), with the settings in `video`.
EvalResult evaluate_checkpoint(const RunSettings& settings, const std::filesystem::path& folder,
                               std::int64_t episodes, std::uint64_t seed,
                               const std::filesystem::path& video_folder = {},
                               const RecordingSettings& video = {});

}  // namespace maxinfo::deep
