#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "asset_variant.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/rng.hpp"
#include "maxinfo/deep/envs/dm_control_tasks.hpp"
#include "maxinfo/deep/envs/registry.hpp"
#include "maxinfo/deep/envs/rewards.hpp"

namespace maxinfo::deep {
namespace {

// Every registered MuJoCo task (those with an MJCF asset).
std::vector<std::string> mujoco_tasks() {
  std::vector<std::string> out;
  for (const std::string& name : environment_names())
    if (!environment_info(name).asset.empty()) out.push_back(name);
  return out;
}

// One of our assets with `from` replaced by `to`, written to the temp file `file`; its path.
std::string variant(const std::string& asset, const std::string& from, const std::string& to,
                    const std::string& file) {
  return asset_variant(asset, from, to, std::filesystem::temp_directory_path() / file);
}

// Observations and rewards of a seeded episode prefix under fixed random actions.
std::vector<double> rollout(Environment& env, std::uint64_t seed, int steps) {
  std::vector<double> out;
  core::Rng rng = core::make_rng(5, {1});
  Eigen::VectorXd obs = env.reset(seed);
  out.insert(out.end(), obs.data(), obs.data() + obs.size());
  for (int t = 0; t < steps; ++t) {
    Eigen::VectorXd a(env.action_spec().size());
    for (Eigen::Index i = 0; i < a.size(); ++i) a[i] = 2.0 * core::uniform01(rng) - 1.0;
    const StepResult r = env.step(a);
    EXPECT_GE(r.reward, 0.0);
    EXPECT_LE(r.reward, 1.0);
    out.insert(out.end(), r.observation.data(), r.observation.data() + r.observation.size());
    out.push_back(r.reward);
  }
  return out;
}

// Every task: bit-identical under one seed, different under another; specs as dm_control.
TEST(MujocoTasks, DeterministicUnderASeed) {
  const std::vector<std::string> tasks = mujoco_tasks();
  EXPECT_EQ(tasks.size(), 25u);  // the dm_control tasks
  for (const std::string& name : tasks) {
    SCOPED_TRACE(name);
    auto a = make_environment(name);
    auto b = make_environment(name);
    EXPECT_EQ(a->name(), name);
    EXPECT_EQ(rollout(*a, 11, 100), rollout(*b, 11, 100));
    EXPECT_NE(rollout(*a, 11, 3), rollout(*b, 12, 3));
    EXPECT_EQ(a->action_spec().low, Eigen::VectorXd::Constant(a->action_spec().size(), -1.0));
  }
  EXPECT_EQ(make_environment("pendulum-swingup")->observation_spec().size(), 3);
  EXPECT_EQ(make_environment("cartpole-swingup")->observation_spec().size(), 5);
  EXPECT_EQ(make_environment("point_mass-easy")->action_spec().size(), 2);
  EXPECT_EQ(make_environment("reacher-hard")->observation_spec().size(), 6);
  EXPECT_EQ(make_environment("cheetah-run")->observation_spec().size(), 17);
  // dm_control's acrobot: orientations (4) and velocity (2); one actuator, the elbow
  EXPECT_EQ(make_environment("acrobot-swingup")->observation_spec().size(), 6);
  EXPECT_EQ(make_environment("acrobot-swingup")->action_spec().size(), 1);
  // dm_control's ball in cup: position (4) and velocity (4); motors x and z
  EXPECT_EQ(make_environment("ball_in_cup-catch")->observation_spec().size(), 8);
  EXPECT_EQ(make_environment("ball_in_cup-catch")->action_spec().size(), 2);
}

// dm_control's 1000-step limit truncates (bootstrap), never terminates; then step() refuses.
TEST(MujocoTasks, TruncatesAtTheTimeLimit) {
  auto env = make_environment("pendulum-swingup");
  env->reset(0);
  for (int t = 1; t <= 1000; ++t) {
    const StepResult r = env->step(Eigen::VectorXd::Zero(1));
    ASSERT_EQ(r.truncated, t == 1000) << t;
    ASSERT_FALSE(r.terminated);
  }
  EXPECT_THROW(env->step(Eigen::VectorXd::Zero(1)), Error);
}

// The mj_step1 after stepping: obs (zz, xz) are cos/sin of the *new* qpos (1e-12), and the
// pendulum reward is 1 iff within 8 degrees of upright.
TEST(MujocoTasks, PendulumKinematicsAreFreshAfterAStep) {
  PendulumSwingup env(
      load_mujoco_model(std::filesystem::path(MAXINFO_TEST_ASSET_DIR) / "pendulum.xml"),
      "pendulum.xml");
  env.reset(0);
  env.set_state(Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd::Zero(1));
  StepResult r = env.step(Eigen::VectorXd::Constant(1, 0.3));
  const double q = env.data()->qpos[0];
  EXPECT_NE(q, 1.0);
  EXPECT_NEAR(r.observation[0], std::cos(q), 1e-12);
  EXPECT_NEAR(r.observation[1], std::sin(q), 1e-12);
  EXPECT_EQ(r.reward, 0.0);
  env.set_state(Eigen::VectorXd::Constant(1, 0.05), Eigen::VectorXd::Zero(1));
  r = env.step(Eigen::VectorXd::Zero(1));
  EXPECT_EQ(r.reward, 1.0);
  EXPECT_NEAR(env.data()->ctrl[0], 0.0, 0.0);
  env.step(Eigen::VectorXd::Constant(1, 4.0));  // clipped before ctrl
  EXPECT_EQ(env.data()->ctrl[0], 1.0);
}

// Energy of the MuJoCo pendulum (hinge damping set to 0, no torque): I = 0.251, mgl = 0.5 g.
// Euler (semi-implicit, symplectic): the modified energy H~ = H - (h/2) thdot dV/dtheta stays
// within O(h^2) (bound 0.1 h^2 (mgl)^2 / I = 0.0038 J against |H| ~ 2 J) over 100 steps (2 s);
// RK4: |H - H0| <= 1e-5 mgl = 4.9e-5 J (measured 1.4e-6 J).
TEST(MujocoTasks, PendulumWithoutTorqueConservesEnergy) {
  const double g = 9.81, mgl = 1.0 * g * 0.5, inertia = 0.251;
  for (const std::string integrator : {"Euler", "RK4"}) {
    SCOPED_TRACE(integrator);
    std::string file = variant("pendulum.xml", "damping=\"0.1\"", "damping=\"0\"",
                               "maxinfo_pendulum_undamped.xml");
    file = variant(file, "integrator=\"Euler\"", "integrator=\"" + integrator + "\"",
                   "maxinfo_pendulum_" + integrator + ".xml");
    auto env = make_environment("pendulum-swingup", file);
    auto& pend = dynamic_cast<PendulumSwingup&>(*env);
    env->reset(0);
    pend.set_state(Eigen::VectorXd::Constant(1, 2.0), Eigen::VectorXd::Constant(1, 0.5));
    const double h = pend.model()->opt.timestep;
    auto energy = [&] {
      const double th = pend.data()->qpos[0], w = pend.data()->qvel[0];
      return 0.5 * inertia * w * w + mgl * std::cos(th);
    };
    auto correction = [&] {  // -(h/2) * thdot * dV/dtheta, V = mgl cos(theta)
      const double th = pend.data()->qpos[0], w = pend.data()->qvel[0];
      return 0.5 * h * w * mgl * std::sin(th);
    };
    const double e0 = energy(), m0 = e0 + correction();
    const double c0 = std::abs(correction());
    double worst = 0.0, worst_mod = 0.0, worst_first = 0.0;
    for (int t = 0; t < 100; ++t) {
      env->step(Eigen::VectorXd::Zero(1));
      worst = std::max(worst, std::abs(energy() - e0));
      worst_first = std::max(worst_first, std::abs(energy() - e0) - std::abs(correction()) - c0);
      worst_mod = std::max(worst_mod, std::abs(energy() + correction() - m0));
    }
    // MuJoCo's own energy agrees with ours (1e-9): the MJCF has the stated mass and inertia
    const mjData* d = pend.data();
    EXPECT_NEAR(d->energy[0] + d->energy[1], energy() + 1.0 * g * 0.6, 1e-9);
    if (integrator == "Euler") {
      const double bound = 0.1 * h * h * mgl * mgl / inertia;  // 0.0038 J; measured 0.0011 J
      EXPECT_LT(worst_mod, bound);
      EXPECT_LT(worst_first, bound);  // |H - H0| <= (h/2)(|w V'|_t + |w V'|_0) + O(h^2)
      std::printf("Euler: max|H-H0| = %.3g, max|H~-H~0| = %.3g (bound %.3g)\n", worst, worst_mod,
                  bound);
    } else {
      EXPECT_LT(worst, 1e-5 * mgl);
      std::printf("RK4: max|H-H0| = %.3g (bound %.3g)\n", worst, 1e-5 * mgl);
    }
  }
}

// cartpole-swingup: reward / (upright * centered * small_velocity), each computed from the
// observation with dm_control's closed forms, equals (5 - u^2)/5 for the clipped action u.
TEST(MujocoTasks, CartpoleSmallControlFactor) {
  auto env = make_environment("cartpole-swingup");
  env->reset(2);
  for (double u : {0.0, 0.3, -0.7, 1.0, 1.6, -3.0}) {
    const StepResult r = env->step(Eigen::VectorXd::Constant(1, u));
    const Eigen::VectorXd& o = r.observation;
    const double upright = (o[1] + 1.0) / 2.0;
    const double centered = (1.0 + std::pow(0.1, (o[0] / 2.0) * (o[0] / 2.0))) / 2.0;
    const double small_velocity = (1.0 + std::pow(0.1, (o[4] / 5.0) * (o[4] / 5.0))) / 2.0;
    const double uc = std::clamp(u, -1.0, 1.0);
    EXPECT_NEAR(r.reward / (upright * centered * small_velocity), (5.0 - uc * uc) / 5.0, 1e-12)
        << u;
  }
}

// Sparse cartpole: 1 iff |x| <= .25 and cos(theta) >= .995, from the observation.
TEST(MujocoTasks, CartpoleSparseIndicator) {
  for (const char* name : {"cartpole-balance_sparse", "cartpole-swingup_sparse"}) {
    auto env = make_environment(name);
    env->reset(4);
    int ones = 0;
    for (int t = 0; t < 200; ++t) {
      const StepResult r = env->step(Eigen::VectorXd::Constant(1, t % 7 == 0 ? 0.2 : 0.0));
      const bool in = std::abs(r.observation[0]) <= 0.25 && r.observation[1] >= 0.995;
      ASSERT_EQ(r.reward, in ? 1.0 : 0.0) << name << " t=" << t;
      ones += in;
    }
    if (std::string(name) == "cartpole-balance_sparse") {
      EXPECT_GT(ones, 0);
    }
  }
}

// env.model naming what it lacks; a load failure names the file and MuJoCo's message.
TEST(MujocoTasks, ModelOverrideErrors) {
  const std::string file = variant("cartpole.xml", "<joint name=\"hinge_1\"/>",
                                   "<joint name=\"hinge_a\"/>", "maxinfo_cartpole_nohinge.xml");
  try {
    make_environment("cartpole-swingup", file);
    FAIL() << "expected an error";
  } catch (const UsageError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("joint 'hinge_1'"), std::string::npos) << msg;
    EXPECT_NE(msg.find(file), std::string::npos) << msg;
    EXPECT_NE(msg.find("cartpole-swingup"), std::string::npos) << msg;
  }
  const std::string twice =
      variant(file, "name=\"slide\"", "name=\"push\"", "maxinfo_cartpole_noslide.xml");
  try {
    make_environment("cartpole-swingup", twice);
    FAIL() << "expected an error";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("joint 'hinge_1', actuator 'slide'"), std::string::npos)
        << e.what();
  }
  // 2.2.2 rejects a range without limited (autolimits defaults to false)
  const std::string bad =
      variant("cartpole.xml", "limited=\"true\" range", "range", "maxinfo_cartpole_nolimited.xml");
  try {
    make_environment("cartpole-swingup", bad);
    FAIL() << "expected an error";
  } catch (const UsageError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(bad), std::string::npos) << msg;
    EXPECT_NE(msg.find("MuJoCo could not load"), std::string::npos) << msg;
    std::printf("load error: %s\n", msg.c_str());
  }
  EXPECT_THROW(make_environment("cartpole-swingup", "/nonexistent/model.xml"), UsageError);
  // a compatible user model loads
  EXPECT_NO_THROW(make_environment(
      "cartpole-swingup",
      variant("cartpole.xml", "mass=\"0.1\"", "mass=\"0.2\"", "maxinfo_cartpole_heavy.xml")));
}

