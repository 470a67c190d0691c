#pragma once

// dm_control suite tasks on our own MJCF files (deep/assets), rewards and observations as
// dm_control defines them (docs/theory.md §5.8). All have 1000 control
// steps per episode and one physics step per control step.

#include "maxinfo/deep/envs/mujoco_env.hpp"

namespace maxinfo::deep {

// pendulum-swingup: reward 1 iff the pole is within 8 degrees of upright; obs (zz, xz, qvel).
class PendulumSwingup : public MujocoEnvironment {
 public:
  // The task on model (needs joint hinge, actuator torque, body pole).
  PendulumSwingup(ModelPtr model, std::string model_file);

 protected:
  void initialize_episode(core::Rng& rng) override;
  Eigen::VectorXd observation() const override;
  double reward() const override;

 private:
  int hinge_qpos_, hinge_dof_, pole_body_;
};

// cartpole-{balance,swingup}[_sparse]: obs (cart x, pole zz, pole xz, qvel); dense reward
// upright * centered * small_control * small_velocity, sparse reward 1 iff |x| <= .25 and
// cos(theta) >= .995.
class Cartpole : public MujocoEnvironment {
 public:
  // The task on model (needs joints slider and hinge_1, actuator slide, body pole_1).
  Cartpole(ModelPtr model, std::string model_file, bool swing_up, bool sparse);

 protected:
  void initialize_episode(core::Rng& rng) override;
  Eigen::VectorXd observation() const override;
  double reward() const override;

 private:
  bool swing_up_, sparse_;
  int slider_qpos_, hinge_qpos_, slider_dof_, hinge_dof_, pole_body_;
};

// point_mass-easy: reward tolerance(|mass - target|, (0, .015), margin .015) times the small
// control factor (mean quadratic tolerance of ctrl + 4) / 5; obs (qpos, qvel).
class PointMass : public MujocoEnvironment {
 public:
  // The task on model (needs joints root_x and root_y, actuators t1 and t2, geoms pointmass and
  // target).
  PointMass(ModelPtr model, std::string model_file);

 protected:
  void initialize_episode(core::Rng& rng) override;
  Eigen::VectorXd observation() const override;
  double reward() const override;

 private:
  int mass_geom_, target_geom_;
};

// reacher-{easy,hard}: sparse reward 1 iff the finger is within target radius + finger radius
// of the target in the plane; obs (qpos, finger-to-target xy, qvel). The target lives in the
// task (not in the shared model), drawn at angle ~ U(0, 2 pi), radius ~ U(.05, .2).
class Reacher : public MujocoEnvironment {
 public:
  // The task on model with target radius target_size (.05 easy, .015 hard); needs joints
  // shoulder and wrist, actuators shoulder and wrist, geom finger.
  Reacher(ModelPtr model, std::string model_file, std::string name, double target_size);
  // The current target position (x, y).
  Eigen::Vector2d target() const { return target_; }

 protected:
  void initialize_episode(core::Rng& rng) override;
  Eigen::VectorXd observation() const override;
  double reward() const override;

 private:
  double target_size_;
  int finger_geom_;
  Eigen::Vector2d target_ = Eigen::Vector2d::Zero();
};

// acrobot-swingup[_sparse]: obs (xz of upper_arm and lower_arm, zz of both, qvel); reward
// tolerance(|target − tip|, (0, target radius), margin 1) dense, margin 0 sparse. Episodes start
// with shoulder and elbow ~ U(−π, π).
class Acrobot : public MujocoEnvironment {
 public:
  // The task on model (needs joints shoulder and elbow, actuator elbow, bodies upper_arm and
  // lower_arm, sites tip and target).
  Acrobot(ModelPtr model, std::string model_file, bool sparse);
  // The tip's distance to the target.
  double to_target() const;

 protected:
  void initialize_episode(core::Rng& rng) override;
  Eigen::VectorXd observation() const override;
  double reward() const override;

 private:
  bool sparse_;
  int shoulder_qpos_, elbow_qpos_, upper_body_, lower_body_, tip_site_, target_site_;
};

// ball_in_cup-catch: obs (qpos, qvel) of cup_x, cup_z, ball_x, ball_z (8); reward 1 iff the
// ball's centre lies inside the cup's target box shrunk by the ball's radius, in x and z. 10
// physics steps of 0.002 s per control step. Episodes start with the ball ~ (U(−.2, .2),
// U(.2, .5)), drawn again until nothing touches.
class BallInCup : public MujocoEnvironment {
 public:
  // The task on model (needs joints cup_x, cup_z, ball_x, ball_z, actuators x and z, body ball,
  // geom ball, site target).
  BallInCup(ModelPtr model, std::string model_file);
  // Whether the ball is in the target (the reward, for the current state).
  bool in_target() const;

 protected:
  void initialize_episode(core::Rng& rng) override;
  Eigen::VectorXd observation() const override;
  double reward() const override;

 private:
  int ball_x_qpos_, ball_z_qpos_, ball_body_, ball_geom_, target_site_;
};

// cheetah-run: reward tolerance(torso subtree x velocity, (10, inf), margin 10, linear, value 0)
// = clip(v / 10, 0, 1), read from the model's subtreelinvel sensor on the torso; obs (qpos[1:],
// qvel). Episodes start with the limited joints ~ U(range), then 200 physics steps (ctrl 0) to
// settle, then time 0.
class CheetahRun : public MujocoEnvironment {
 public:
  // The task on model (needs joints rootx, rootz, rooty, bthigh, bshin, bfoot, fthigh, fshin,
  // ffoot, the actuators bthigh to ffoot, body torso with a subtreelinvel sensor, nq = nv = 9).
  CheetahRun(ModelPtr model, std::string model_file);
  // The torso's subtree linear velocity along x, as the reward reads it.
  double speed() const;

 protected:
  void initialize_episode(core::Rng& rng) override;
  Eigen::VectorXd observation() const override;
  double reward() const override;

 private:
  int speed_adr_;  // sensordata index of the torso subtreelinvel x
};

}  // namespace maxinfo::deep
