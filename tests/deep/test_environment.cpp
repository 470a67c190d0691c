#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/rng.hpp"
#include "maxinfo/deep/envs/classic_control.hpp"
#include "maxinfo/deep/envs/environment.hpp"
#include "maxinfo/deep/envs/registry.hpp"

namespace maxinfo::deep {
namespace {

// A counting task: observation = steps taken, reward 1 per step, terminated at `end` steps.
class Counter : public Environment {
 public:
  explicit Counter(int end) : end_(end), spec_(unit_action_spec(2)) {}
  std::string name() const override { return "counter"; }
  const BoxSpec& observation_spec() const override { return spec_; }
  const BoxSpec& action_spec() const override { return spec_; }
  Eigen::VectorXd reset(std::uint64_t) override {
    n_ = 0;
    return Eigen::VectorXd::Zero(1);
  }
  StepResult step(const Eigen::VectorXd& a) override {
    last_action = a;
    ++n_;
    return {Eigen::VectorXd::Constant(1, n_), 1.0, n_ >= end_, false};
  }
  int physics_steps_per_step() const override { return 3; }
  Eigen::VectorXd last_action;

 private:
  int end_;
  int n_ = 0;
  BoxSpec spec_;
};

// ActionRepeat sums the inner rewards, stops early on termination, multiplies physics steps.
TEST(Wrappers, ActionRepeatSumsAndStopsEarly) {
  ActionRepeat env(std::make_unique<Counter>(5), 2);
  env.reset(0);
  const Eigen::VectorXd a = Eigen::Vector2d(0.1, 0.2);
  StepResult r = env.step(a);
  EXPECT_EQ(r.reward, 2.0);
  EXPECT_EQ(r.observation[0], 2.0);
  env.step(a);
  r = env.step(a);  // inner steps 5 (terminated) and no 6th
  EXPECT_EQ(r.reward, 1.0);
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(env.physics_steps_per_step(), 6);
  EXPECT_THROW(ActionRepeat(std::make_unique<Counter>(5), 0), UsageError);
}

// ActionCost subtracts K * ||clip(a)||_2 per wrapped step; inside ActionRepeat it is paid per
// inner step (exact to 1e-12); the inner task sees the clipped action.
TEST(Wrappers, ActionCostPerInnerStep) {
  auto counter = std::make_unique<Counter>(100);
  Counter* raw = counter.get();
  ActionRepeat env(std::make_unique<ActionCost>(std::move(counter), 0.5), 2);
  env.reset(0);
  StepResult r = env.step(Eigen::Vector2d(0.6, 0.8));  // norm 1
  EXPECT_NEAR(r.reward, 2.0 * (1.0 - 0.5), 1e-12);
  r = env.step(Eigen::Vector2d(3.0, 0.0));  // clipped to (1, 0)
  EXPECT_NEAR(r.reward, 2.0 * (1.0 - 0.5), 1e-12);
  EXPECT_EQ(raw->last_action, Eigen::Vector2d(1.0, 0.0));
  EXPECT_THROW(ActionCost(std::make_unique<Counter>(1), -0.1), UsageError);
  EXPECT_THROW(env.step(Eigen::Vector2d(NAN, 0.0)), Error);
  EXPECT_THROW(env.step(Eigen::VectorXd::Zero(3)), Error);
}

// TimeLimit truncates (never terminates) at max_steps, refuses further steps, resets the count.
TEST(Wrappers, TimeLimitTruncates) {
  TimeLimit env(std::make_unique<Counter>(100), 3);
  for (int episode = 0; episode < 2; ++episode) {
    env.reset(episode);
    EXPECT_FALSE(env.step(Eigen::Vector2d::Zero()).truncated);
    EXPECT_FALSE(env.step(Eigen::Vector2d::Zero()).truncated);
    const StepResult r = env.step(Eigen::Vector2d::Zero());
    EXPECT_TRUE(r.truncated);
    EXPECT_FALSE(r.terminated);
    EXPECT_THROW(env.step(Eigen::Vector2d::Zero()), Error);
  }
}

// Runs `steps` steps with actions drawn from a fixed stream; returns obs and rewards in a row.
std::vector<double> rollout(Environment& env, std::uint64_t seed, int steps) {
  std::vector<double> out;
  core::Rng rng = core::make_rng(99, {7});
  Eigen::VectorXd obs = env.reset(seed);
  out.insert(out.end(), obs.data(), obs.data() + obs.size());
  for (int t = 0; t < steps; ++t) {
    Eigen::VectorXd a(env.action_spec().size());
    for (Eigen::Index i = 0; i < a.size(); ++i) a[i] = 2.4 * core::uniform01(rng) - 1.2;
    const StepResult r = env.step(a);
    out.insert(out.end(), r.observation.data(), r.observation.data() + r.observation.size());
    out.push_back(r.reward);
    if (r.terminated || r.truncated) break;
  }
  return out;
}

// Same seed and actions: bit-identical; another seed: a different start.
TEST(ClassicControl, DeterministicUnderASeed) {
  for (const char* name : {"pendulum", "mountaincar-continuous"}) {
    SCOPED_TRACE(name);
    auto a = make_environment(name);
    auto b = make_environment(name);
    EXPECT_EQ(rollout(*a, 3, 300), rollout(*b, 3, 300));
    EXPECT_NE(rollout(*a, 3, 5), rollout(*b, 4, 5));
  }
}

// Gym lengths: pendulum truncates at 200, mountaincar at 999 (when the goal is not reached).
TEST(ClassicControl, GymEpisodeLengths) {
  for (auto [name, length] :
       {std::pair{"pendulum", 200}, std::pair{"mountaincar-continuous", 999}}) {
    auto env = make_environment(name);
    env->reset(1);
    int t = 0;
    StepResult r;
    do {
      r = env->step(Eigen::VectorXd::Zero(1));  // zero force never reaches the goal
      ++t;
    } while (!r.truncated && !r.terminated);
    EXPECT_EQ(t, length) << name;
    EXPECT_TRUE(r.truncated);
    EXPECT_FALSE(r.terminated);
  }
  EXPECT_THROW(make_environment("pendulum", "x.xml"), UsageError);
  EXPECT_THROW(make_environment("acrobot"), UsageError);
}

// Pendulum reward -(norm(theta)^2 + .1 thdot^2 + .001 u^2) of the pre-step state, u = 2a;
// dynamics as gym (exact to 1e-12); obs (cos, sin, thdot).
TEST(ClassicControl, PendulumClosedForms) {
  GymPendulum env;
  env.reset(0);
  env.set_state({3.5, -2.0});
  const StepResult r = env.step(Eigen::VectorXd::Constant(1, 0.75));
  const double th = 3.5 - 2.0 * std::numbers::pi, u = 1.5;
  EXPECT_NEAR(r.reward, -(th * th + 0.1 * 4.0 + 0.001 * u * u), 1e-12);
  const double thdot = -2.0 + (15.0 * std::sin(3.5) + 3.0 * u) * 0.05;
  EXPECT_NEAR(env.state().theta_dot, thdot, 1e-12);
  EXPECT_NEAR(env.state().theta, 3.5 + thdot * 0.05, 1e-12);
  EXPECT_NEAR(r.observation[0], std::cos(env.state().theta), 1e-12);
  EXPECT_NEAR(r.observation[1], std::sin(env.state().theta), 1e-12);
  EXPECT_NEAR(angle_normalize(-std::numbers::pi), -std::numbers::pi, 1e-15);
  EXPECT_NEAR(angle_normalize(7.0), 7.0 - 2.0 * std::numbers::pi, 1e-12);
  // speed clip at 8
  env.set_state({1.5, 7.9});
  env.step(Eigen::VectorXd::Constant(1, 1.0));
  EXPECT_EQ(env.state().theta_dot, 8.0);
}

// Gym's integrator is semi-implicit Euler (velocity first), a symplectic map: for
// H = thdot^2/2 + k cos(theta), k = 3g/(2l) (energy per unit inertia), the modified energy
// H~ = H + (h/2) thdot f(theta), f = k sin(theta), stays within O(h^2) of its start (no drift),
// so |H - H0| <= (h/2)(|thdot f|_t + |thdot f|_0) + O(h^2). Checked over 200 steps (10 s) of a
// large swing with zero torque: |H~ - H~0| <= 0.1 h^2 k^2 = 0.056 (H0 = -6.1, swing
// amplitude ~ 30), and the first-order bound on H with the same slack.
TEST(ClassicControl, PendulumWithoutTorqueConservesEnergy) {
  GymPendulum env;
  env.reset(0);
  env.set_state({2.0, 0.5});
  const PendulumParams& p = env.params();
  const double k = 3.0 * p.g / (2.0 * p.l), h = p.dt;
  auto energy = [&](const PendulumState& s) {
    return 0.5 * s.theta_dot * s.theta_dot + k * std::cos(s.theta);
  };
  auto correction = [&](const PendulumState& s) {
    return 0.5 * h * s.theta_dot * k * std::sin(s.theta);
  };
  const PendulumState s0 = env.state();
  const double h0 = energy(s0), mod0 = h0 + correction(s0);
  // O(h^2) slack: 0.1 h^2 k^2 (= 0.056 here; k ~ omega^2 sets the scale; measured 0.017)
  const double slack = 0.1 * h * h * k * k;
  double worst_mod = 0.0, worst = 0.0;
  for (int t = 0; t < 200; ++t) {
    env.step(Eigen::VectorXd::Zero(1));
    const PendulumState& s = env.state();
    ASSERT_LT(std::abs(s.theta_dot), p.max_speed);  // the speed clip never acts
    worst_mod = std::max(worst_mod, std::abs(energy(s) + correction(s) - mod0));
    const double first_order = std::abs(correction(s)) + std::abs(correction(s0));
    worst = std::max(worst, std::abs(energy(s) - h0) - first_order);
  }
  EXPECT_LT(worst_mod, slack);
  EXPECT_LT(worst, slack);
  RecordProperty("modified_energy_error", std::to_string(worst_mod));
  std::printf("gym pendulum: max |H~-H~0| = %.3g (bound %.3g), H0 = %.3f\n", worst_mod, slack, h0);
}

// Mountain car: force clip, the -0.1 a^2 cost, the left wall, 100 at the goal (terminated).
TEST(ClassicControl, MountainCarClosedForms) {
  GymMountainCar env;
  env.reset(0);
  env.set_state({-0.5, 0.01});
  StepResult r = env.step(Eigen::VectorXd::Constant(1, 0.5));
  const double v = 0.01 + 0.5 * 0.0015 - 0.0025 * std::cos(3.0 * -0.5);
  EXPECT_NEAR(env.state().velocity, v, 1e-15);
  EXPECT_NEAR(env.state().position, -0.5 + v, 1e-15);
  EXPECT_NEAR(r.reward, -0.1 * 0.25, 1e-15);
  r = env.step(Eigen::VectorXd::Constant(1, 2.0));  // clipped to 1
  EXPECT_NEAR(r.reward, -0.1, 1e-15);
  env.set_state({-1.19, -0.05});
  env.step(Eigen::VectorXd::Zero(1));
  EXPECT_EQ(env.state().position, -1.2);
  EXPECT_EQ(env.state().velocity, 0.0);
  env.set_state({0.44, 0.05});
  r = env.step(Eigen::VectorXd::Constant(1, 1.0));
  EXPECT_TRUE(r.terminated);
  EXPECT_NEAR(r.reward, 100.0 - 0.1, 1e-12);
  EXPECT_THROW(env.step(Eigen::VectorXd::Zero(1)), Error);
  const Eigen::VectorXd obs = env.reset(5);
  EXPECT_GE(obs[0], -0.6);
  EXPECT_LT(obs[0], -0.4);
  EXPECT_EQ(obs[1], 0.0);
}

}  // namespace
}  // namespace maxinfo::deep