// Reacher: the target is drawn in the task within radius [.05, .2]; obs[2:4] = target - finger.
TEST(MujocoTasks, ReacherTargetInTheTask) {
  auto env = make_environment("reacher-easy");
  auto& reacher = dynamic_cast<Reacher&>(*env);
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const Eigen::VectorXd obs = env->reset(seed);
    const double r = reacher.target().norm();
    EXPECT_GE(r, 0.05);
    EXPECT_LE(r, 0.20);
    const int finger = mj_name2id(reacher.model(), mjOBJ_GEOM, "finger");
    EXPECT_NEAR(obs[2], reacher.target().x() - reacher.data()->geom_xpos[3 * finger], 1e-12);
    EXPECT_LE(std::abs(obs[1]), 160.0 * std::numbers::pi / 180.0 + 1e-12);
  }
}

// ---------------------------------------------------------------------------- cheetah-run

// The x velocity of the centre of mass of the subtree rooted at body root, from the bodies'
// COM Jacobians and masses (independent of MuJoCo's subtree_linvel and sensordata).
double subtree_com_x_velocity(const mjModel* m, const mjData* d, int root) {
  std::vector<mjtNum> jacp(3 * m->nv), jacr(3 * m->nv);
  double momentum = 0.0, mass = 0.0;
  for (int b = 1; b < m->nbody; ++b) {
    int a = b;
    while (a != root && a != 0) a = m->body_parentid[a];
    if (a != root) continue;
    mj_jacBodyCom(m, d, jacp.data(), jacr.data(), b);
    double vx = 0.0;
    for (int k = 0; k < m->nv; ++k) vx += jacp[k] * d->qvel[k];  // row 0 of jacp: x
    momentum += m->body_mass[b] * vx;
    mass += m->body_mass[b];
  }
  return momentum / mass;
}

