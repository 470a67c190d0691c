// The episodic interaction loop and the reports built on it: per-episode return, regret and
// state coverage, and bsuite's DeepSea "solved" criterion.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "maxinfo/core/rng.hpp"
#include "maxinfo/core/statistics.hpp"
#include "maxinfo/tabular/agents.hpp"
#include "maxinfo/tabular/environments.hpp"

namespace maxinfo::tabular {

/// One agent's run: one entry per episode.
struct EpisodeLog {
  std::vector<double> returns;               // undiscounted return of the episode
  std::vector<double> regrets;               // env.optimal_return − return
  std::vector<std::uint8_t> bad;             // bsuite's bad episode (a bad action was taken)
  std::vector<std::int64_t> states_visited;  // distinct states seen so far (cumulative)
  std::vector<double> information_weight;    // the agent's β (or ε) at the episode
};

/// Runs `episodes` episodes of `horizon` steps (ending early on a terminal state) from ρ0;
/// `env_rng` drives the dynamics, `agent_rng` the agent. Stops early after episode
/// `stop_after` when positive (the logs are then shorter).
EpisodeLog run_episodes(const Environment& env, Agent& agent, std::int64_t episodes,
                        core::Rng& env_rng, core::Rng& agent_rng, std::int64_t stop_after = 0);

/// The two random streams of cell (replicate, agent index) of a run under the master `seed`:
/// env drives the dynamics, derive_seed(seed, {replicate, agent index, noise}), and agent the
/// agent, derive_seed(seed, {replicate, agent index, policy}) (docs/tabular.md). The one recipe
/// of `maxinfo tabular run`, run_experiment and Python's tabular.run_agent.
struct CellStreams {
  core::Rng env, agent;
};
CellStreams cell_streams(std::uint64_t seed, std::uint64_t replicate, std::uint64_t agent_index);

/// Cell (replicate, agent_index) of a run: a fresh agent from `agent` for env and `episodes`
/// (AgentContext of env's S, A, horizon and γ), run for `episodes` episodes on cell_streams.
EpisodeLog run_cell(const Environment& env, const AgentSpec& agent, std::int64_t episodes,
                    std::uint64_t seed, std::uint64_t replicate, std::uint64_t agent_index);

/// What run_experiment runs: every agent over `replicates` replicates of `episodes` episodes.
struct ExperimentOptions {
  std::int64_t episodes = 1;
  std::int64_t replicates = 1;
  std::uint64_t seed = 0;   // the master seed of cell_streams
  std::size_t threads = 0;  // cells in parallel (0 = all cores); the logs do not depend on it
  /// Called (from the worker threads) once per finished cell, e.g. a progress bar's advance.
  std::function<void()> cell_done;
};

/// Runs run_cell(env, agents[i], episodes, seed, r, i) for every replicate r and agent index i,
/// in parallel; returns logs[i][r]. Episodes or replicates below 1 throw UsageError naming the
/// config key.
std::vector<std::vector<EpisodeLog>> run_experiment(const Environment& env,
                                                    const std::vector<AgentSpec>& agents,
                                                    const ExperimentOptions& options);

/// The first episode e (1-based) at which the running fraction of bad episodes drops below 0.9,
/// or 0 if it never does: bsuite's DeepSea learning time.
std::int64_t first_solved_episode(const std::vector<std::uint8_t>& bad);

/// bsuite's criterion: solved iff that episode exists and is below 2^N + 100.
bool deepsea_solved(const std::vector<std::uint8_t>& bad, std::int64_t size);

/// One agent over its replicates: the per-episode mean ± standard error of the cumulative regret
/// and of the states visited, and the final figures (`maxinfo tabular run`'s summary.csv).
struct AgentSummary {
  /// The agent's label.
  std::string agent;
  std::vector<double> cumulative_regret_mean, cumulative_regret_se;  // per episode 1..E
  std::vector<double> states_visited_mean, states_visited_se;        // per episode 1..E
  std::vector<double> final_regret;  // per replicate: cumulative regret after the last episode
  core::MeanInterval final_regret_interval;  // mean ± t-interval of final_regret
  double states_visited_final_mean = 0.0;    // distinct states seen by the end, over replicates
  double first_solved_mean =
      0.0;                       // first_solved_episode over the replicates that solved (NaN: none)
  double solved_fraction = 0.0;  // replicates with a first_solved_episode
};

/// Summaries of logs[agent][replicate] (every agent the same number of replicates, every log the
/// same number of episodes; UsageError otherwise), in the order of `agents`.
std::vector<AgentSummary> summarize(const std::vector<std::string>& agents,
                                    const std::vector<std::vector<EpisodeLog>>& logs);

}  // namespace maxinfo::tabular
