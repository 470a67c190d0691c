// Exploration agents for episodic tabular MDPs: Q-learning (ε-greedy), soft Q-learning, MaxInfo
// soft (Dirichlet posterior + information gain), ε-MaxInfo, PSRL and UCBVI (docs/tabular.md).
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "maxinfo/core/rng.hpp"
#include "maxinfo/tabular/mdp.hpp"

namespace maxinfo::tabular {

/// What an agent may know before acting: sizes, episode length, run length and its discount.
struct AgentContext {
  Index num_states = 0;
  Index num_actions = 0;
  std::int64_t horizon = 1;
  std::int64_t episodes = 1;
  double gamma = 0.99;
};

/// An agent's mutable learning state; the environment's MDP is never shown to it.
class Agent {
 public:
  virtual ~Agent() = default;
  /// Called before episode `episode` (1-based): model-based agents plan here.
  virtual void begin_episode(std::int64_t episode, core::Rng& rng) = 0;
  /// The action in state s.
  virtual Index act(Index s, core::Rng& rng) = 0;
  /// One transition; `terminal` says the episode ended in `next` (its value is 0).
  virtual void observe(Index s, Index a, double r, Index next, bool terminal) = 0;
  /// The information weight β in use (0 for agents without a bonus), for the tidy CSV.
  virtual double information_weight() const { return 0.0; }
};

/// One registry entry: name, one-line description, and its parameters as YAML with defaults.
struct AgentInfo {
  std::string name, description, defaults_yaml;
};

/// Every agent, in registry order.
std::vector<AgentInfo> list_agents();

/// {agent name: {param: default}} for the config defaults; schedule params default to ~ (null),
/// which means the schedule named in the agent's description.
YAML::Node agent_defaults();

/// Builds an agent from its (merged) parameter map; bad values throw UsageError naming
/// agent.NAME.KEY, the value and what is allowed.
std::unique_ptr<Agent> make_agent(const std::string& name, const YAML::Node& params,
                                  const AgentContext& context);

/// The agent's schedules as resolved from `params` (nulls replaced by the defaults), so that the
/// run folder's config.yaml shows what ran.
YAML::Node resolved_agent_params(const std::string& name, const YAML::Node& params);

}  // namespace maxinfo::tabular
