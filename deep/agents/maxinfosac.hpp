#pragma once

// MaxInfoSAC's options and registry entry (the agent itself: maxinfosac.cpp).

#include <yaml-cpp/yaml.h>

#include "maxinfo/deep/agents/bonus.hpp"
#include "maxinfo/deep/agents/registry.hpp"
#include "maxinfo/deep/agents/sac.hpp"

namespace maxinfo::deep {

// Every option of maxinfosac; the defaults are the official code's (agent.* keys in brackets).
struct MaxInfoSacOptions {
  SacSettings sac;  // the SAC learner [hidden, learning_rate, gamma, tau, alpha, ...]
  BonusSpec bonus = information_gain_bonus();  // the exploration bonus u [bonus and its keys]
  double beta_initial = 1.0;                   // β at the start, > 0 [beta.initial]
  bool tune_beta = true;             // dual descent on β against a target actor [beta.tune]
  double beta_learning_rate = 3e-4;  // Adam step size of log β when tuned [beta.learning_rate]
};

// maxinfosac's own keys of the agent block, declared once: SAC's and beta's (the bonus's keys are
// the bonus's: bonus_options()).
const core::OptionSchema<MaxInfoSacOptions>& maxinfosac_options();

// Reads maxinfosac's keys and its bonus from the resolved agent block; UsageError naming a bad
// key, or agent.bonus when a transition bonus is asked to be tuned.
MaxInfoSacOptions parse_maxinfosac_options(const YAML::Node& agent);

// MaxInfoSAC of typed options as a spec named name, for deep::RunSettings::agent (built in code)
// and the entries of its variants (maxinforedq, maxinfodroq, maxinfooac: other SacSettings).
AgentSpec agent_spec(MaxInfoSacOptions options, std::string name = "maxinfosac");

// maxinfosac's registry entry (registry.cpp lists it among the built-ins).
AgentEntry maxinfosac_entry();

}  // namespace maxinfo::deep
