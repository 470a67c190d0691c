#include "maxinfo/tabular/experiment.hpp"

#include <cmath>

#include "maxinfo/core/error.hpp"

namespace maxinfo::tabular {

EpisodeLog run_episodes(const Environment& env, Agent& agent, std::int64_t episodes,
                        core::Rng& env_rng, core::Rng& agent_rng, std::int64_t stop_after) {
  if (episodes < 1)
    usage_fail("config key 'episodes': must be >= 1, got " + std::to_string(episodes));
  const SparseMdp& m = env.mdp;
  EpisodeLog log;
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(m.num_states), 0);
  std::int64_t distinct = 0;
  for (std::int64_t e = 1; e <= episodes; ++e) {
    agent.begin_episode(e, agent_rng);
    Index s = sample_initial_state(m, env_rng);
    double ret = 0.0;
    bool bad = false;
    for (std::int64_t t = 0; t < env.horizon; ++t) {
      if (!seen[static_cast<std::size_t>(s)]) {
        seen[static_cast<std::size_t>(s)] = 1;
        ++distinct;
      }
      const Index a = agent.act(s, agent_rng);
      if (a < 0 || a >= m.num_actions)
        fail("agent returned action " + std::to_string(a) + " outside [0, A)");
      const double r = m.reward(s, a);
      bad = bad || env.bad_action[static_cast<std::size_t>(m.row(s, a))] != 0;
      const Index next = sample_next_state(m, s, a, env_rng);
      const bool terminal = env.terminal[static_cast<std::size_t>(next)] != 0;
      agent.observe(s, a, r, next, terminal);
      ret += r;
      s = next;
      if (terminal) break;
    }
    log.returns.push_back(ret);
    log.regrets.push_back(env.optimal_return - ret);
    log.bad.push_back(bad ? 1 : 0);
    log.states_visited.push_back(distinct);
    log.information_weight.push_back(agent.information_weight());
    if (stop_after > 0 && e >= stop_after) break;
  }
  return log;
}

std::int64_t first_solved_episode(const std::vector<std::uint8_t>& bad) {
  std::int64_t total = 0;
  for (std::size_t i = 0; i < bad.size(); ++i) {
    total += bad[i];
    if (static_cast<double>(total) < 0.9 * static_cast<double>(i + 1))
      return static_cast<std::int64_t>(i + 1);
  }
  return 0;
}

bool deepsea_solved(const std::vector<std::uint8_t>& bad, std::int64_t size) {
  const std::int64_t e = first_solved_episode(bad);
  return e > 0 && static_cast<double>(e) <
                      std::ldexp(1.0, static_cast<int>(std::min<std::int64_t>(size, 1000))) + 100.0;
}

}  // namespace maxinfo::tabular