Eigen::VectorXd random_action(core::Rng& rng, Eigen::Index n) {
  Eigen::VectorXd a(n);
  for (Eigen::Index i = 0; i < n; ++i) a[i] = 2.0 * core::uniform01(rng) - 1.0;
  return a;
}

// The registry's cheetah-run: dm_control's sizes (obs 17 = qpos[1:] and qvel, action 6, 1000
// steps of 0.01 s) and the MJCF's 14 kg, 9 DoF and gears.
TEST(MujocoTasks, CheetahRunLoadsWithDmControlSizes) {
  auto env = make_environment("cheetah-run");
  auto& cheetah = dynamic_cast<CheetahRun&>(*env);
  EXPECT_EQ(env->name(), "cheetah-run");
  EXPECT_EQ(env->observation_spec().size(), 17);
  EXPECT_EQ(env->action_spec().size(), 6);
  EXPECT_EQ(env->action_spec().high, Eigen::VectorXd::Ones(6));
  EXPECT_EQ(cheetah.step_limit(), 1000);
  EXPECT_EQ(env->physics_steps_per_step(), 1);
  const mjModel* m = cheetah.model();
  EXPECT_EQ(m->opt.timestep, 0.01);
  EXPECT_EQ(m->nq, 9);
  EXPECT_EQ(m->nv, 9);
  EXPECT_NEAR(m->body_subtreemass[0], 14.0, 1e-9);
  const std::vector<double> gears = {120, 90, 60, 90, 60, 30};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(m->actuator_gear[6 * i], gears[i]) << i;
  const Eigen::VectorXd obs = env->reset(3);
  const mjData* d = cheetah.data();
  for (int i = 1; i < 9; ++i) EXPECT_EQ(obs[i - 1], d->qpos[i]) << i;
  for (int i = 0; i < 9; ++i) EXPECT_EQ(obs[8 + i], d->qvel[i]) << i;
}

