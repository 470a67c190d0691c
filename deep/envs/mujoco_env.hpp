#pragma once

// The MuJoCo task base with dm_control's step semantics (MuJoCo 2.2.2 C API).
//
// Model and state follow MuJoCo's own split: the compiled mjModel is read-only and may be
// shared by several environments (tasks keep per-episode choices such as reacher's target in
// the task, never in the model); each environment owns its mutable mjData.
//
// step(a): a is checked and clipped to [-1, 1] and mapped affinely onto each actuator's
// ctrlrange (the identity for [-1, 1]; the official code's action-rescaling wrapper), then
// written to ctrl (MuJoCo >= 2.2.1 does not clamp ctrl in place, and rewards read ctrl); then
// n sub-steps: with RK4 mj_step n times,
// otherwise mj_step2 once (the previous step left the position/velocity stages computed) and
// mj_step n-1 times; then mj_step1, so that xmat, xpos, geom_xpos and sensordata describe the
// new qpos/qvel before the reward and observation are read. After step_limit steps the episode
// is truncated (dm_control returns LAST with discount 1: bootstrap). A bad qpos/qvel/qacc
// warning from MuJoCo (it silently resets the state) is an Error.
//
// reset(seed): mj_resetData (ctrl = 0), mj_forward, the task's initialize_episode, mj_forward.
// dm_control runs both forwards with actuation disabled. With ctrl = 0 and act = 0 the actuator
// forces are zero unless an actuator has a bias (quadruped's position servos: bias −kp · length),
// and those tasks start where every actuator length is 0; so this is the same, and keeps the model
// read-only.
//
// A task that changes its model per episode (finger's target site, its spinner's damping) calls
// own_model(): the environment then works on its own copy, and the shared model stays as loaded.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "maxinfo/core/rng.hpp"
#include "maxinfo/deep/envs/environment.hpp"

namespace maxinfo::deep {

// A compiled model shared read-only between environments.
using ModelPtr = std::shared_ptr<const mjModel>;

// The folder of the built-in tasks' MJCF files: $MAXINFO_ASSET_DIR if set, else
// share/maxinfo/assets beside or up to four folders above the library or program (installed prefix
// or build tree); usage error naming what to set when none is found.
std::filesystem::path asset_dir();

// Loads and compiles the MJCF file; Error naming the file and MuJoCo's message on failure.
ModelPtr load_mujoco_model(const std::filesystem::path& file);

// Names a task needs to find in its model.
struct ModelRequirements {
  std::vector<std::string> joints = {};     // joint names
  std::vector<std::string> actuators = {};  // actuator names
  std::vector<std::string> bodies = {};     // body names
  std::vector<std::string> geoms = {};      // geom names
  std::vector<std::string> sites = {};      // site names
  std::vector<std::string> sensors = {};    // sensor names
};

// UsageError listing every required name missing from model (loaded from file) for task.
void check_model_names(const mjModel* model, const ModelRequirements& needs,
                       const std::string& task, const std::string& file);

// Id of the named object, which must exist (check_model_names first).
int object_id(const mjModel* model, mjtObj type, const std::string& name);

// The first sensordata index of the named sensor, which must exist (check_model_names first).
int sensor_address(const mjModel* model, const std::string& name);

// Base of the dm_control-style MuJoCo tasks.
class MujocoEnvironment : public Environment {
 public:
  ~MujocoEnvironment() override;
  MujocoEnvironment(const MujocoEnvironment&) = delete;
  MujocoEnvironment& operator=(const MujocoEnvironment&) = delete;

  // The task name, e.g. "cartpole-swingup".
  std::string name() const override { return name_; }
  // Unbounded observation box of the task's dimension.
  const BoxSpec& observation_spec() const override { return obs_spec_; }
  // [-1, 1]^nu.
  const BoxSpec& action_spec() const override { return act_spec_; }
  // Starts an episode (see the file comment); returns the first observation.
  Eigen::VectorXd reset(std::uint64_t seed) override;
  // One control step of n_sub_steps physics steps (see the file comment).
  StepResult step(const Eigen::VectorXd& action) override;
  // n_sub_steps.
  int physics_steps_per_step() const override { return n_sub_steps_; }
  // The read-only model (the environment's own copy once the task called own_model()).
  const mjModel* model() const { return model_.get(); }
  // The current state, read-only.
  const mjData* data() const { return data_.get(); }
  // The MJCF file the model came from.
  const std::string& model_file() const { return model_file_; }
  // Overwrites qpos and qvel (sizes nq, nv) and recomputes the kinematics (for tests).
  void set_state(const Eigen::VectorXd& qpos, const Eigen::VectorXd& qvel);
  // Control steps per episode before truncation.
  int step_limit() const { return step_limit_; }

 protected:
  // A task on model (from model_file) that checks needs; obs_dim entries per observation.
  MujocoEnvironment(std::string name, ModelPtr model, std::string model_file,
                    const ModelRequirements& needs, Eigen::Index obs_dim, int n_sub_steps = 1,
                    int step_limit = 1000);
  // Sets the episode's initial qpos/qvel (and task state) from rng.
  virtual void initialize_episode(core::Rng& rng) = 0;
  // The observation of the current state.
  virtual Eigen::VectorXd observation() const = 0;
  // The reward of the current state (after a step).
  virtual double reward() const = 0;
  // Mutable state, for initialize_episode.
  mjData* mutable_data() { return data_.get(); }
  // The environment's own mutable copy of the model (made on the first call), for tasks that
  // change model values per episode; model() returns it from then on.
  mjModel* own_model();
  // dm_control's randomize_limited_and_rotational_joints: limited hinge and slide ~ U(range),
  // unlimited hinge ~ U(-pi, pi), unlimited ball joint a normalised N(0, I_4) quaternion, free
  // joint's quaternion a normalised U[0, 1)^4 (dm_control's draw; its position is kept); a
  // limited ball joint is an Error (no task here has one).
  void randomize_limited_and_rotational_joints(core::Rng& rng);

 private:
  struct DataDeleter {
    void operator()(mjData* d) const { mj_deleteData(d); }
  };
  std::string name_;
  ModelPtr model_;
  std::string model_file_;
  std::unique_ptr<mjData, DataDeleter> data_;
  mjModel* own_ = nullptr;  // model_ once own_model() made the copy
  BoxSpec obs_spec_, act_spec_;
  Eigen::VectorXd ctrl_mid_, ctrl_half_;  // ctrl = mid + half * action
  int n_sub_steps_;
  int step_limit_;
  int steps_ = 0;
  bool started_ = false;
};

// Uniform on [lo, hi) from the project's own uniform01.
double uniform(core::Rng& rng, double lo, double hi);

}  // namespace maxinfo::deep
