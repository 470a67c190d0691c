#include "maxinfo/deep/envs/mujoco_env.hpp"

#include <dlfcn.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <utility>

#include "maxinfo/core/error.hpp"

namespace maxinfo::deep {

double uniform(core::Rng& rng, double lo, double hi) {
  return lo + (hi - lo) * core::uniform01(rng);
}

namespace {

// share/maxinfo/assets in FROM's folder or one of up to four folders above it: the installed
// layout (P/bin, P/lib beside P/share) and the build tree (build/X/bin, build/X/tests/deep).
std::filesystem::path assets_above(std::filesystem::path from) {
  std::error_code ec;
  for (int up = 0; up < 5 && !from.empty(); ++up) {
    const auto candidate = from / "share" / "maxinfo" / "assets";
    if (std::filesystem::is_directory(candidate, ec)) return candidate;
    if (from == from.parent_path()) break;
    from = from.parent_path();
  }
  return {};
}

}  // namespace

std::filesystem::path asset_dir() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("MAXINFO_ASSET_DIR"); env != nullptr && *env != '\0') {
    if (!fs::is_directory(env)) {
      usage_fail("MAXINFO_ASSET_DIR='" + std::string(env) + "' is not a folder; it must hold " +
                 "maxinfo's MJCF files (P/share/maxinfo/assets of an installed prefix P)");
    }
    return env;
  }
  // The library this code lives in (a shared maxinfo or the Python module), then the program.
  std::error_code ec;
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&load_mujoco_model), &info) != 0 &&
      info.dli_fname != nullptr) {
    const fs::path lib = fs::weakly_canonical(info.dli_fname, ec);
    if (!ec) {
      if (auto found = assets_above(lib.parent_path()); !found.empty()) return found;
    }
  }
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    if (auto found = assets_above(exe.parent_path()); !found.empty()) return found;
  }
  usage_fail("cannot find maxinfo's MJCF files (share/maxinfo/assets beside or above " +
             (ec ? std::string("this program") : exe.parent_path().string()) +
             "): set MAXINFO_ASSET_DIR to P/share/maxinfo/assets of the prefix P maxinfo was " +
             "installed to, or pass the model file explicitly");
}

ModelPtr load_mujoco_model(const std::filesystem::path& file) {
  if (std::filesystem::is_directory(file)) {
    usage_fail("MuJoCo model '" + file.string() + "': is a folder, expected an MJCF (.xml) file");
  }
  if (!std::filesystem::is_regular_file(file)) {
    usage_fail("MuJoCo model '" + file.string() + "': no such file");
  }
  std::array<char, 1000> err{};
  mjModel* m = mj_loadXML(file.c_str(), nullptr, err.data(), static_cast<int>(err.size()));
  if (m == nullptr) {
    usage_fail("MuJoCo could not load '" + file.string() + "': " + std::string(err.data()));
  }
  return ModelPtr(m, [](const mjModel* p) { mj_deleteModel(const_cast<mjModel*>(p)); });
}

void check_model_names(const mjModel* model, const ModelRequirements& needs,
                       const std::string& task, const std::string& file) {
  std::string missing;
  auto check = [&](mjtObj type, const char* kind, const std::vector<std::string>& names) {
    for (const std::string& n : names) {
      if (mj_name2id(model, type, n.c_str()) < 0) {
        missing += (missing.empty() ? "" : ", ") + std::string(kind) + " '" + n + "'";
      }
    }
  };
  check(mjOBJ_JOINT, "joint", needs.joints);
  check(mjOBJ_ACTUATOR, "actuator", needs.actuators);
  check(mjOBJ_BODY, "body", needs.bodies);
  check(mjOBJ_GEOM, "geom", needs.geoms);
  check(mjOBJ_SITE, "site", needs.sites);
  check(mjOBJ_SENSOR, "sensor", needs.sensors);
  if (!missing.empty()) {
    usage_fail("env.model '" + file + "' cannot serve task " + task + ": it lacks " + missing);
  }
}

int object_id(const mjModel* model, mjtObj type, const std::string& name) {
  const int id = mj_name2id(model, type, name.c_str());
  if (id < 0) fail("MuJoCo model has no object named '" + name + "'");
  return id;
}

int sensor_address(const mjModel* model, const std::string& name) {
  return model->sensor_adr[object_id(model, mjOBJ_SENSOR, name)];
}

MujocoEnvironment::MujocoEnvironment(std::string name, ModelPtr model, std::string model_file,
                                     const ModelRequirements& needs, Eigen::Index obs_dim,
                                     int n_sub_steps, int step_limit)
    : name_(std::move(name)),
      model_(std::move(model)),
      model_file_(std::move(model_file)),
      n_sub_steps_(n_sub_steps),
      step_limit_(step_limit) {
  if (!model_) fail(name_ + ": null MuJoCo model");
  if (n_sub_steps < 1 || step_limit < 1) fail(name_ + ": n_sub_steps and step_limit must be >= 1");
  check_model_names(model_.get(), needs, name_, model_file_);
  const mjModel* m = model_.get();
  // actions in [-1, 1] map onto each actuator's ctrlrange, so every actuator needs one
  ctrl_mid_.resize(m->nu);
  ctrl_half_.resize(m->nu);
  for (int i = 0; i < m->nu; ++i) {
    const char* an = mj_id2name(m, mjOBJ_ACTUATOR, i);
    const double lo = m->actuator_ctrlrange[2 * i], hi = m->actuator_ctrlrange[2 * i + 1];
    if (!m->actuator_ctrllimited[i] || !(lo < hi)) {
      usage_fail(
          "env.model '" + model_file_ + "': actuator '" + (an ? an : "?") +
          "' must have ctrllimited=\"true\" and a ctrlrange LOW < HIGH (actions in [-1, 1] " +
          "are mapped onto it)");
    }
    ctrl_mid_[i] = 0.5 * (lo + hi);
    ctrl_half_[i] = 0.5 * (hi - lo);
  }
  data_.reset(mj_makeData(m));
  if (!data_) fail(name_ + ": mj_makeData failed");
  const double inf = std::numeric_limits<double>::infinity();
  obs_spec_ = {Eigen::VectorXd::Constant(obs_dim, -inf), Eigen::VectorXd::Constant(obs_dim, inf)};
  act_spec_ = unit_action_spec(m->nu);
}

