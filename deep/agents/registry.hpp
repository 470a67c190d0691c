#pragma once

// Agents by name (the config's agent.name), on one core::Registry. Each agent's file holds its
// entry: what it is, the keys it reads with their defaults, and its own parse into a maker; the
// built-in ten (sac.cpp, maxinfosac.cpp, …, maxinfooac.cpp) are listed in registry.cpp's table,
// any other agent registers itself with register_agent. Nothing outside an
// entry looks at an agent's name.

#include <c10/core/Device.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "maxinfo/core/option_schema.hpp"
#include "maxinfo/deep/agents/agent.hpp"

namespace maxinfo::deep {

// What `maxinfo list agents` and the --help text say of an agent.
struct AgentInfo {
  std::string name{}, description{};
  std::vector<std::string> keys{};  // the agent.* keys it reads
  // Agent steps per second on one core (docs/deep.md), for a sweep's CPU-time estimate; the
  // ensemble agents' rate unless an entry knows better.
  double steps_per_second = 28.0;
  // Gradient updates per agent step when agent.updates_per_step is ~ (the agent's own
  // update-to-data ratio).
  std::int64_t updates_per_step = 1;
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
  // Gradient updates per agent step (the update-to-data ratio), >= 1.
  std::int64_t updates_per_step = 1;
};

// One registry entry: what the agent is, the options it reads, and one parse of the resolved
// agent block (UsageError naming a bad key) into a maker.
struct AgentEntry {
  AgentInfo info;  // its keys are filled in from options on registration
  // Whether it reads agent.bonus (deep/agents/bonus.hpp) and the bonuses' keys; an agent that
  // does not refuses a bonus set in its block.
  bool takes_bonus = false;
  // The agent.* options it reads: its core::OptionSchema's docs(), the schema its parse uses. A
  // key another agent registered first (the SAC keys, ensemble) keeps that agent's default and
  // doc in agent_defaults() and agent_options().
  std::vector<core::OptionDoc> options{};
  std::function<AgentMaker(const YAML::Node& agent)> parse{};
};

// Adds an agent (call it from a static initialiser of the agent's file:
// `const bool registered = register_agent({.info = {...}, .options = ..., .parse = ...});`).
// Error (a program's mistake) when the name is empty or taken, parse is empty or an option is
// declared both as a value and as a map. Returns true.
bool register_agent(AgentEntry entry);

// The entry named name, or nullptr.
const AgentEntry* find_agent(const std::string& name);

// Every registered agent: the built-ins first, then in registration order.
std::vector<AgentInfo> agent_infos();

// Every agent.* option once: name (maxinfosac), updates_per_step (~: the agent's own), then every
// registered agent's options in
// registration order, the first declaration of a key kept, then bonus_options() when an agent
// takes a bonus.
std::vector<core::OptionDoc> agent_options();

// The agent block's keys with their defaults (core::defaults_of(agent_options())), as YAML.
YAML::Node agent_defaults();

// Parses the resolved agent block once through its entry (building nothing); UsageError
// "config key 'agent.name': unknown agent ..." (the Registry's wording) when agent.name is
// unknown, "config key 'agent.bonus': ..." when a bonus is set for an agent that takes none, or
// naming the key of a bad value.
AgentSpec parse_agent(const YAML::Node& agent);

// parse_agent(agent).make(obs_dim, act_dim, device, seed, threads): any registered agent.
std::unique_ptr<Agent> make_agent(const YAML::Node& agent, std::int64_t obs_dim,
                                  std::int64_t act_dim, c10::Device device, std::uint64_t seed,
                                  int threads = 1);

}  // namespace maxinfo::deep
