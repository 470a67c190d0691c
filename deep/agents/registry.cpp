#include "maxinfo/deep/agents/registry.hpp"

#include <utility>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/registry.hpp"
#include "maxinfo/deep/agents/eps_maxinfosac.hpp"
#include "maxinfo/deep/agents/maxinfosac.hpp"
#include "maxinfo/deep/agents/sac.hpp"
#include "maxinfo/deep/agents/sac_intrinsic.hpp"

namespace maxinfo::deep {

namespace {

// The checks core::Registry does not know: a parse, and options that make one map of defaults;
// the entry's keys come from its options.
AgentEntry checked(AgentEntry entry) {
  if (!entry.parse) fail("registering an agent: '" + entry.info.name + "' has no parse");
  try {
    core::defaults_of(entry.options);
  } catch (const Error& e) {
    fail("registering an agent: '" + entry.info.name + "': " + e.what());
  }
  entry.info.keys = core::top_level_keys(entry.options);
  return entry;
}

// Every agent; a function-local static, so registrations from other files' static initialisers
// find it built whatever the initialisation order. The built-ins come from their own files, in
// the order `maxinfo list agents` shows them.
core::Registry<AgentEntry>& registry() {
  static core::Registry<AgentEntry> r(
      "agent", [](const AgentEntry& e) -> const std::string& { return e.info.name; },
      {checked(sac_entry()), checked(maxinfosac_entry()), checked(eps_maxinfosac_entry()),
       checked(sac_intrinsic_entry())});
  return r;
}

}  // namespace

bool register_agent(AgentEntry entry) {
  registry().add(checked(std::move(entry)));
  return true;
}

const AgentEntry* find_agent(const std::string& name) {
  return registry().find(name);
}

std::vector<AgentInfo> agent_infos() {
  std::vector<AgentInfo> infos;
  for (const AgentEntry& e : registry().entries()) infos.push_back(e.info);
  return infos;
}

std::vector<core::OptionDoc> agent_options() {
  std::vector<core::OptionDoc> all = {{.key = "name",
                                       .accepts = "a registered agent (maxinfo list agents)",
                                       .default_yaml = "maxinfosac",  // the official code's agent
                                       .doc = "the agent to train"}};
  for (const AgentEntry& e : registry().entries()) all = core::join_options(all, e.options);
  return all;
}

YAML::Node agent_defaults() {
  return core::defaults_of(agent_options());
}

AgentSpec parse_agent(const YAML::Node& agent) {
  const std::string name = agent["name"].as<std::string>();
  const AgentEntry& entry = registry().get(name, "config key 'agent.name': ");
  return {name, entry.parse(agent)};
}

std::unique_ptr<Agent> make_agent(const YAML::Node& agent, std::int64_t obs_dim,
                                  std::int64_t act_dim, c10::Device device, std::uint64_t seed,
                                  int threads) {
  return parse_agent(agent).make(obs_dim, act_dim, device, seed, threads);
}

}  // namespace maxinfo::deep
