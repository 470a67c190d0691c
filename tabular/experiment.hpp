// The episodic interaction loop and the reports built on it: per-episode return, regret and
// state coverage, and bsuite's DeepSea "solved" criterion.
#pragma once

#include <cstdint>
#include <vector>

#include "maxinfo/core/rng.hpp"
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

/// The first episode e (1-based) at which the running fraction of bad episodes drops below 0.9,
/// or 0 if it never does: bsuite's DeepSea learning time.
std::int64_t first_solved_episode(const std::vector<std::uint8_t>& bad);

/// bsuite's criterion: solved iff that episode exists and is below 2^N + 100.
bool deepsea_solved(const std::vector<std::uint8_t>& bad, std::int64_t size);

}  // namespace maxinfo::tabular
