#include "maxinfo/deep/envs/registry.hpp"

#include <deque>
#include <functional>
#include <utility>

#include "maxinfo/core/error.hpp"
#include "maxinfo/deep/envs/classic_control.hpp"
#include "maxinfo/deep/envs/dm_control_tasks.hpp"

namespace maxinfo::deep {
namespace {

using Entry = EnvironmentEntry;

// Every entry; a deque, so a registration never moves the entries found before it.
std::deque<Entry>& entries() {
  static std::deque<Entry> kEntries = {
      {{"pendulum", "", 1, true},
       [](ModelPtr, std::string) {
         return std::make_unique<TimeLimit>(std::make_unique<GymPendulum>(), 200);
       }},
      {{"mountaincar-continuous", "", 1, false},
       [](ModelPtr, std::string) {
         return std::make_unique<TimeLimit>(std::make_unique<GymMountainCar>(), 999);
       }},
      {{"pendulum-swingup", "pendulum.xml", 2, true},
       [](ModelPtr m, std::string f) {
         return std::make_unique<PendulumSwingup>(std::move(m), std::move(f));
       }},
      {{"cartpole-balance", "cartpole.xml", 2, false},
       [](ModelPtr m, std::string f) {
         return std::make_unique<Cartpole>(std::move(m), std::move(f), false, false);
       }},
      {{"cartpole-balance_sparse", "cartpole.xml", 2, false},
       [](ModelPtr m, std::string f) {
         return std::make_unique<Cartpole>(std::move(m), std::move(f), false, true);
       }},
      {{"cartpole-swingup", "cartpole.xml", 2, false},
       [](ModelPtr m, std::string f) {
         return std::make_unique<Cartpole>(std::move(m), std::move(f), true, false);
       }},
      {{"cartpole-swingup_sparse", "cartpole.xml", 2, false},
       [](ModelPtr m, std::string f) {
         return std::make_unique<Cartpole>(std::move(m), std::move(f), true, true);
       }},
      {{"point_mass-easy", "point_mass.xml", 2, false},
       [](ModelPtr m, std::string f) {
         return std::make_unique<PointMass>(std::move(m), std::move(f));
       }},
      {{"reacher-easy", "reacher.xml", 2, false},
       [](ModelPtr m, std::string f) {
         return std::make_unique<Reacher>(std::move(m), std::move(f), "reacher-easy", 0.05);
       }},
      {{"reacher-hard", "reacher.xml", 2, false},
       [](ModelPtr m, std::string f) {
         return std::make_unique<Reacher>(std::move(m), std::move(f), "reacher-hard", 0.015);
       }},
      {{"cheetah-run", "cheetah.xml", 2, false},
       [](ModelPtr m, std::string f) {
         return std::make_unique<CheetahRun>(std::move(m), std::move(f));
       }},
  };
  return kEntries;
}

}  // namespace

bool register_environment(EnvironmentEntry entry) {
  if (!entry.make) usage_fail("register_environment: task '" + entry.info.name + "' has no make");
  for (const Entry& e : entries())
    if (e.info.name == entry.info.name)
      usage_fail("register_environment: a task named '" + entry.info.name +
                 "' is already registered");
  entries().push_back(std::move(entry));
  return true;
}

std::vector<std::string> environment_names() {
  std::vector<std::string> names;
  for (const Entry& e : entries()) names.push_back(e.info.name);
  return names;
}

namespace {

const Entry& find_entry(const std::string& name) {
  for (const Entry& e : entries())
    if (e.info.name == name) return e;
  std::string known;
  for (const Entry& e : entries()) known += (known.empty() ? "" : ", ") + e.info.name;
  usage_fail("env.name = '" + name + "' is unknown; known: " + known);
}

}  // namespace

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
