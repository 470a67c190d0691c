#pragma once

// sac-intrinsic's options and registry entry (the agent itself: sac_intrinsic.cpp).

#include <yaml-cpp/yaml.h>

#include "maxinfo/deep/agents/bonus.hpp"
#include "maxinfo/deep/agents/registry.hpp"
#include "maxinfo/deep/agents/sac.hpp"

namespace maxinfo::deep {

// Every option of sac-intrinsic; the defaults are maxinfosac's with β fixed (agent.* keys in
// brackets).
struct SacIntrinsicOptions {
  SacSettings sac;  // the SAC learner [hidden, learning_rate, gamma, tau, alpha, ...]
  BonusSpec bonus = information_gain_bonus();  // the exploration bonus u [bonus and its keys]
  double lambda = 1.0;                         // the fixed bonus weight, >= 0 [lambda]
};

// sac-intrinsic's own keys of the agent block, declared once: SAC's and lambda (the bonus's keys
// are the bonus's: bonus_options()).
const core::OptionSchema<SacIntrinsicOptions>& sac_intrinsic_options();

// Reads sac-intrinsic's keys and its bonus from the resolved agent block; UsageError naming a
// bad key.
SacIntrinsicOptions parse_sac_intrinsic_options(const YAML::Node& agent);

// sac-intrinsic of typed options as a spec, for deep::RunSettings::agent (built in code).
AgentSpec agent_spec(SacIntrinsicOptions options);

// sac-intrinsic's registry entry (registry.cpp lists it among the built-ins).
AgentEntry sac_intrinsic_entry();

}  // namespace maxinfo::deep