// Same seed and actions: bit-identical observations and rewards over a whole episode, in two
// environments and after a second reset of one; another seed starts elsewhere.
TEST(MujocoTasks, CheetahRunDeterministicUnderASeed) {
  auto a = make_environment("cheetah-run");
  auto b = make_environment("cheetah-run");
  const std::vector<double> first = rollout(*a, 21, 1000);
  EXPECT_EQ(first, rollout(*b, 21, 1000));
  rollout(*a, 5, 50);
  EXPECT_EQ(first, rollout(*a, 21, 1000));
  EXPECT_NE(a->reset(21), a->reset(22));
}

// reset: every limited joint inside its range (up to its soft limit's give), time 0 after the 200
// settling steps, the torso let down from its .7 m start, and the pose differs between seeds; the
// limited joints are drawn ~ U(range) and rooty is left at 0.
TEST(MujocoTasks, CheetahRunResetSettlesInsideTheJointRanges) {
  auto env = make_environment("cheetah-run");
  auto& cheetah = dynamic_cast<CheetahRun&>(*env);
  const mjModel* m = cheetah.model();
  std::vector<double> lo(m->njnt, 1e9), hi(m->njnt, -1e9);
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    SCOPED_TRACE(seed);
    env->reset(seed);
    const mjData* d = cheetah.data();
    EXPECT_EQ(d->time, 0.0);
    EXPECT_LT(d->qpos[1], -0.05);  // rootz: the torso fell onto its legs while settling
    for (int j = 0; j < m->njnt; ++j) {
      const double q = d->qpos[m->jnt_qposadr[j]];
      lo[j] = std::min(lo[j], q);
      hi[j] = std::max(hi[j], q);
      if (!m->jnt_limited[j]) continue;
      // MuJoCo's joint limits are soft: a joint resting on one (fthigh's upper bound is 0.4°)
      // sinks into it by about a milliradian
      EXPECT_GE(q, m->jnt_range[2 * j] - 5e-3) << mj_id2name(m, mjOBJ_JOINT, j);
      EXPECT_LE(q, m->jnt_range[2 * j + 1] + 5e-3) << mj_id2name(m, mjOBJ_JOINT, j);
    }
  }
  for (int j = 0; j < m->njnt; ++j) EXPECT_GT(hi[j] - lo[j], 1e-3) << mj_id2name(m, mjOBJ_JOINT, j);
  // one step later the clock reads one timestep
  env->step(Eigen::VectorXd::Zero(6));
  EXPECT_NEAR(cheetah.data()->time, 0.01, 1e-15);
  // the joint springs pull any pose back while settling, so look at the draws themselves: with
  // a 1e-6 s timestep the 200 settling steps move the joints by < 1e-4 rad
  auto frozen = make_environment(
      "cheetah-run", variant("cheetah.xml", "<option timestep=\"0.01\"/>",
                             "<option timestep=\"1e-6\"/>", "maxinfo_cheetah_frozen.xml"));
  auto& fc = dynamic_cast<CheetahRun&>(*frozen);
  std::fill(lo.begin(), lo.end(), 1e9);
  std::fill(hi.begin(), hi.end(), -1e9);
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    frozen->reset(seed);
    const mjData* d = fc.data();
    EXPECT_EQ(d->time, 0.0);
    EXPECT_NEAR(d->qpos[2], 0.0, 1e-4);  // rooty, unlimited: not randomised
    for (int j = 3; j < m->njnt; ++j) {
      const double q = d->qpos[m->jnt_qposadr[j]];
      EXPECT_GE(q, m->jnt_range[2 * j]) << mj_id2name(m, mjOBJ_JOINT, j) << " seed " << seed;
      EXPECT_LE(q, m->jnt_range[2 * j + 1]) << mj_id2name(m, mjOBJ_JOINT, j) << " seed " << seed;
      lo[j] = std::min(lo[j], q);
      hi[j] = std::max(hi[j], q);
    }
  }
  for (int j = 3; j < m->njnt; ++j) {  // 50 uniform draws cover most of the range
    EXPECT_GT(hi[j] - lo[j], 0.8 * (m->jnt_range[2 * j + 1] - m->jnt_range[2 * j]))
        << mj_id2name(m, mjOBJ_JOINT, j);
  }
}

