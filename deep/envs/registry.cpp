#include "maxinfo/deep/envs/registry.hpp"

#include <functional>
#include <utility>

#include "maxinfo/core/error.hpp"
#include "maxinfo/deep/envs/classic_control.hpp"
#include "maxinfo/deep/envs/dm_control_tasks.hpp"

namespace maxinfo::deep {
namespace {

// One registry entry: the default MJCF (empty for classic control) and a maker.
struct Entry {
  std::string name;
  std::string asset;
  std::function<std::unique_ptr<Environment>(ModelPtr, std::string)> make;
};

const std::vector<Entry>& entries() {
  static const std::vector<Entry> kEntries = {
      {"pendulum", "",
       [](ModelPtr, std::string) {
         return std::make_unique<TimeLimit>(std::make_unique<GymPendulum>(), 200);
       }},
      {"mountaincar-continuous", "",
       [](ModelPtr, std::string) {
         return std::make_unique<TimeLimit>(std::make_unique<GymMountainCar>(), 999);
       }},
      {"pendulum-swingup", "pendulum.xml",
       [](ModelPtr m, std::string f) {
         return std::make_unique<PendulumSwingup>(std::move(m), std::move(f));
       }},
      {"cartpole-balance", "cartpole.xml",
       [](ModelPtr m, std::string f) {
         return std::make_unique<Cartpole>(std::move(m), std::move(f), false, false);
       }},
      {"cartpole-balance_sparse", "cartpole.xml",
       [](ModelPtr m, std::string f) {
         return std::make_unique<Cartpole>(std::move(m), std::move(f), false, true);
       }},
      {"cartpole-swingup", "cartpole.xml",
       [](ModelPtr m, std::string f) {
         return std::make_unique<Cartpole>(std::move(m), std::move(f), true, false);
       }},
      {"cartpole-swingup_sparse", "cartpole.xml",
       [](ModelPtr m, std::string f) {
         return std::make_unique<Cartpole>(std::move(m), std::move(f), true, true);
       }},
      {"point_mass-easy", "point_mass.xml",
       [](ModelPtr m, std::string f) {
         return std::make_unique<PointMass>(std::move(m), std::move(f));
       }},
      {"reacher-easy", "reacher.xml",
       [](ModelPtr m, std::string f) {
         return std::make_unique<Reacher>(std::move(m), std::move(f), "reacher-easy", 0.05);
       }},
      {"reacher-hard", "reacher.xml",
       [](ModelPtr m, std::string f) {
         return std::make_unique<Reacher>(std::move(m), std::move(f), "reacher-hard", 0.015);
       }},
      {"cheetah-run", "cheetah.xml",
       [](ModelPtr m, std::string f) {
         return std::make_unique<CheetahRun>(std::move(m), std::move(f));
       }},
  };
  return kEntries;
}

}  // namespace

std::vector<std::string> environment_names() {
  std::vector<std::string> names;
  for (const Entry& e : entries()) names.push_back(e.name);
  return names;
}

std::unique_ptr<Environment> make_environment(const std::string& name,
                                              const std::string& model_file) {
  for (const Entry& e : entries()) {
    if (e.name != name) continue;
    if (e.asset.empty()) {
      if (!model_file.empty()) {
        usage_fail("env.model = '" + model_file + "': task " + name +
                   " is classic control and takes no MuJoCo model");
      }
      return e.make(nullptr, "");
    }
    const std::string file = model_file.empty() ? (asset_dir() / e.asset).string() : model_file;
    return e.make(load_mujoco_model(file), file);
  }
  std::string known;
  for (const Entry& e : entries()) known += (known.empty() ? "" : ", ") + e.name;
  usage_fail("env.name = '" + name + "' is unknown; known: " + known);
}

}  // namespace maxinfo::deep
