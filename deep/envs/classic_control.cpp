#include "maxinfo/deep/envs/classic_control.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "maxinfo/core/error.hpp"

namespace maxinfo::deep {
namespace {

constexpr double kPi = std::numbers::pi;

// Uniform on [lo, hi) from the project's own uniform01.
double uniform(core::Rng& rng, double lo, double hi) {
  return lo + (hi - lo) * core::uniform01(rng);
}

}  // namespace

double angle_normalize(double x) {
  // Python's ((x + pi) % (2 pi)) - pi: the remainder takes the divisor's sign
  double r = std::fmod(x + kPi, 2.0 * kPi);
  if (r < 0.0) r += 2.0 * kPi;
  return r - kPi;
}

double pendulum_step(const PendulumParams& p, PendulumState& s, double u) {
  // reward of the state before the step (gym computes costs first)
  const double th = angle_normalize(s.theta);
  const double reward = -(th * th + 0.1 * s.theta_dot * s.theta_dot + 0.001 * u * u);
  // semi-implicit Euler: velocity first, clipped, then the angle with the new velocity
  double thdot = s.theta_dot +
                 (3.0 * p.g / (2.0 * p.l) * std::sin(s.theta) + 3.0 / (p.m * p.l * p.l) * u) * p.dt;
  thdot = std::clamp(thdot, -p.max_speed, p.max_speed);
  s.theta = s.theta + thdot * p.dt;
  s.theta_dot = thdot;
  return reward;
}

GymPendulum::GymPendulum(const PendulumParams& params)
    : params_(params),
      obs_spec_{Eigen::Vector3d(-1.0, -1.0, -params.max_speed),
                Eigen::Vector3d(1.0, 1.0, params.max_speed)},
      act_spec_(unit_action_spec(1)) {}

Eigen::VectorXd GymPendulum::observation() const {
  return Eigen::Vector3d(std::cos(state_.theta), std::sin(state_.theta), state_.theta_dot);
}

Eigen::VectorXd GymPendulum::reset(std::uint64_t seed) {
  core::Rng rng = core::make_rng(seed, {core::stream_id(core::StreamPurpose::problem)});
  state_.theta = uniform(rng, -kPi, kPi);
  state_.theta_dot = uniform(rng, -1.0, 1.0);
  started_ = true;
  return observation();
}

StepResult GymPendulum::step(const Eigen::VectorXd& action) {
  if (!started_) fail(name() + ": step() before reset()");
  const Eigen::VectorXd a = checked_clipped_action(act_spec_, action, name());
  StepResult r;
  r.reward = pendulum_step(params_, state_, params_.max_torque * a[0]);
  r.observation = observation();
  return r;
}

GymMountainCar::GymMountainCar(const MountainCarParams& params)
    : params_(params),
      obs_spec_{Eigen::Vector2d(params.min_position, -params.max_speed),
                Eigen::Vector2d(params.max_position, params.max_speed)},
      act_spec_(unit_action_spec(1)) {}

Eigen::VectorXd GymMountainCar::observation() const {
  return Eigen::Vector2d(state_.position, state_.velocity);
}

Eigen::VectorXd GymMountainCar::reset(std::uint64_t seed) {
  core::Rng rng = core::make_rng(seed, {core::stream_id(core::StreamPurpose::problem)});
  state_.position = uniform(rng, -0.6, -0.4);
  state_.velocity = 0.0;
  started_ = true;
  done_ = false;
  return observation();
}

StepResult GymMountainCar::step(const Eigen::VectorXd& action) {
  if (!started_) fail(name() + ": step() before reset()");
  if (done_) fail(name() + ": step() after the episode terminated; call reset() first");
  const double force = checked_clipped_action(act_spec_, action, name())[0];
  const MountainCarParams& p = params_;
  double v = state_.velocity + force * p.power - 0.0025 * std::cos(3.0 * state_.position);
  v = std::clamp(v, -p.max_speed, p.max_speed);
  double x = std::clamp(state_.position + v, p.min_position, p.max_position);
  if (x == p.min_position && v < 0.0) v = 0.0;
  state_ = {x, v};
  StepResult r;
  r.terminated = x >= p.goal_position && v >= p.goal_velocity;
  done_ = r.terminated;
  // gym squares the raw action; ours is clipped to [-1, 1] first (the same for SAC's tanh)
  r.reward = (r.terminated ? 100.0 : 0.0) - 0.1 * force * force;
  r.observation = observation();
  return r;
}

}  // namespace maxinfo::deep