// reward = clip(v / 10, 0, 1) for v the torso subtree COM x velocity of the state after the
// step, computed here from the COM Jacobians; it is not the velocity before the step.
TEST(MujocoTasks, CheetahRunRewardIsTheClippedTorsoSubtreeSpeed) {
  auto env = make_environment("cheetah-run");
  auto& cheetah = dynamic_cast<CheetahRun&>(*env);
  const mjModel* m = cheetah.model();
  const int torso = mj_name2id(m, mjOBJ_BODY, "torso");
  core::Rng rng = core::make_rng(9, {2});
  int inside = 0, capped = 0, zero = 0;
  for (double push : {0.0, 4.0, 7.5, 12.0, 20.0, -3.0}) {
    SCOPED_TRACE(push);
    env->reset(static_cast<std::uint64_t>(push + 10));
    Eigen::VectorXd qpos(9), qvel(9);
    for (int i = 0; i < 9; ++i) qpos[i] = cheetah.data()->qpos[i];
    for (int i = 0; i < 9; ++i) qvel[i] = cheetah.data()->qvel[i];
    qvel[0] = push;  // rootx velocity
    cheetah.set_state(qpos, qvel);
    for (int t = 0; t < 20; ++t) {
      const double before = subtree_com_x_velocity(m, cheetah.data(), torso);
      const StepResult r = env->step(random_action(rng, 6));
      const double v = subtree_com_x_velocity(m, cheetah.data(), torso);
      ASSERT_NEAR(cheetah.speed(), v, 1e-10) << t;
      ASSERT_NEAR(r.reward, std::clamp(v / 10.0, 0.0, 1.0), 1e-11) << t;
      ASSERT_GT(std::abs(v - before), 1e-6) << t;  // a stale reading would fail the line above
      inside += r.reward > 0.0 && r.reward < 1.0;
      capped += r.reward == 1.0;
      zero += r.reward == 0.0;
    }
  }
  EXPECT_GT(inside, 0);
  EXPECT_GT(capped, 0);
  EXPECT_GT(zero, 0);
}

