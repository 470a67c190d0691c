#pragma once

// Agents by name (the config's agent.name): sac, maxinfosac, eps-maxinfosac, sac-intrinsic.

#include <c10/core/Device.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "maxinfo/core/schedule.hpp"
#include "maxinfo/core/temperature.hpp"
#include "maxinfo/deep/agents/agent.hpp"
#include "maxinfo/deep/agents/sac.hpp"
#include "maxinfo/deep/nets/ensemble.hpp"

namespace maxinfo::deep {

// What `maxinfo list agents` and the --help text say of an agent.
struct AgentInfo {
  std::string name, description;
  std::vector<std::string> keys;  // the agent.* keys it reads
};

// Builds a parsed agent for an environment's dimensions: (obs_dim, act_dim, device, seed,
// threads) -> the agent. threads >= 2 may train independent learners side by side (results do
// not change).
using AgentMaker = std::function<std::unique_ptr<Agent>(std::int64_t, std::int64_t, c10::Device,
                                                        std::uint64_t, int)>;

// A parsed agent block: the agent's name and a maker holding its typed options.
struct AgentSpec {
  std::string name;
  AgentMaker make;
};

// One registry entry: what the agent is, its own keys' defaults, and one parse of the resolved
// agent block (UsageError naming a bad key) into a maker.
struct AgentEntry {
  AgentInfo info;
  YAML::Node defaults;  // keys only this agent reads, with their defaults (a map), or null
  std::function<AgentMaker(const YAML::Node& agent)> parse;
};

// Adds an agent (call it from a static initialiser of the agent's file); UsageError when the
// name is taken. Returns true, so `const bool registered = register_agent(...)` reads well.
bool register_agent(AgentEntry entry);

// The entry named name, or nullptr.
const AgentEntry* find_agent(const std::string& name);

// Every registered agent: the built-in four first, then in registration order.
std::vector<AgentInfo> agent_infos();

// The agent block's keys with their defaults (the official code's, then each registered
// agent's own keys), as YAML.
YAML::Node agent_defaults();

// Parses the resolved agent block once through its entry (building nothing); UsageError listing
// the known names when agent.name is unknown, or naming the key of a bad value.
AgentSpec parse_agent(const YAML::Node& agent);

// Every option of a built-in agent, typed: what parse_agent_options reads from the agent block
// (only the keys the named agent uses; the others keep these defaults, the official code's).
struct AgentOptions {
  std::string name = "maxinfosac";  // sac | maxinfosac | eps-maxinfosac | sac-intrinsic
  SacSettings sac;                  // every agent's SAC learner(s)
  EnsembleOptions ensemble;         // all but sac: the dynamics ensemble (make_agent sets its dims)
  std::optional<core::DualTemperatureOptions> beta_tuning;  // maxinfosac with beta.tune
  double beta_initial = 1.0;                                // maxinfosac's β at the start, > 0
  double lambda = 1.0;                                      // sac-intrinsic's fixed weight, >= 0
  std::shared_ptr<const core::Schedule> epsilon =
      core::linear_schedule(1.0, 0.1, 0.75);  // eps-maxinfosac, in [0, 1]
  std::int64_t hold_steps = 1;                // eps-maxinfosac's k, >= 1
};

// Parses a built-in agent's resolved block, building nothing; UsageError listing the built-in
// names when agent.name is not one, or naming the key of a bad value.
AgentOptions parse_agent_options(const YAML::Node& agent);

// The built-in agent of parsed options (its ensemble sized to obs_dim, act_dim). threads >= 2
// lets an agent with independent learners (eps-maxinfosac) train them side by side (results do
// not change).
std::unique_ptr<Agent> make_agent(const AgentOptions& options, std::int64_t obs_dim,
                                  std::int64_t act_dim, c10::Device device, std::uint64_t seed,
                                  int threads = 1);

// The spec of typed built-in options, for deep::RunSettings::agent.
AgentSpec agent_spec(AgentOptions options);

// parse_agent(agent).make(obs_dim, act_dim, device, seed, threads): any registered agent.
std::unique_ptr<Agent> make_agent(const YAML::Node& agent, std::int64_t obs_dim,
                                  std::int64_t act_dim, c10::Device device, std::uint64_t seed,
                                  int threads = 1);

// The makers behind make_agent (one file each; options.ensemble already sized).
std::unique_ptr<Agent> make_maxinfosac(const AgentOptions& options, std::int64_t obs_dim,
                                       std::int64_t act_dim, c10::Device device, std::uint64_t seed,
                                       int threads = 1);
std::unique_ptr<Agent> make_eps_maxinfosac(const AgentOptions& options, std::int64_t obs_dim,
                                           std::int64_t act_dim, c10::Device device,
                                           std::uint64_t seed, int threads = 1);
std::unique_ptr<Agent> make_sac_intrinsic(const AgentOptions& options, std::int64_t obs_dim,
                                          std::int64_t act_dim, c10::Device device,
                                          std::uint64_t seed, int threads = 1);

}  // namespace maxinfo::deep
