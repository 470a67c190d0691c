#pragma once

// Agents by name (the config's agent.name): sac, maxinfosac, eps-maxinfosac, sac-intrinsic.

#include <c10/core/Device.h>

#include <cstdint>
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

// One registry entry, for `maxinfo list agents` and the --help text.
struct AgentInfo {
  std::string name, description;
  std::vector<std::string> keys;  // the agent.* keys it reads
};

// Every agent, in a fixed order.
const std::vector<AgentInfo>& agent_infos();

// The agent block's keys with their defaults (the official code's), as YAML.
YAML::Node agent_defaults();

// Every option of an agent, typed: what parse_agent_options reads from the agent block (only
// the keys the named agent uses; the others keep these defaults, the official code's).
struct AgentOptions {
  std::string name = "maxinfosac";  // sac | maxinfosac | eps-maxinfosac | sac-intrinsic
  SacSettings sac;                  // every agent's SAC learner(s)
  EnsembleOptions ensemble;         // all but sac: the dynamics ensemble (obs_dim, act_dim set)
  std::optional<core::DualTemperatureOptions> beta_tuning;  // maxinfosac with beta.tune
  double beta_initial = 1.0;                                // maxinfosac's β at the start, > 0
  double lambda = 1.0;                                      // sac-intrinsic's fixed weight, >= 0
  std::shared_ptr<const core::Schedule> epsilon =
      core::linear_schedule(1.0, 0.1, 0.75);  // eps-maxinfosac, in [0, 1]
  std::int64_t hold_steps = 1;                // eps-maxinfosac's k, >= 1
};

// Parses the resolved agent block once, building nothing; UsageError listing the known names
// when agent.name is unknown, or naming the key of a bad value.
AgentOptions parse_agent_options(const YAML::Node& agent, std::int64_t obs_dim,
                                 std::int64_t act_dim);

// The agent of parsed options. threads >= 2 lets an agent with independent learners
// (eps-maxinfosac) train them side by side (results do not change).
std::unique_ptr<Agent> make_agent(const AgentOptions& options, std::int64_t obs_dim,
                                  std::int64_t act_dim, c10::Device device, std::uint64_t seed,
                                  int threads = 1);

// make_agent(parse_agent_options(agent, obs_dim, act_dim), ...).
std::unique_ptr<Agent> make_agent(const YAML::Node& agent, std::int64_t obs_dim,
                                  std::int64_t act_dim, c10::Device device, std::uint64_t seed,
                                  int threads = 1);

// The makers behind make_agent (one file each).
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
