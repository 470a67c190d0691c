#pragma once

// dm_control's quadruped tasks on our own MJCF (deep/assets/quadruped.xml); see docs/theory.md
// §5.8.
//
// quadruped-walk and quadruped-run are dm_control's Move task at desired speed .5 and 5: 4 physics
// steps of .005 s per control step of .02 s, 1000 steps (20 s). Observation (78 for the quadruped;
// dm_control's egocentric_state, torso_velocity, torso_upright, imu, force_torque, in that order):
// the hinges' qpos then qvel (joint order), act, the torso velocimeter, the torso's zz, the gyro
// and accelerometer sensors (sensor order), asinh of the force and torque sensors (sensor order).
// Reward upright · move: upright = tolerance(zz, (1, ∞), margin 2, linear, value 0) = (1 + zz)/2,
// move = tolerance(velocimeter x, (speed, ∞), margin speed, linear, value .5). An episode starts
// with the root at a normalised N(0, I_4) orientation, at the lowest height on a 1 cm ladder from
// 0 at which nothing touches (dm_control's _find_non_contacting_height), all else at rest.
//
// dm_control compiles its quadruped.xml after editing it (make_model): for walk and run the floor
// is set to time limit × speed (10, 100) and the walls, ball, target, terrain geom and rangefinder
// sensors are removed. quadruped_walk_run_xml() does that edit on the XML text, and the tasks'
// registry load (load_quadruped_model) compiles the result, so that env.model can be dm_control's
// own file (with its ./common includes) or ours, which lacks those elements already.

#include <string>
#include <vector>

#include "maxinfo/deep/envs/mujoco_env.hpp"
#include "maxinfo/deep/envs/registry.hpp"

namespace maxinfo::deep {

// The registry entries of the quadruped tasks (registry.cpp adds them to the built-in tasks).
std::vector<EnvironmentEntry> quadruped_entries();

// dm_control's make_model(floor_size) for walk and run, as an edit of the MJCF text of file: the
// size of geom 'floor' set to "S S .5"; geoms wall_px, wall_py, wall_nx, wall_ny, terrain, body
// ball (with what it holds) and site target removed, all of them or none (a file without any, such
// as ours); every <rangefinder> element removed; all else, comments included, kept as written.
// UsageError naming file and what was not found when it lacks geom 'floor' or holds only some of
// the named elements, or naming the line when the text is not well-formed.
std::string quadruped_walk_run_xml(const std::string& text, double floor_size,
                                   const std::string& file);

// Compiles file after quadruped_walk_run_xml: the edited text is handed to MuJoCo in memory (an
// mjVFS), so that its relative includes resolve against file's folder and nothing is written;
// UsageError naming file when it is missing, cannot be read or does not compile.
ModelPtr load_quadruped_model(const std::string& file, double floor_size);

// dm_control's quadruped Move task (quadruped-walk, quadruped-run); see the file comment.
class QuadrupedMove : public MujocoEnvironment {
 public:
  // The task called name at desired_speed on model; needs the free joint 'root', body 'torso' and
  // the 3-dimensional sensor 'velocimeter', a timestep that divides .02 s.
  QuadrupedMove(ModelPtr model, std::string model_file, std::string name, double desired_speed);
  // The speed from which the move factor is 1.
  double desired_speed() const { return speed_; }
  // dm_control's torso_upright: the torso z-axis's world z component (xmat zz).
  double torso_upright() const;
  // dm_control's torso_velocity: the velocimeter reading (the torso's velocity in its frame).
  Eigen::Vector3d torso_velocity() const;
  // The upright factor of the reward at the current state: (1 + torso_upright) / 2, 1 from 1 on.
  double upright_factor() const;
  // The move factor of the reward at the current state (see the file comment).
  double move_factor() const;
  // The reward of the current state, upright_factor() · move_factor().
  double reward() const override;

 protected:
  void initialize_episode(core::Rng& rng) override;
  Eigen::VectorXd observation() const override;

 private:
  // What the base needs to know from the model before construction.
  struct Layout {
    Eigen::Index obs_dim = 0;
    int n_sub_steps = 1;
    int step_limit = 1;
  };
  static Layout layout_of(const ModelPtr& model, const std::string& file);
  QuadrupedMove(const Layout& layout, ModelPtr model, std::string model_file, std::string name,
                double desired_speed);
  // Places the root at orientation (a unit quaternion) at the lowest contact-free height.
  void find_non_contacting_height(const double* orientation);

  double speed_;
  int root_qpos_, torso_body_, velocimeter_adr_;
  std::vector<int> hinge_qpos_, hinge_dof_;
  std::vector<int> imu_index_, force_torque_index_;  // sensordata indices, in sensor order
};

}  // namespace maxinfo::deep
