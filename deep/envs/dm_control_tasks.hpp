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

// finger-spin and finger-turn_{easy,hard}: 2 physics steps of 0.01 s per control step. obs
// (proximal and distal angles, the spinner tip's x and z from the hinge, the three joint
// velocities, log1p of the two touch sensors) and, for turn, the target's x and z from the hinge
// and the signed distance tip to target surface; all read from the model's sensors. spin:
// reward 1 iff the hinge turns at <= −15 rad/s; the spinner's damping is .03 (the model's .5
// otherwise). turn: reward 1 iff the tip is inside the target (radius .07 easy, .03 hard),
// placed each episode at angle ~ U(−π, π) on the circle of radius .13 around the hinge. Episodes
// start from joint angles drawn (randomize_limited_and_rotational_joints) until nothing touches.
// The environment changes its own copy of the model (damping, target site), never the shared one.
class Finger : public MujocoEnvironment {
 public:
  // The spin task (target_radius 0) or a turn task on model (needs joints proximal, distal and
  // hinge, actuators proximal and distal, geom cap1, sites tip, target, touchtop and touchbottom,
  // and dm_control's sensors proximal, distal, proximal_velocity, distal_velocity,
  // hinge_velocity, tip, target, spinner, touchtop, touchbottom).
  Finger(ModelPtr model, std::string model_file, std::string name, double target_radius);
  // The signed distance of the tip to the target's surface (negative inside).
  double dist_to_target() const;

 protected:
  void initialize_episode(core::Rng& rng) override;
  Eigen::VectorXd observation() const override;
  double reward() const override;

 private:
  double target_radius_;  // 0: spin
  int hinge_joint_, target_site_, cap1_geom_;
  int proximal_adr_, distal_adr_, proximal_vel_adr_, distal_vel_adr_, hinge_vel_adr_;
  int tip_adr_, target_adr_, spinner_adr_, touchtop_adr_, touchbottom_adr_;
};

// hopper-stand and hopper-hop: 4 physics steps of 0.005 s per control step; obs (qpos[1:],
// qvel, log1p of the toe and heel touch sensors). standing = 1 iff the torso's centre of mass is
// .6 to 2 above the foot's; stand: standing · (4 + small control)/5; hop: standing ·
// tolerance(torso subtree x velocity, (2, inf), margin 1, linear, value .5). Episodes start
// with the limited joints ~ U(range) and rooty ~ U(−π, π).
class Hopper : public MujocoEnvironment {
 public:
  // The task on model (needs joints rootx, rootz, rooty, waist, hip, knee, ankle, actuators
  // waist, hip, knee, ankle, bodies torso and foot, sensors torso_subtreelinvel, touch_toe,
  // touch_heel; nq = nv = 7).
  Hopper(ModelPtr model, std::string model_file, bool hopping);
  // The torso's centre-of-mass height above the foot's.
  double height() const;

 protected:
  void initialize_episode(core::Rng& rng) override;
  Eigen::VectorXd observation() const override;
  double reward() const override;

 private:
  bool hopping_;
  int torso_body_, foot_body_, speed_adr_, toe_adr_, heel_adr_;
};

// walker-stand, walker-walk and walker-run: 10 physics steps of 0.0025 s per control step; obs
// (xx and xz of every body's frame but the world's, the torso's height, qvel). stand reward
// (3 · tolerance(torso z, (1.2, inf), margin .6) + (1 + torso zz)/2)/4; walk (speed 1) and run
// (8) multiply it by (5 · tolerance(torso subtree x velocity, (speed, inf), margin speed/2,
// linear, value .5) + 1)/6. Episodes start with the limited joints ~ U(range), rooty ~ U(−π, π).
class Walker : public MujocoEnvironment {
 public:
  // The task (move_speed 0: stand) on model (needs joints rootz, rootx, rooty, right_hip,
  // right_knee, right_ankle, left_hip, left_knee, left_ankle, the six actuators of those joints,
  // body torso, sensor torso_subtreelinvel; nq = nv = 9, 8 bodies).
  Walker(ModelPtr model, std::string model_file, std::string name, double move_speed);

 protected:
  void initialize_episode(core::Rng& rng) override;
  Eigen::VectorXd observation() const override;
  double reward() const override;

 private:
  double move_speed_;
  int torso_body_, speed_adr_;
};

}  // namespace maxinfo::deep