// 1000 steps of 0.01 s: truncated exactly at the last, never terminated; then step() refuses.
TEST(MujocoTasks, CheetahRunTruncatesAfter1000Steps) {
  auto env = make_environment("cheetah-run");
  auto& cheetah = dynamic_cast<CheetahRun&>(*env);
  core::Rng rng = core::make_rng(4, {3});
  env->reset(1);
  for (int t = 1; t <= 1000; ++t) {
    const StepResult r = env->step(random_action(rng, 6));
    ASSERT_EQ(r.truncated, t == 1000) << t;
    ASSERT_FALSE(r.terminated) << t;
  }
  EXPECT_NEAR(cheetah.data()->time, 10.0, 1e-9);
  EXPECT_THROW(env->step(Eigen::VectorXd::Zero(6)), Error);
  env->reset(2);
  EXPECT_FALSE(env->step(Eigen::VectorXd::Zero(6)).truncated);
}

// env.model swaps: the pendulum is no cheetah (a missing joint named), a cheetah without the
// torso subtreelinvel sensor is refused, a heavier-headed cheetah loads.
TEST(MujocoTasks, CheetahRunModelOverrideErrors) {
  const std::string pendulum =
      (std::filesystem::path(MAXINFO_TEST_ASSET_DIR) / "pendulum.xml").string();
  try {
    make_environment("cheetah-run", pendulum);
    FAIL() << "expected an error";
  } catch (const UsageError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("joint 'rootx'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("actuator 'bthigh'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("body 'torso'"), std::string::npos) << msg;
    EXPECT_NE(msg.find(pendulum), std::string::npos) << msg;
    EXPECT_NE(msg.find("cheetah-run"), std::string::npos) << msg;
  }
  const std::string no_sensor =
      variant("cheetah.xml", "<subtreelinvel name=\"torso_subtreelinvel\" body=\"torso\"/>", "",
              "maxinfo_cheetah_nosensor.xml");
  try {
    make_environment("cheetah-run", no_sensor);
    FAIL() << "expected an error";
  } catch (const UsageError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("subtreelinvel sensor on body 'torso'"), std::string::npos) << msg;
    EXPECT_NE(msg.find(no_sensor), std::string::npos) << msg;
  }
  EXPECT_NO_THROW(make_environment(
      "cheetah-run", variant("cheetah.xml", "size=\"0.046 0.15\"/>",
                             "size=\"0.046 0.15\" mass=\"2\"/>", "maxinfo_cheetah_head.xml")));
}

// The acrobot's observation is (sin q1, sin(q1 + q2), cos q1, cos(q1 + q2), q̇) for hinges about
// y; its dense reward is dm_control's gaussian tolerance of the tip's distance d to the target,
// 0.1^((d − .2)²) outside the radius and 1 inside; the sparse one the indicator d ≤ .2.
TEST(MujocoTasks, AcrobotObservationAndRewardAtKnownPoses) {
  const auto model =
      load_mujoco_model(std::filesystem::path(MAXINFO_TEST_ASSET_DIR) / "acrobot.xml");
  Acrobot dense(model, "acrobot.xml", false), sparse(model, "acrobot.xml", true);
  for (Acrobot* env : {&dense, &sparse}) env->reset(0);
  // straight up: the tip on the target, an equilibrium (no gravity torque), reward 1
  for (Acrobot* env : {&dense, &sparse}) {
    env->set_state(Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
    EXPECT_NEAR(env->to_target(), 0.0, 1e-12);
    EXPECT_EQ(env->step(Eigen::VectorXd::Zero(1)).reward, 1.0);
  }
  // hanging down: d = 4, dense reward 0.1^(3.8²)
  dense.set_state(Eigen::Vector2d(std::numbers::pi, 0.0), Eigen::Vector2d::Zero());
  EXPECT_NEAR(dense.to_target(), 4.0, 1e-12);
  StepResult r = dense.step(Eigen::VectorXd::Zero(1));
  EXPECT_NEAR(r.reward / std::pow(0.1, 3.8 * 3.8), 1.0, 1e-6);
  sparse.set_state(Eigen::Vector2d(std::numbers::pi, 0.0), Eigen::Vector2d::Zero());
  EXPECT_EQ(sparse.step(Eigen::VectorXd::Zero(1)).reward, 0.0);
  // upper arm horizontal, elbow bent back up: tip at (1, 0, 3), d = √2
  dense.set_state(Eigen::Vector2d(std::numbers::pi / 2, -std::numbers::pi / 2),
                  Eigen::Vector2d(0.3, -0.2));
  EXPECT_NEAR(dense.to_target(), std::sqrt(2.0), 1e-12);
  r = dense.step(Eigen::VectorXd::Constant(1, 0.5));
  const double d = dense.to_target();
  EXPECT_NEAR(r.reward, std::pow(0.1, (d - 0.2) * (d - 0.2)), 1e-15);
  const double q1 = dense.data()->qpos[0], q2 = dense.data()->qpos[1];
  EXPECT_NEAR(r.observation[0], std::sin(q1), 1e-12);
  EXPECT_NEAR(r.observation[1], std::sin(q1 + q2), 1e-12);
  EXPECT_NEAR(r.observation[2], std::cos(q1), 1e-12);
  EXPECT_NEAR(r.observation[3], std::cos(q1 + q2), 1e-12);
  EXPECT_EQ(r.observation[4], dense.data()->qvel[0]);
  EXPECT_EQ(r.observation[5], dense.data()->qvel[1]);
  // a model without the tip site cannot serve the task
  try {
    make_environment("acrobot-swingup", variant("acrobot.xml", "<site name=\"tip\"",
                                                "<site name=\"hand\"", "acrobot-no-tip.xml"));
    ADD_FAILURE() << "a model without the tip accepted";
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(),
                ::testing::HasSubstr("cannot serve task acrobot-swingup: it lacks site 'tip'"));
  }
}

