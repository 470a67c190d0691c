#pragma once

// ε-MaxInfoSAC's options and registry entry (the agent itself: eps_maxinfosac.cpp).

#include <cstdint>
#include <memory>

#include <yaml-cpp/yaml.h>

#include "maxinfo/core/schedule.hpp"
#include "maxinfo/deep/agents/bonus.hpp"
#include "maxinfo/deep/agents/registry.hpp"
#include "maxinfo/deep/agents/sac.hpp"

namespace maxinfo::deep {

// Every option of eps-maxinfosac; the defaults are the official torch code's (agent.* keys in
// brackets).
struct EpsMaxInfoSacOptions {
  SacSettings sac;  // both SAC learners [hidden, learning_rate, gamma, tau, alpha, ...]
  BonusSpec bonus = information_gain_bonus();  // the intrinsic reward u [bonus and its keys]
  // The probability of an explore block at step t, in [0, 1] [epsilon]: 1 → 0.1 over 75% of
  // training.
  std::shared_ptr<const core::Schedule> epsilon = core::linear_schedule(1.0, 0.1, 0.75);
  std::int64_t hold_steps = 1;  // env steps each explore decision is held (k), >= 1 [hold_steps]
};

// eps-maxinfosac's own keys of the agent block, declared once: SAC's, epsilon, hold_steps (the
// bonus's keys are the bonus's: bonus_options()).
const core::OptionSchema<EpsMaxInfoSacOptions>& eps_maxinfosac_options();

// Reads eps-maxinfosac's keys and its bonus from the resolved agent block; UsageError naming a
// bad key.
EpsMaxInfoSacOptions parse_eps_maxinfosac_options(const YAML::Node& agent);

// ε-MaxInfoSAC of typed options as a spec, for deep::RunSettings::agent (built in code).
AgentSpec agent_spec(EpsMaxInfoSacOptions options);

// eps-maxinfosac's registry entry (registry.cpp lists it among the built-ins).
AgentEntry eps_maxinfosac_entry();

}  // namespace maxinfo::deep
