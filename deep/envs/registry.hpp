#pragma once

// Environments by name: the gym classic-control tasks and the dm_control-style MuJoCo tasks.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "maxinfo/deep/envs/environment.hpp"
#include "maxinfo/deep/envs/mujoco_env.hpp"

namespace maxinfo::deep {

// A task's registry metadata.
struct EnvironmentInfo {
  // The name make_environment() accepts.
  std::string name{};
  std::string source{};  // what it reproduces ("dm_control cartpole swingup", "gym Pendulum-v1")
  std::string reward{};  // the reward per step, in one line (`maxinfo list envs`, docs/deep.md)
  std::string asset{};   // its default MJCF file in the asset folder; empty: gym task
  int default_action_repeat = 2;      // env.action_repeat 0 means this (dm_control tasks 2, gym 1)
  bool logs_pendulum_states = false;  // (θ, θ̇) go to states.csv for the coverage plot
  // The camera videos use when none is named, if the model has it; empty: the model's first.
  std::string video_camera{};
};

// A task's registry entry: its metadata and a maker. make(model, file) builds the task on the
// loaded MJCF model (null, and file empty, for a task without one: info.asset empty).
struct EnvironmentEntry {
  EnvironmentInfo info;
  std::function<std::unique_ptr<Environment>(ModelPtr model, std::string file)> make{};
  // Loads the task's MJCF file (ours or env.model's); empty: load_mujoco_model. For tasks whose
  // model dm_control edits before compiling it.
  std::function<ModelPtr(const std::string& file)> load{};
};

// Adds a task to the one core::Registry of tasks (call it from a static initialiser of its
// file: `const bool registered = register_environment({.info = {.name = "my-task", ...},
// .make = ...});`); Error (a program's mistake) when the name is empty or taken or make is
// empty. Returns true. A task with an asset loads it from the asset folder (deep::asset_dir())
// unless env.model gives a file.
bool register_environment(EnvironmentEntry entry);

// The named task's metadata; UsageError "config key 'env.name': unknown environment ..." (the
// Registry's wording, with the closest name) when it is unknown.
const EnvironmentInfo& environment_info(const std::string& name);

// Names make_environment() accepts: the built-ins, then in registration order.
std::vector<std::string> environment_names();

// The named task (unknown: environment_info's refusal); model_file (env.model) replaces the task's
// MJCF from deep/assets and must hold the joint and actuator names the task needs (UsageError
// naming what is missing, or the file and MuJoCo's message when it does not load); classic-control
// tasks take no model_file. Gym tasks come wrapped in their gym TimeLimit (pendulum 200,
// mountaincar-continuous 999).
std::unique_ptr<Environment> make_environment(const std::string& name,
                                              const std::string& model_file = "");

}  // namespace maxinfo::deep
