#pragma once

// Agents by name (the config's agent.name): sac, maxinfosac, eps-maxinfosac, sac-intrinsic.

#include <c10/core/Device.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "maxinfo/deep/agents/agent.hpp"

namespace maxinfo::deep {

// One registry entry, for `maxinfo list agents` and the --help text.
struct AgentInfo {
  std::string name, description;
  std::vector<std::string> keys;  // the agent.* keys it reads
};

// Every agent, in a fixed order.
const std::vector<AgentInfo>& agent_infos();

// The agent block's keys with their defaults (the official code's), as YAML.
YAML::Node agent_defaults();

// The agent named agent["name"] from the resolved agent block; UsageError listing the known
// names when it is unknown, or naming the key of a bad value. threads >= 2 lets an agent with
// independent learners (eps-maxinfosac) train them side by side (results do not change).
std::unique_ptr<Agent> make_agent(const YAML::Node& agent, std::int64_t obs_dim,
                                  std::int64_t act_dim, c10::Device device, std::uint64_t seed,
                                  int threads = 1);

// The makers behind make_agent (one file each).
std::unique_ptr<Agent> make_maxinfosac(const YAML::Node& agent, std::int64_t obs_dim,
                                       std::int64_t act_dim, c10::Device device, std::uint64_t seed,
                                       int threads = 1);
std::unique_ptr<Agent> make_eps_maxinfosac(const YAML::Node& agent, std::int64_t obs_dim,
                                           std::int64_t act_dim, c10::Device device,
                                           std::uint64_t seed, int threads = 1);
std::unique_ptr<Agent> make_sac_intrinsic(const YAML::Node& agent, std::int64_t obs_dim,
                                          std::int64_t act_dim, c10::Device device,
                                          std::uint64_t seed, int threads = 1);

}  // namespace maxinfo::deep
