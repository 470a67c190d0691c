#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "deep/envs/dm_control_tasks.hpp"
#include "deep/envs/registry.hpp"
#include "deep/envs/rewards.hpp"

namespace maxinfo::deep {
namespace {

const std::vector<std::string> kMujocoTasks = {"pendulum-swingup",
                                               "cartpole-balance",
                                               "cartpole-balance_sparse",
                                               "cartpole-swingup",
                                               "cartpole-swingup_sparse",
                                               "point_mass-easy",
                                               "reacher-easy",
                                               "reacher-hard"};

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Writes text (one of our assets with `from` replaced by `to`) to a temp file; returns its path.
std::string variant(const std::string& asset, const std::string& from, const std::string& to,
                    const std::string& file) {
  std::string text = read(std::filesystem::path(MAXINFO_TEST_ASSET_DIR) / asset);
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  const auto path = std::filesystem::temp_directory_path() / file;
  std::ofstream(path) << text;
  return path.string();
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
  for (const std::string& name : kMujocoTasks) {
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

}  // namespace
}  // namespace maxinfo::deep