// A golden rollout of acrobot-swingup: seed 3, the elbow driven at +1 and −1 for 20 steps
// each. The values are our model's, which equal those of dm_control's own acrobot.xml (with its
// includes, through env.model) to the last digit over whole episodes (docs/deep.md).
TEST(MujocoTasks, AcrobotGoldenRollout) {
  auto env = make_environment("acrobot-swingup");
  const Eigen::VectorXd first = env->reset(3);
  const std::vector<double> reset = {
      0.88764348945649829, -0.23122849207476417, -0.46053125369022618, -0.97289947294303303, 0, 0};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(first[i], reset[i], 1e-12) << i;
  const std::map<int, std::vector<double>> golden = {
      {100,
       {-0.33501209584727237, -0.91642378518461343, -0.94221382691829469, -0.40020925270151564,
        -1.7357273256089194, 7.8887588444277652, 4.4639885746286317e-12}},
      {500,
       {0.41012519583622498, 0.75133595442194923, -0.91202923403819569, -0.6599199069530024,
        -1.8126150299632771, 7.7614973819507593, 2.2625701993538812e-13}},
      {1000,
       {0.1607433561456886, 0.62314773052118766, -0.98699623781198909, -0.78210415287626078,
        1.3924950948241803, -0.52318287799269825, 4.7785755875656877e-14}}};
  for (int t = 1; t <= 1000; ++t) {
    const StepResult r = env->step(Eigen::VectorXd::Constant(1, t % 40 < 20 ? 1.0 : -1.0));
    if (const auto it = golden.find(t); it != golden.end()) {
      for (int i = 0; i < 6; ++i)
        EXPECT_NEAR(r.observation[i], it->second[i], 1e-9) << t << " " << i;
      EXPECT_NEAR(r.reward / it->second[6], 1.0, 1e-6) << t;
    }
  }
}

// A golden rollout of cheetah-run: seed 3, each motor driven at ±0.8 in 20-step blocks, offset
// by 7 steps per motor. The values are our model's, which equal those of dm_control's own
// cheetah.xml (through env.model) to the last digit (docs/deep.md).
TEST(MujocoTasks, CheetahRunGoldenRollout) {
  auto env = make_environment("cheetah-run");
  const Eigen::VectorXd first = env->reset(3);
  EXPECT_NEAR(first[0], -0.088481004446064437, 1e-12);
  EXPECT_NEAR(first[16], -0.082079351550420454, 1e-12);
  const std::map<int, std::vector<double>> golden = {
      {100,
       {-0.20261752657521415, 0.1028339477012756, 0.53707384057194241, -0.33185759518895913,
        -0.44989781793060035, -0.70084943898884211, -0.1058041071173218, 0.17692116278753828,
        -0.93153286272261626, 0.56631226552773906, -0.34674292415621433, -1.5851679271042527,
        0.95207273900893163, -1.2076947879386366, 4.3756318999202248, -1.877349611004669,
        -10.393832255233493}},
      {500,
       {0.31340651757135357, 1.0513498634430238, 0.42847635814940027, -0.48111797286215091,
        -0.43490237790274139, -0.50251190479878727, 0.24666888768495512, 0.27909513959625576,
        0.22332633700249341, 1.1161424101884443, 0.15655217140306607, -4.9273293611349365,
        -7.3189011034748184, 3.9069913149540723, 3.9449931028485068, 2.9696896692348669,
        -3.6393154200093121}}};
  for (int t = 1; t <= 500; ++t) {
    Eigen::VectorXd a(6);
    for (int k = 0; k < 6; ++k) a[k] = (t + 7 * k) % 40 < 20 ? 0.8 : -0.8;
    const StepResult r = env->step(a);
    const auto it = golden.find(t);
    if (it == golden.end()) continue;
    for (int i = 0; i < 17; ++i)
      EXPECT_NEAR(r.observation[i], it->second[i], 1e-8) << t << " " << i;
  }
}

