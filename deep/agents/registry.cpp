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

// Whether an entry brings keys of its own (a null or undefined node brings none).
bool has_defaults(const AgentEntry& e) {
  return e.defaults.IsDefined() && !e.defaults.IsNull();
}

// The checks core::Registry does not know: a parse, and defaults that are keys.
AgentEntry checked(AgentEntry entry) {
  if (!entry.parse) fail("registering an agent: '" + entry.info.name + "' has no parse");
  if (has_defaults(entry) && !entry.defaults.IsMap())
    fail("registering an agent: '" + entry.info.name + "': defaults must be a map of keys");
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

YAML::Node join_defaults(const std::vector<YAML::Node>& parts) {
  YAML::Node out(YAML::NodeType::Map);
  for (const YAML::Node& part : parts)
    for (const auto& kv : part) {
      const std::string key = kv.first.Scalar();
      if (!out[key]) out[key] = YAML::Clone(kv.second);
    }
  return out;
}

std::vector<std::string> keys_of(const YAML::Node& defaults) {
  std::vector<std::string> keys;
  for (const auto& kv : defaults) keys.push_back(kv.first.Scalar());
  return keys;
}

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

YAML::Node agent_defaults() {
  std::vector<YAML::Node> parts = {YAML::Load("name: maxinfosac")};  // the official code's agent
  for (const AgentEntry& e : registry().entries())
    if (has_defaults(e)) parts.push_back(e.defaults);
  return join_defaults(parts);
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
