#pragma once

// dm_control's humanoid tasks on our own MJCF (deep/assets/humanoid.xml); see docs/theory.md §5.8.
//
// humanoid-{stand,walk,run}: control steps of 0.025 s (5 physics steps of the MJCF's 0.005 s),
// 1000 per episode (25 s). Observation (67): joint angles qpos[7:] (21), head height (1), the
// hands' and feet's positions relative to the torso in the torso's frame (left hand, left foot,
// right hand, right foot: 12), the torso's z-axis row zx, zy, zz (3), the torso subtree's
// linear velocity (sensor torso_subtreelinvel, 3), qvel (27). Reward small_control · standing ·
// upright · (stand: dont_move; walk, run: (5 move + 1) / 6) with dm_control's tolerances:
// standing of the head height (1.4, ∞) margin .35, upright of the torso's zz (.9, ∞) linear
// margin 1.9, small_control (4 + mean quadratic tolerance of ctrl) / 5, dont_move the mean
// gaussian tolerance of the com velocity's x and y (margin 2), move the linear tolerance of its
// horizontal speed (speed, ∞) with margin speed (1 walk, 10 run). Episodes start with every
// hinge ~ U(range) and the root's quaternion a normalised U[0, 1)^4, drawn again until nothing
// touches.

#include <vector>

#include <Eigen/Core>

#include "maxinfo/deep/envs/mujoco_env.hpp"
#include "maxinfo/deep/envs/registry.hpp"

namespace maxinfo::deep {

// humanoid-stand (move_speed 0), humanoid-walk (1), humanoid-run (10).
class Humanoid : public MujocoEnvironment {
 public:
  // The task called name on model (needs bodies torso, head, left_hand, left_foot, right_hand,
  // right_foot, sensor torso_subtreelinvel of 3 values, a free joint first, nq 28 and nv 27).
  Humanoid(ModelPtr model, std::string model_file, std::string name, double move_speed);
  // The head body's height, xpos[head].z.
  double head_height() const;
  // The torso's zz, the z-component of its z-axis.
  double torso_upright() const;
  // The torso subtree's linear velocity (sensor torso_subtreelinvel).
  Eigen::Vector3d center_of_mass_velocity() const;
  // Left hand, left foot, right hand, right foot relative to the torso, in its frame (12).
  Eigen::VectorXd extremities() const;

 protected:
  void initialize_episode(core::Rng& rng) override;
  Eigen::VectorXd observation() const override;
  double reward() const override;

 private:
  double move_speed_;
  int torso_body_, head_body_, com_velocity_adr_;
  std::vector<int> limb_bodies_;  // left hand, left foot, right hand, right foot
};

// The registry entries of the humanoid tasks (registry.cpp adds them to the built-in tasks).
std::vector<EnvironmentEntry> humanoid_entries();

}  // namespace maxinfo::deep