// Ball in cup: the ball is in the target when its centre is within the box's half-sizes (.05)
// less its radius (.025) of the target's centre in x and in z; with the cup at rest at (0, .6)
// the target's centre is (0, .55), the ball's (ball_x, .2 + ball_z). Resets never start in
// contact, and each control step is 10 physics steps of 0.002 s.
TEST(MujocoTasks, BallInCupTargetAndReset) {
  auto env = make_environment("ball_in_cup-catch");
  auto& cup = dynamic_cast<BallInCup&>(*env);
  env->reset(0);
  auto at = [&](double x, double z) {
    Eigen::VectorXd qpos(4);
    qpos << 0.0, 0.0, x, z - 0.2;
    cup.set_state(qpos, Eigen::VectorXd::Zero(4));
    return cup.in_target();
  };
  EXPECT_TRUE(at(0.0, 0.55));
  EXPECT_TRUE(at(0.0249, 0.55));
  EXPECT_FALSE(at(0.0251, 0.55));
  EXPECT_TRUE(at(-0.02, 0.55 - 0.0249));
  EXPECT_FALSE(at(0.0, 0.55 + 0.0251));
  EXPECT_FALSE(at(0.1, 0.3));
  // in the cup and at rest, the ball stays: reward 1 on the next step, 0.02 s later
  at(0.0, 0.55);
  const StepResult r = env->step(Eigen::VectorXd::Zero(2));
  EXPECT_EQ(r.reward, 1.0);
  EXPECT_NEAR(cup.data()->time, 0.02, 1e-12);
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    const Eigen::VectorXd obs = env->reset(seed);
    EXPECT_EQ(cup.data()->ncon, 0) << seed;
    EXPECT_GE(obs[2], -0.2);
    EXPECT_LE(obs[2], 0.2);
    EXPECT_GE(obs[3], 0.2);  // ball_z ~ U(.2, .5): the ball's centre at z .4 to .7
    EXPECT_LE(obs[3], 0.5);
  }
}

// A golden rollout of ball_in_cup-catch (seed 3, the motors at ±1 and ±0.7 in blocks); our
// model's values, which equal those of dm_control's own ball_in_cup.xml to the last digit.
TEST(MujocoTasks, BallInCupGoldenRollout) {
  auto env = make_environment("ball_in_cup-catch");
  const Eigen::VectorXd first = env->reset(3);
  EXPECT_NEAR(first[2], 0.13046821516200841, 1e-12);
  EXPECT_NEAR(first[3], 0.41329001279162986, 1e-12);
  const std::map<int, std::vector<double>> golden = {
      {50,
       {0.0834829087352255, -0.062953474430078607, -0.041958564981200382, 0.51623778979268831,
        0.97988199215412952, -0.73556162756269483, 3.8057919604961659, 0.4632552263848681}},
      {300,
       {0.27234155447735542, -0.13104705887145301, 0.54695561093481149, -0.0028442136313534538,
        -0.072936691943676232, 0.19674717121090565, -2.2092496940498432, -3.7032528839076608}}};
  for (int t = 1; t <= 300; ++t) {
    Eigen::VectorXd a(2);
    a << (t % 40 < 20 ? 1.0 : -1.0), (t % 30 < 15 ? 0.7 : -0.7);
    const StepResult r = env->step(a);
    const auto it = golden.find(t);
    if (it == golden.end()) continue;
    for (int i = 0; i < 8; ++i) EXPECT_NEAR(r.observation[i], it->second[i], 1e-8) << t << " " << i;
  }
}

}  // namespace
}  // namespace maxinfo::deep
