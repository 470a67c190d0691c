#include "maxinfo/deep/agents/registry.hpp"

#include <algorithm>
#include <utility>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/options.hpp"
#include "maxinfo/core/registry.hpp"
#include "maxinfo/deep/agents/bonus.hpp"
#include "maxinfo/deep/agents/eps_maxinfosac.hpp"
#include "maxinfo/deep/agents/maxinfosac.hpp"
#include "maxinfo/deep/agents/sac.hpp"
#include "maxinfo/deep/agents/sac_intrinsic.hpp"

namespace maxinfo::deep {

// The built-ins beyond the first four, each in its own file (no header: the table below is their
// one caller).
AgentEntry redq_entry();
AgentEntry maxinforedq_entry();
AgentEntry droq_entry();
AgentEntry maxinfodroq_entry();
AgentEntry oac_entry();
AgentEntry maxinfooac_entry();

namespace {

// core::checked_entry with this registry's noun.
AgentEntry checked(AgentEntry entry) {
  return core::checked_entry(std::move(entry), "agent");
}

// The keys an agent reads: its own, then, when it takes a bonus, the bonuses' (live, so a bonus
// registered later is listed too).
std::vector<std::string> keys_of(const AgentEntry& e) {
  std::vector<std::string> keys = {"updates_per_step"};
  keys.insert(keys.end(), e.info.keys.begin(), e.info.keys.end());
  if (e.takes_bonus)
    for (const std::string& k : core::top_level_keys(bonus_options()))
      if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
  return keys;
}

// The agents that take a bonus, for the refusal of one that does not.
std::string bonus_takers(const core::Registry<AgentEntry>& r) {
  std::string names;
  for (const AgentEntry& e : r.entries())
    if (e.takes_bonus) names += (names.empty() ? "" : ", ") + e.info.name;
  return names;
}

// Every agent; a function-local static, so registrations from other files' static initialisers
// find it built whatever the initialisation order. The built-ins come from their own files, in
// the order `maxinfo list agents` shows them.
core::Registry<AgentEntry>& registry() {
  static core::Registry<AgentEntry> r(
      "agent", [](const AgentEntry& e) -> const std::string& { return e.info.name; },
      {checked(sac_entry()), checked(maxinfosac_entry()), checked(eps_maxinfosac_entry()),
       checked(sac_intrinsic_entry()), checked(redq_entry()), checked(maxinforedq_entry()),
       checked(droq_entry()), checked(maxinfodroq_entry()), checked(oac_entry()),
       checked(maxinfooac_entry())});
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
  for (const AgentEntry& e : registry().entries()) {
    infos.push_back(e.info);
    infos.back().keys = keys_of(e);
  }
  return infos;
}

std::vector<core::OptionDoc> agent_options() {
  std::vector<core::OptionDoc> all = {
      {.key = "name",
       .accepts = "a registered agent (maxinfo list agents)",
       .default_yaml = "maxinfosac",  // the official code's agent
       .doc = "the agent to train"},
      {.key = "updates_per_step",
       .accepts = "a positive integer, or ~",
       .default_yaml = "~",
       .doc = "gradient updates per agent step (the update-to-data "
              "ratio); ~ is the agent's own (maxinfo list agents)"}};
  bool bonus = false;
  for (const AgentEntry& e : registry().entries()) {
    all = core::join_options(all, e.options);
    bonus = bonus || e.takes_bonus;
  }
  return bonus ? core::join_options(all, bonus_options()) : all;
}

YAML::Node agent_defaults() {
  return core::defaults_of(agent_options());
}

AgentSpec parse_agent(const YAML::Node& agent) {
  const std::string name = agent["name"].as<std::string>();
  const AgentEntry& entry = registry().get(name, "config key 'agent.name': ");
  const YAML::Node bonus = agent["bonus"];
  if (!entry.takes_bonus && bonus && !bonus.IsNull())
    throw UsageError(
        "config key 'agent.bonus': agent '" + name + "' takes no exploration bonus, got '" +
        (bonus.IsScalar() ? bonus.Scalar() : std::string("a ") + (bonus.IsMap() ? "map" : "list")) +
        "'; the agents that take one: " + bonus_takers(registry()));
  const core::OptionsReader r(agent, "agent");
  const std::int64_t updates =
      r.has("updates_per_step") ? r.integer("updates_per_step", 1) : entry.info.updates_per_step;
  return {name, entry.parse(agent), updates};
}

std::unique_ptr<Agent> make_agent(const YAML::Node& agent, std::int64_t obs_dim,
                                  std::int64_t act_dim, c10::Device device, std::uint64_t seed,
                                  int threads) {
  return parse_agent(agent).make(obs_dim, act_dim, device, seed, threads);
}

}  // namespace maxinfo::deep
