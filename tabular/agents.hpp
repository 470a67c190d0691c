// Exploration agents for episodic tabular MDPs: Q-learning (ε-greedy), soft Q-learning, MaxInfo
// soft (Dirichlet posterior + information gain), ε-MaxInfo, PSRL and UCBVI (docs/tabular.md).
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "maxinfo/core/option_schema.hpp"
#include "maxinfo/core/options.hpp"
#include "maxinfo/core/registry.hpp"
#include "maxinfo/core/rng.hpp"
#include "maxinfo/core/schedule.hpp"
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

/// The posterior and planner settings shared by the model-based agents.
struct ModelOptions {
  double prior = 0.001;          // Dirichlet concentration per successor state, > 0
  double reward_kappa = 1.0;     // reward prior N(0, reward_noise² / reward_kappa), > 0
  double reward_noise = 0.3;     // reward noise sd the posterior assumes, > 0
  double plan_tolerance = 1e-6;  // soft value iteration stops at this sup-norm step, in (0, 1]
  std::int64_t plan_max_sweeps = 5000;  // >= 1
};

/// Q-learning with ε-greedy actions, ε over episodes.
struct QLearningOptions {
  std::shared_ptr<const core::Schedule> epsilon = core::constant_schedule(0.1);  // in [0, 1]
  double learning_rate = 0.1;                                                    // in (0, 1]
  double initial_q = 0.0;                                                        // finite
};

/// Soft (Boltzmann) Q-learning, π ∝ exp(Q/α), α over episodes.
struct SoftQOptions {
  std::shared_ptr<const core::Schedule> alpha = core::constant_schedule(0.05);  // stays > 0
  double learning_rate = 0.1;                                                   // in (0, 1]
};

/// The MaxInfo soft agent: soft VI on the posterior mean with bonus β I, π ∝ exp((Q + βI)/α);
/// β scheduled over episodes or tuned by dual descent (docs/theory.md §4).
struct MaxInfoSoftOptions {
  double alpha = 0.01;  // >= 0 (0: hard max)
  std::shared_ptr<const core::Schedule> beta = core::constant_schedule(1.0);
  bool beta_auto = false;
  double beta_initial = 1.0, beta_learning_rate = 0.05;  // with beta_auto, > 0
  double polyak = 0.05;                                  // target policy rate, in (0, 1]
  ModelOptions model;
};

/// ε-MaxInfo: w.p. ε_t the policy planned for the information gain alone, else the extrinsic
/// one; ε over steps, each decision held for `hold` steps.
struct EpsMaxInfoOptions {
  double alpha = 0.01;  // >= 0
  std::shared_ptr<const core::Schedule> epsilon = core::linear_schedule(1.0, 0.1, 0.75);
  std::int64_t hold = 1;  // >= 1
  ModelOptions model;
};

/// Posterior sampling (Osband et al. 2013).
struct PsrlOptions {
  ModelOptions model;
};

/// UCBVI-CH style optimism: bonus bonus_scale · H · √(L / n).
struct UcbviOptions {
  double bonus_scale = 0.1;  // >= 0
  double delta = 0.1;        // in (0, 1]
  ModelOptions model;
};

/// An agent from typed options for a context with positive sizes (UsageError otherwise).
std::unique_ptr<Agent> make_agent(const QLearningOptions& options, const AgentContext& context);
/// As above.
std::unique_ptr<Agent> make_agent(const SoftQOptions& options, const AgentContext& context);
/// As above.
std::unique_ptr<Agent> make_agent(const MaxInfoSoftOptions& options, const AgentContext& context);
/// As above.
std::unique_ptr<Agent> make_agent(const EpsMaxInfoOptions& options, const AgentContext& context);
/// As above.
std::unique_ptr<Agent> make_agent(const PsrlOptions& options, const AgentContext& context);
/// As above.
std::unique_ptr<Agent> make_agent(const UcbviOptions& options, const AgentContext& context);

/// The options of each built-in agent, declared once: key, default, what it accepts, one line of
/// doc and the read. The parse, agent_defaults(), --help and `maxinfo list tabular-agents` come
/// from these. A schedule option defaults to ~ (null): the schedule its doc names.
const core::OptionSchema<ModelOptions>& model_options();
/// As above.
const core::OptionSchema<QLearningOptions>& q_learning_options();
/// As above.
const core::OptionSchema<SoftQOptions>& soft_q_options();
/// As above.
const core::OptionSchema<MaxInfoSoftOptions>& maxinfo_soft_options();
/// As above.
const core::OptionSchema<EpsMaxInfoOptions>& eps_maxinfo_options();
/// As above.
const core::OptionSchema<PsrlOptions>& psrl_options();
/// As above.
const core::OptionSchema<UcbviOptions>& ucbvi_options();

/// One registry entry's metadata: name, one-line description, and its parameters (the doc rows
/// of its option schema: key, default, what it accepts, what it does), in parse order.
struct AgentInfo {
  std::string name{}, description{};
  std::vector<core::OptionDoc> options{};
};

/// Every agent, in registry order.
std::vector<AgentInfo> list_agents();

/// {agent name: {param: default}} for the config defaults, from each entry's options; schedule
/// params default to ~ (null), which means the schedule named in the option's doc.
YAML::Node agent_defaults();

/// An agent chosen for a run: its options parsed once, the params that ran (every ~ schedule
/// replaced by the one used, for the run folder's config.yaml), and a maker per run.
struct AgentSpec {
  std::string name;
  YAML::Node resolved;
  std::function<std::unique_ptr<Agent>(const AgentContext&)> make;
};

/// A registry entry: the description and options, and one parse of agent.NAME into a spec (its
/// maker holds the typed options). parse(reader, params) reads with the reader it is given; the
/// built-in agents parse params with their schema (the same keys as info.options).
struct AgentEntry {
  AgentInfo info;
  std::function<AgentSpec(const core::OptionsReader&, const YAML::Node& params)> parse;
};

/// Every agent's entry, the built-in six first, then the registered ones in registration order.
const core::Registry<AgentEntry>& agent_registry();

/// Adds an agent to the registry (at start-up); an empty or taken name, or no parse, throws
/// Error. Returns true, so `static const bool r = register_agent(...)` works.
bool register_agent(AgentEntry entry);

/// Parses agent `name`'s parameter map; an unknown name throws the registry's UsageError
/// ("config key 'agents': unknown agent 'X'; did you mean 'Y'? known: ..."), a bad value one
/// naming agent.NAME.KEY, the value and what is allowed.
AgentSpec parse_agent(const std::string& name, const YAML::Node& params);

/// parse_agent(name, params).make(context).
std::unique_ptr<Agent> make_agent(const std::string& name, const YAML::Node& params,
                                  const AgentContext& context);

}  // namespace maxinfo::tabular