MujocoEnvironment::~MujocoEnvironment() = default;

mjModel* MujocoEnvironment::own_model() {
  if (own_ == nullptr) {
    mjModel* copy = mj_copyModel(nullptr, model_.get());
    if (copy == nullptr) fail(name_ + ": mj_copyModel failed");
    model_ = ModelPtr(copy, [](const mjModel* p) { mj_deleteModel(const_cast<mjModel*>(p)); });
    own_ = copy;
  }
  return own_;
}

Eigen::VectorXd MujocoEnvironment::reset(std::uint64_t seed) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  core::Rng rng = core::make_rng(seed, {core::stream_id(core::StreamPurpose::problem)});
  mj_resetData(m, d);
  mj_forward(m, d);
  initialize_episode(rng);
  mj_forward(m, d);
  steps_ = 0;
  started_ = true;
  return observation();
}

StepResult MujocoEnvironment::step(const Eigen::VectorXd& action) {
  if (!started_) fail(name_ + ": step() before reset()");
  if (steps_ >= step_limit_) {
    fail(name_ + ": step() after the time limit of " + std::to_string(step_limit_) +
         " steps; call reset() first");
  }
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  const Eigen::VectorXd a = checked_clipped_action(act_spec_, action, name_);
  for (int i = 0; i < m->nu; ++i) d->ctrl[i] = ctrl_mid_[i] + ctrl_half_[i] * a[i];

  constexpr std::array<int, 3> kBad{mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC};
  std::array<int, 3> before{};
  for (std::size_t i = 0; i < kBad.size(); ++i) before[i] = d->warning[kBad[i]].number;

  // dm_control Physics.step (legacy_step): see the file comment of mujoco_env.hpp
  if (m->opt.integrator == mjINT_RK4) {
    for (int i = 0; i < n_sub_steps_; ++i) mj_step(m, d);
  } else {
    mj_step2(m, d);
    for (int i = 1; i < n_sub_steps_; ++i) mj_step(m, d);
  }
  mj_step1(m, d);

  constexpr std::array<const char*, 3> kWhat{"qpos", "qvel", "qacc"};
  for (std::size_t i = 0; i < kBad.size(); ++i) {
    if (d->warning[kBad[i]].number != before[i]) {
      fail(name_ + ": MuJoCo found a bad number in " + kWhat[i] + " at step " +
           std::to_string(steps_ + 1) + " (the simulation went unstable)");
    }
  }
  ++steps_;
  StepResult r;
  r.reward = reward();
  r.observation = observation();
  r.truncated = steps_ >= step_limit_;
  return r;
}

void MujocoEnvironment::set_state(const Eigen::VectorXd& qpos, const Eigen::VectorXd& qvel) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  if (qpos.size() != m->nq || qvel.size() != m->nv) {
    fail(name_ + ": set_state needs " + std::to_string(m->nq) + " qpos and " +
         std::to_string(m->nv) + " qvel entries");
  }
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = qpos[i];
  for (int i = 0; i < m->nv; ++i) d->qvel[i] = qvel[i];
  mj_forward(m, d);
}

void MujocoEnvironment::randomize_limited_and_rotational_joints(core::Rng& rng) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  // a quaternion from four draws, normalised in place
  auto quaternion = [](double* q, auto&& draw) {
    double norm = 0.0;
    for (int k = 0; k < 4; ++k) {
      q[k] = draw();
      norm += q[k] * q[k];
    }
    norm = std::sqrt(norm);
    for (int k = 0; k < 4; ++k) q[k] /= norm;
  };
  for (int j = 0; j < m->njnt; ++j) {
    const int type = m->jnt_type[j];
    const int adr = m->jnt_qposadr[j];
    if (type == mjJNT_HINGE || type == mjJNT_SLIDE) {
      if (m->jnt_limited[j]) {
        d->qpos[adr] = uniform(rng, m->jnt_range[2 * j], m->jnt_range[2 * j + 1]);
      } else if (type == mjJNT_HINGE) {
        d->qpos[adr] = uniform(rng, -std::numbers::pi, std::numbers::pi);
      }
    } else if (type == mjJNT_BALL && !m->jnt_limited[j]) {
      quaternion(d->qpos + adr, [&] { return core::standard_normal(rng); });
    } else if (type == mjJNT_FREE) {
      // dm_control draws the free joint's quaternion from U[0, 1)^4, not uniformly on S^3
      quaternion(d->qpos + adr + 3, [&] { return core::uniform01(rng); });
    } else {
      fail(name_ + ": limited ball joints are not randomised by this port");
    }
  }
}

}  // namespace maxinfo::deep
