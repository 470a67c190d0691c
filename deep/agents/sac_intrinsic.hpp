#pragma once

// sac-intrinsic's options and registry entry (the agent itself: sac_intrinsic.cpp).

#include <yaml-cpp/yaml.h>

#include "maxinfo/deep/agents/registry.hpp"
#include "maxinfo/deep/agents/sac.hpp"
#include "maxinfo/deep/nets/ensemble.hpp"

namespace maxinfo::deep {

// Every option of sac-intrinsic; the defaults are maxinfosac's with β fixed (agent.* keys in
// brackets).
struct SacIntrinsicOptions {
  SacSettings sac;           // the SAC learner [hidden, learning_rate, gamma, tau, alpha, ...]
  EnsembleOptions ensemble;  // the dynamics ensemble [ensemble]; the maker sets its dims
  double lambda = 1.0;       // the fixed information weight, >= 0 [lambda]
};

// sac-intrinsic's keys of the agent block, declared once: SAC's, the ensemble's and lambda.
const core::OptionSchema<SacIntrinsicOptions>& sac_intrinsic_options();

// Reads sac-intrinsic's keys from the resolved agent block; UsageError naming a bad key.
SacIntrinsicOptions parse_sac_intrinsic_options(const YAML::Node& agent);

// sac-intrinsic of typed options as a spec, for deep::RunSettings::agent (built in code).
AgentSpec agent_spec(SacIntrinsicOptions options);

// sac-intrinsic's registry entry (registry.cpp lists it among the built-ins).
AgentEntry sac_intrinsic_entry();

}  // namespace maxinfo::deep
