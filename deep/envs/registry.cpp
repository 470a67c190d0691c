#include "maxinfo/deep/envs/registry.hpp"

#include <functional>
#include <utility>
#include <vector>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/registry.hpp"
#include "maxinfo/deep/envs/classic_control.hpp"
#include "maxinfo/deep/envs/dm_control_tasks.hpp"

namespace maxinfo::deep {
namespace {

using Entry = EnvironmentEntry;

// The gym classic-control tasks, in their gym TimeLimit.
std::vector<Entry> classic_control_entries() {
  return {
      {.info = {.name = "pendulum", .default_action_repeat = 1, .logs_pendulum_states = true},
       .make =
           [](ModelPtr, std::string) {
             return std::make_unique<TimeLimit>(std::make_unique<GymPendulum>(), 200);
           }},
      {.info = {.name = "mountaincar-continuous", .default_action_repeat = 1},
       .make =
           [](ModelPtr, std::string) {
             return std::make_unique<TimeLimit>(std::make_unique<GymMountainCar>(), 999);
           }},
  };
}

// The dm_control-style MuJoCo tasks, each on its MJCF from the asset folder (or env.model).
std::vector<Entry> mujoco_entries() {
  return {
      {.info = {.name = "pendulum-swingup",
                .asset = "pendulum.xml",
                .default_action_repeat = 2,
                .logs_pendulum_states = true},
       .make =
           [](ModelPtr m, std::string f) {
             return std::make_unique<PendulumSwingup>(std::move(m), std::move(f));
           }},
      {.info = {.name = "cartpole-balance", .asset = "cartpole.xml", .default_action_repeat = 2},
       .make =
           [](ModelPtr m, std::string f) {
             return std::make_unique<Cartpole>(std::move(m), std::move(f), false, false);
           }},
      {.info = {.name = "cartpole-balance_sparse",
                .asset = "cartpole.xml",
                .default_action_repeat = 2},
       .make =
           [](ModelPtr m, std::string f) {
             return std::make_unique<Cartpole>(std::move(m), std::move(f), false, true);
           }},
      {.info = {.name = "cartpole-swingup", .asset = "cartpole.xml", .default_action_repeat = 2},
       .make =
           [](ModelPtr m, std::string f) {
             return std::make_unique<Cartpole>(std::move(m), std::move(f), true, false);
           }},
      {.info = {.name = "cartpole-swingup_sparse",
                .asset = "cartpole.xml",
                .default_action_repeat = 2},
       .make =
           [](ModelPtr m, std::string f) {
             return std::make_unique<Cartpole>(std::move(m), std::move(f), true, true);
           }},
      {.info = {.name = "point_mass-easy", .asset = "point_mass.xml", .default_action_repeat = 2},
       .make =
           [](ModelPtr m, std::string f) {
             return std::make_unique<PointMass>(std::move(m), std::move(f));
           }},
      {.info = {.name = "reacher-easy", .asset = "reacher.xml", .default_action_repeat = 2},
       .make =
           [](ModelPtr m, std::string f) {
             return std::make_unique<Reacher>(std::move(m), std::move(f), "reacher-easy", 0.05);
           }},
      {.info = {.name = "reacher-hard", .asset = "reacher.xml", .default_action_repeat = 2},
       .make =
           [](ModelPtr m, std::string f) {
             return std::make_unique<Reacher>(std::move(m), std::move(f), "reacher-hard", 0.015);
           }},
      {.info = {.name = "cheetah-run", .asset = "cheetah.xml", .default_action_repeat = 2},
       .make =
           [](ModelPtr m, std::string f) {
             return std::make_unique<CheetahRun>(std::move(m), std::move(f));
           }},
  };
}

// The built-in tasks: gym classic control first, then the MuJoCo tasks.
std::vector<Entry> builtin_entries() {
  std::vector<Entry> all = classic_control_entries();
  for (Entry& e : mujoco_entries()) all.push_back(std::move(e));
  return all;
}

// Every task; a function-local static, so registrations from other files' static initialisers
// find it built whatever the initialisation order.
core::Registry<Entry>& registry() {
  static core::Registry<Entry> r(
      "environment", [](const Entry& e) -> const std::string& { return e.info.name; },
      builtin_entries());
  return r;
}

// The task called name; UsageError in the Registry's wording, naming the config key.
const Entry& find_entry(const std::string& name) {
  return registry().get(name, "config key 'env.name': ");
}

}  // namespace

bool register_environment(EnvironmentEntry entry) {
  if (!entry.make) fail("registering an environment: '" + entry.info.name + "' has no make");
  registry().add(std::move(entry));
  return true;
}

std::vector<std::string> environment_names() {
  return registry().names();
}

const EnvironmentInfo& environment_info(const std::string& name) {
  return find_entry(name).info;
}

std::unique_ptr<Environment> make_environment(const std::string& name,
                                              const std::string& model_file) {
  const Entry& e = find_entry(name);
  if (e.info.asset.empty()) {
    if (!model_file.empty()) {
      usage_fail("env.model = '" + model_file + "': task " + name +
                 " is classic control and takes no MuJoCo model");
    }
    return e.make(nullptr, "");
  }
  const std::string file = model_file.empty() ? (asset_dir() / e.info.asset).string() : model_file;
  return e.make(load_mujoco_model(file), file);
}

}  // namespace maxinfo::deep
