#pragma once

// Classic control without MuJoCo, exactly as Gymnasium defines them (Pendulum-v1,
// MountainCarContinuous-v0), in double precision. Episode lengths (200 and 999 steps) are
// applied by make_environment() with a TimeLimit wrapper, as gym's registry does.

#include <cstdint>

#include "maxinfo/core/rng.hpp"
#include "maxinfo/deep/envs/environment.hpp"

namespace maxinfo::deep {

// Gym Pendulum-v1 constants (read-only "model").
struct PendulumParams {
  double g = 10.0;          // gravity (gym's default g=10)
  double m = 1.0;           // mass
  double l = 1.0;           // length
  double dt = 0.05;         // time step
  double max_speed = 8.0;   // |theta_dot| clip
  double max_torque = 2.0;  // torque = max_torque * action
};

// Gym Pendulum-v1 state (theta = 0 upright, not wrapped).
struct PendulumState {
  double theta = 0.0;      // angle from upright
  double theta_dot = 0.0;  // angular velocity
};

// One gym pendulum step from s with torque u (already clipped); the reward of the step.
double pendulum_step(const PendulumParams& p, PendulumState& s, double u);

// Gym's angle_normalize: x wrapped to [-pi, pi).
double angle_normalize(double x);

// Gym Pendulum-v1: obs (cos theta, sin theta, theta_dot), action a -> torque 2a,
// reward -(angle_normalize(theta)^2 + 0.1 theta_dot^2 + 0.001 u^2), never terminates.
class GymPendulum : public Environment {
 public:
  // A pendulum with the given constants.
  explicit GymPendulum(const PendulumParams& params = {});
  // "pendulum".
  std::string name() const override { return "pendulum"; }
  // (cos, sin, theta_dot) in [-1, 1] x [-1, 1] x [-8, 8].
  const BoxSpec& observation_spec() const override { return obs_spec_; }
  // [-1, 1] (scaled to +-max_torque).
  const BoxSpec& action_spec() const override { return act_spec_; }
  // theta ~ U(-pi, pi), theta_dot ~ U(-1, 1).
  Eigen::VectorXd reset(std::uint64_t seed) override;
  // One gym step.
  StepResult step(const Eigen::VectorXd& action) override;
  // The current state (for tests and plots).
  const PendulumState& state() const { return state_; }
  // Overwrites the state (for tests); the episode continues from it.
  void set_state(const PendulumState& s) { state_ = s; }
  // The constants.
  const PendulumParams& params() const { return params_; }

 private:
  Eigen::VectorXd observation() const;
  PendulumParams params_;
  PendulumState state_;
  BoxSpec obs_spec_, act_spec_;
  bool started_ = false;
};

// Gym MountainCarContinuous-v0 constants.
struct MountainCarParams {
  double min_position = -1.2;   // left wall
  double max_position = 0.6;    // right clip
  double max_speed = 0.07;      // |v| clip
  double goal_position = 0.45;  // success when x >= this ...
  double goal_velocity = 0.0;   // ... and v >= this
  double power = 0.0015;        // force scale
};

// Gym MountainCarContinuous-v0 state.
struct MountainCarState {
  double position = 0.0;  // x
  double velocity = 0.0;  // v
};

// Gym MountainCarContinuous-v0: obs (x, v), reward 100 on reaching the goal minus 0.1 a^2 per
// step, terminated at the goal.
class GymMountainCar : public Environment {
 public:
  // A mountain car with the given constants.
  explicit GymMountainCar(const MountainCarParams& params = {});
  // "mountaincar-continuous".
  std::string name() const override { return "mountaincar-continuous"; }
  // [-1.2, 0.6] x [-0.07, 0.07].
  const BoxSpec& observation_spec() const override { return obs_spec_; }
  // [-1, 1].
  const BoxSpec& action_spec() const override { return act_spec_; }
  // x ~ U(-0.6, -0.4), v = 0.
  Eigen::VectorXd reset(std::uint64_t seed) override;
  // One gym step; an error after termination until reset().
  StepResult step(const Eigen::VectorXd& action) override;
  // The current state.
  const MountainCarState& state() const { return state_; }
  // Overwrites the state (for tests).
  void set_state(const MountainCarState& s) { state_ = s; }

 private:
  Eigen::VectorXd observation() const;
  MountainCarParams params_;
  MountainCarState state_;
  BoxSpec obs_spec_, act_spec_;
  bool started_ = false;
  bool done_ = false;
};

}  // namespace maxinfo::deep
