#include "maxinfo/tabular/experiment.hpp"

#include <cmath>
#include <memory>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/parallel.hpp"

namespace maxinfo::tabular {

EpisodeLog run_episodes(const Environment& env, Agent& agent, std::int64_t episodes,
                        core::Rng& env_rng, core::Rng& agent_rng, std::int64_t stop_after) {
  if (episodes < 1)
    usage_fail("config key 'episodes': expected a positive integer, got '" +
               std::to_string(episodes) + "'");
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

CellStreams cell_streams(std::uint64_t seed, std::uint64_t replicate, std::uint64_t agent_index) {
  return {
      core::make_rng(seed, {replicate, agent_index, core::stream_id(core::StreamPurpose::noise)}),
      core::make_rng(seed, {replicate, agent_index, core::stream_id(core::StreamPurpose::policy)})};
}

EpisodeLog run_cell(const Environment& env, const AgentSpec& agent, std::int64_t episodes,
                    std::uint64_t seed, std::uint64_t replicate, std::uint64_t agent_index) {
  const AgentContext context{env.mdp.num_states, env.mdp.num_actions, env.horizon, episodes,
                             env.mdp.gamma};
  const std::unique_ptr<Agent> a = agent.make(context);
  CellStreams streams = cell_streams(seed, replicate, agent_index);
  return run_episodes(env, *a, episodes, streams.env, streams.agent);
}

std::vector<std::vector<EpisodeLog>> run_experiment(const Environment& env,
                                                    const std::vector<AgentSpec>& agents,
                                                    const ExperimentOptions& options) {
  if (options.episodes < 1)
    usage_fail("config key 'episodes': expected a positive integer, got '" +
               std::to_string(options.episodes) + "'");
  if (options.replicates < 1)
    usage_fail("config key 'replicates': expected a positive integer, got '" +
               std::to_string(options.replicates) + "'");
  const std::size_t n_agents = agents.size();
  const auto replicates = static_cast<std::size_t>(options.replicates);
  std::vector<std::vector<EpisodeLog>> logs(n_agents, std::vector<EpisodeLog>(replicates));
  // Cell i is (replicate i / n_agents, agent i % n_agents): each writes its own slot, so the
  // logs are the same whatever the thread count or order.
  core::parallel_for(n_agents * replicates, options.threads, [&](std::size_t i) {
    const std::size_t ai = i % n_agents, rep = i / n_agents;
    logs[ai][rep] = run_cell(env, agents[ai], options.episodes, options.seed, rep, ai);
    if (options.cell_done) options.cell_done();
  });
  return logs;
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

std::vector<AgentSummary> summarize(const std::vector<std::string>& agents,
                                    const std::vector<std::vector<EpisodeLog>>& logs) {
  if (logs.size() != agents.size() || agents.empty())
    usage_fail("tabular::summarize: one list of logs per agent is needed");
  const std::size_t replicates = logs.front().size();
  const std::size_t episodes = replicates > 0 ? logs.front().front().returns.size() : 0;
  if (replicates == 0 || episodes == 0) usage_fail("tabular::summarize: no episodes to summarise");
  std::vector<AgentSummary> out;
  for (std::size_t ai = 0; ai < agents.size(); ++ai) {
    if (logs[ai].size() != replicates)
      usage_fail("tabular::summarize: agent '" + agents[ai] + "' has another replicate count");
    AgentSummary a;
    a.agent = agents[ai];
    std::vector<std::vector<double>> cum(replicates), cover(replicates);
    std::vector<double> states, solved_at;
    for (std::size_t r = 0; r < replicates; ++r) {
      const EpisodeLog& log = logs[ai][r];
      if (log.returns.size() != episodes || log.states_visited.size() != episodes)
        usage_fail("tabular::summarize: agent '" + agents[ai] + "' has logs of other lengths");
      double c = 0.0;
      for (std::size_t e = 0; e < episodes; ++e) {
        c += log.regrets[e];
        cum[r].push_back(c);
        cover[r].push_back(static_cast<double>(log.states_visited[e]));
      }
      a.final_regret.push_back(c);
      states.push_back(static_cast<double>(log.states_visited.back()));
      if (const std::int64_t fs = first_solved_episode(log.bad); fs > 0)
        solved_at.push_back(static_cast<double>(fs));
    }
    std::vector<double> col(replicates), ccol(replicates);
    for (std::size_t e = 0; e < episodes; ++e) {
      for (std::size_t r = 0; r < replicates; ++r) {
        col[r] = cum[r][e];
        ccol[r] = cover[r][e];
      }
      a.cumulative_regret_mean.push_back(core::mean(col));
      a.cumulative_regret_se.push_back(core::standard_error(col));
      a.states_visited_mean.push_back(core::mean(ccol));
      a.states_visited_se.push_back(core::standard_error(ccol));
    }
    a.final_regret_interval = core::mean_interval(a.final_regret);
    a.states_visited_final_mean = core::mean(states);
    a.first_solved_mean = solved_at.empty() ? std::nan("") : core::mean(solved_at);
    a.solved_fraction = static_cast<double>(solved_at.size()) / static_cast<double>(replicates);
    out.push_back(std::move(a));
  }
  return out;
}

}  // namespace maxinfo::tabular
