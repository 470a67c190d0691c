#pragma once

// Environments by name: the gym classic-control tasks and the dm_control-style MuJoCo tasks.

#include <memory>
#include <string>
#include <vector>

#include "maxinfo/deep/envs/environment.hpp"

namespace maxinfo::deep {

// A task's registry metadata.
struct EnvironmentInfo {
  // The name make_environment() accepts.
  std::string name;
  std::string asset;                  // its default MJCF file in the asset folder; empty: gym task
  int default_action_repeat = 2;      // env.action_repeat 0 means this (dm_control tasks 2, gym 1)
  bool logs_pendulum_states = false;  // (θ, θ̇) go to states.csv for the coverage plot
};

// The named task's metadata; UsageError listing the known names when it is unknown.
const EnvironmentInfo& environment_info(const std::string& name);

// Names make_environment() accepts, in a fixed order.
std::vector<std::string> environment_names();

// The named task; model_file (env.model) replaces the task's MJCF from deep/assets and must
// hold the joint and actuator names the task needs (UsageError naming what is missing, or the
// file and MuJoCo's message when it does not load); classic-control tasks take no model_file.
// Gym tasks come wrapped in their gym TimeLimit (pendulum 200, mountaincar-continuous 999).
std::unique_ptr<Environment> make_environment(const std::string& name,
                                              const std::string& model_file = "");

}  // namespace maxinfo::deep
