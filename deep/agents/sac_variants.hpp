#pragma once

// The settings that make SAC's learner REDQ, DroQ or OAC, declared once each (redq.cpp, droq.cpp,
// oac.cpp) and included by their MaxInfo versions (maxinforedq.cpp, maxinfodroq.cpp,
// maxinfooac.cpp): docs/theory.md §5.10 and §5.11.

#include <yaml-cpp/yaml.h>

#include "maxinfo/core/option_schema.hpp"
#include "maxinfo/deep/agents/sac.hpp"

namespace maxinfo::deep {

// REDQ's critics: redq.critics N (10), redq.target_subset M (2), redq.actor_every (20); the actor
// maximises their mean.
const core::OptionSchema<CriticSettings>& redq_critic_options();
// redq_critic_options() read from the agent block; UsageError naming the key when M > N.
CriticSettings parse_redq_critics(const YAML::Node& agent);

// DroQ's critics: two, with droq.dropout (0.01) and droq.layer_norm (true); the actor maximises
// their mean.
const core::OptionSchema<CriticSettings>& droq_critic_options();
// droq_critic_options() read from the agent block.
CriticSettings parse_droq_critics(const YAML::Node& agent);

// OAC's oac.beta_ub and oac.delta, each ~ for the agent's own default (own).
const core::OptionSchema<OptimismSettings>& oac_options();
// oac_options() read from the agent block over own (optimism on).
OptimismSettings parse_optimism(const YAML::Node& agent, OptimismSettings own);

// The official torch code's OAC settings: plain OAC (β_UB 4.66, δ 23.53) and MaxInfoOAC's
// (β_UB 1, shift √(2δ) = 2).
inline constexpr OptimismSettings kOacOptimism{.on = true, .beta_ub = 4.66, .delta = 23.53};
inline constexpr OptimismSettings kMaxInfoOacOptimism{.on = true, .beta_ub = 1.0, .delta = 2.0};

}  // namespace maxinfo::deep
