#include "maxinfo/deep/envs/registry.hpp"

#include <functional>
#include <utility>
#include <vector>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/registry.hpp"
#include "maxinfo/deep/envs/classic_control.hpp"
#include "maxinfo/deep/envs/dm_control_tasks.hpp"
#include "maxinfo/deep/envs/humanoid.hpp"
#include "maxinfo/deep/envs/quadruped.hpp"

namespace maxinfo::deep {
namespace {

using Entry = EnvironmentEntry;

// The gym classic-control tasks, in their gym TimeLimit.
std::vector<Entry> classic_control_entries() {
  return {
      {.info = {.name = "pendulum",
                .source = "gym Pendulum-v1 (200 steps)",
                .reward = "−(θ² + .1 θ̇² + .001 u²)",
                .default_action_repeat = 1,
                .logs_pendulum_states = true},
       .make =
           [](ModelPtr, std::string) {
             return std::make_unique<TimeLimit>(std::make_unique<GymPendulum>(), 200);
           }},
      {.info = {.name = "mountaincar-continuous",
                .source = "gym MountainCarContinuous-v0 (999 steps)",
                .reward = "100 at the goal − .1 u²",
                .default_action_repeat = 1},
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
                .source = "dm_control pendulum swingup",
                .reward = "1 iff the pole is within 8° of upright",
                .asset = "pendulum.xml",
                .default_action_repeat = 2,
                .logs_pendulum_states = true},
       .make =
           [](ModelPtr m, std::string f) {
             return std::make_unique<PendulumSwingup>(std::move(m), std::move(f));
           }},
      {.info = {.name = "cartpole-balance",
                .source = "dm_control cartpole balance",
                .reward = "upright · centered · (4 + small_control)/5 · small_velocity",
                .asset = "cartpole.xml",
                .default_action_repeat = 2},
       .make =
           [](ModelPtr m, std::string f) {
             return std::make_unique<Cartpole>(std::move(m), std::move(f), false, false);
           }},
      {.info = {.name = "cartpole-balance_sparse",
                .source = "dm_control cartpole balance_sparse",
                .reward = "1 iff |x| ≤ .25 and cos θ ≥ .995",
                .asset = "cartpole.xml",
                .default_action_repeat = 2},
       .make =
           [](ModelPtr m, std::string f) {
             return std::make_unique<Cartpole>(std::move(m), std::move(f), false, true);
           }},
      {.info = {.name = "cartpole-swingup",
                .source = "dm_control cartpole swingup",
                .reward = "upright · centered · (4 + small_control)/5 · small_velocity",
                .asset = "cartpole.xml",
                .default_action_repeat = 2},
       .make =
           [](ModelPtr m, std::string f) {
             return std::make_unique<Cartpole>(std::move(m), std::move(f), true, false);
           }},
      {.info = {.name = "cartpole-swingup_sparse",
                .source = "dm_control cartpole swingup_sparse",
                .reward = "1 iff |x| ≤ .25 and cos θ ≥ .995",
                .asset = "cartpole.xml",
                .default_action_repeat = 2},
       .make =
           [](ModelPtr m, std::string f) {
             return std::make_unique<Cartpole>(std::move(m), std::move(f), true, true);
           }},
      {.info = {.name = "point_mass-easy",
                .source = "dm_control point_mass easy",
                .reward = "tolerance(‖mass − target‖, .015) · small control",
                .asset = "point_mass.xml",
                .default_action_repeat = 2},
       .make =
           [](ModelPtr m, std::string f) {
             return std::make_unique<PointMass>(std::move(m), std::move(f));
           }},
      {.info = {.name = "reacher-easy",
                .source = "dm_control reacher easy",
                .reward = "1 iff the finger is within target + finger radius (target .05)",
                .asset = "reacher.xml",
                .default_action_repeat = 2},
       .make =
           [](ModelPtr m, std::string f) {
             return std::make_unique<Reacher>(std::move(m), std::move(f), "reacher-easy", 0.05);
           }},
      {.info = {.name = "reacher-hard",
                .source = "dm_control reacher hard",
                .reward = "1 iff the finger is within target + finger radius (target .015)",
                .asset = "reacher.xml",
                .default_action_repeat = 2},
       .make =
           [](ModelPtr m, std::string f) {
             return std::make_unique<Reacher>(std::move(m), std::move(f), "reacher-hard", 0.015);
           }},
      {.info = {.name = "acrobot-swingup",
                .source = "dm_control acrobot swingup",
                .reward = "tolerance(‖target − tip‖, (0, .2), margin 1)",
                .asset = "acrobot.xml",
                .default_action_repeat = 2},
       .make =
           [](ModelPtr m, std::string f) {
             return std::make_unique<Acrobot>(std::move(m), std::move(f), false);
           }},
      {.info = {.name = "acrobot-swingup_sparse",
                .source = "dm_control acrobot swingup_sparse",
                .reward = "1 iff the tip is within .2 of the target",
                .asset = "acrobot.xml",
                .default_action_repeat = 2},
       .make =
           [](ModelPtr m, std::string f) {
             return std::make_unique<Acrobot>(std::move(m), std::move(f), true);
           }},
      {.info = {.name = "ball_in_cup-catch",
                .source = "dm_control ball_in_cup catch",
                .reward = "1 iff the ball is inside the cup's target box",
                .asset = "ball_in_cup.xml",
                .default_action_repeat = 2},
       .make =
           [](ModelPtr m, std::string f) {
             return std::make_unique<BallInCup>(std::move(m), std::move(f));
           }},
      {.info = {.name = "cheetah-run",
                .source = "dm_control cheetah run",
                .reward = "clip(v_torso / 10, 0, 1)",
                .asset = "cheetah.xml",
                .default_action_repeat = 2},
       .make =
           [](ModelPtr m, std::string f) {
             return std::make_unique<CheetahRun>(std::move(m), std::move(f));
           }},
      {.info = {.name = "finger-spin",
                .source = "dm_control finger spin",
                .reward = "1 iff the spinner turns at ≤ −15 rad/s",
                .asset = "finger.xml",
                .default_action_repeat = 2},
       .make =
           [](ModelPtr m, std::string f) {
             return std::make_unique<Finger>(std::move(m), std::move(f), "finger-spin", 0.0);
           }},
      {.info = {.name = "finger-turn_easy",
                .source = "dm_control finger turn_easy",
                .reward = "1 iff the spinner's tip is inside the target (radius .07)",
                .asset = "finger.xml",
                .default_action_repeat = 2},
       .make =
           [](ModelPtr m, std::string f) {
             return std::make_unique<Finger>(std::move(m), std::move(f), "finger-turn_easy", 0.07);
           }},
      {.info = {.name = "finger-turn_hard",
                .source = "dm_control finger turn_hard",
                .reward = "1 iff the spinner's tip is inside the target (radius .03)",
                .asset = "finger.xml",
                .default_action_repeat = 2},
       .make =
           [](ModelPtr m, std::string f) {
             return std::make_unique<Finger>(std::move(m), std::move(f), "finger-turn_hard", 0.03);
           }},
      {.info = {.name = "hopper-stand",
                .source = "dm_control hopper stand",
                .reward = "[torso .6 to 2 above the foot] · (4 + small_control)/5",
                .asset = "hopper.xml",
                .default_action_repeat = 2},
       .make =
           [](ModelPtr m, std::string f) {
             return std::make_unique<Hopper>(std::move(m), std::move(f), false);
           }},
      {.info = {.name = "hopper-hop",
                .source = "dm_control hopper hop",
                .reward = "[torso .6 to 2 above the foot] · tolerance(v, (2, ∞), margin 1, linear)",
                .asset = "hopper.xml",
                .default_action_repeat = 2},
       .make =
           [](ModelPtr m, std::string f) {
             return std::make_unique<Hopper>(std::move(m), std::move(f), true);
           }},
      {.info = {.name = "walker-stand",
                .source = "dm_control walker stand",
                .reward = "(3 · tolerance(torso z, (1.2, ∞), margin .6) + (1 + upright)/2)/4",
                .asset = "walker.xml",
                .default_action_repeat = 2},
       .make =
           [](ModelPtr m, std::string f) {
             return std::make_unique<Walker>(std::move(m), std::move(f), "walker-stand", 0.0);
           }},
      {.info = {.name = "walker-walk",
                .source = "dm_control walker walk",
                .reward = "stand · (5 · tolerance(v, (1, ∞), margin .5, linear) + 1)/6",
                .asset = "walker.xml",
                .default_action_repeat = 2},
       .make =
           [](ModelPtr m, std::string f) {
             return std::make_unique<Walker>(std::move(m), std::move(f), "walker-walk", 1.0);
           }},
      {.info = {.name = "walker-run",
                .source = "dm_control walker run",
                .reward = "stand · (5 · tolerance(v, (8, ∞), margin 4, linear) + 1)/6",
                .asset = "walker.xml",
                .default_action_repeat = 2},
       .make =
           [](ModelPtr m, std::string f) {
             return std::make_unique<Walker>(std::move(m), std::move(f), "walker-run", 8.0);
           }},
  };
}

// The built-in tasks: gym classic control first, then the MuJoCo tasks.
std::vector<Entry> builtin_entries() {
  std::vector<Entry> all = classic_control_entries();
  for (auto* entries : {&mujoco_entries, &humanoid_entries, &quadruped_entries})
    for (Entry& e : (*entries)()) all.push_back(std::move(e));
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
  return e.make(e.load ? e.load(file) : load_mujoco_model(file), file);
}

}  // namespace maxinfo::deep
