// Tests of the finger, hopper and walker tasks (deep/envs/dm_control_tasks.cpp). Golden values
// are our models', which equal those of dm_control's own finger.xml, hopper.xml and walker.xml
// (with their includes, through env.model) to the last digit over whole episodes (docs/deep.md).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <tuple>
#include <vector>

#include "maxinfo/core/error.hpp"
#include "maxinfo/deep/envs/dm_control_tasks.hpp"
#include "maxinfo/deep/envs/registry.hpp"

namespace maxinfo::deep {
namespace {

// The golden rollouts' actions: each motor at ±0.8 in 20-step blocks, offset 7 steps per motor.
Eigen::VectorXd block_action(int t, Eigen::Index nu) {
  Eigen::VectorXd a(nu);
  for (Eigen::Index k = 0; k < nu; ++k) a[k] = (t + 7 * k) % 40 < 20 ? 0.8 : -0.8;
  return a;
}

// dm_control's tolerance written out for the tests: gaussian below lower with value .1 at one
// margin; linear below lower with value `at_margin` at one margin (0 from 1/(1 − at_margin)).
double gaussian_below(double x, double lower, double margin) {
  if (x >= lower) return 1.0;
  const double d = (lower - x) / margin;
  return std::pow(0.1, d * d);
}
double linear_below(double x, double lower, double margin, double at_margin) {
  if (x >= lower) return 1.0;
  return std::max(0.0, 1.0 - (1.0 - at_margin) * (lower - x) / margin);
}

int sensor(const MujocoEnvironment& env, const char* name) {
  return sensor_address(env.model(), name);
}

Eigen::VectorXd qpos_of(const MujocoEnvironment& env) {
  return Eigen::Map<const Eigen::VectorXd>(env.data()->qpos, env.model()->nq);
}

// Each task of rewards from seed under the block actions: the observations at golden's steps
// (1e-8) and the task's reward there (relative 1e-6, absolute 1e-12 where it is 0).
void expect_golden(std::uint64_t seed, const std::map<int, std::vector<double>>& golden,
                   const std::map<std::string, std::map<int, double>>& rewards) {
  for (const auto& [name, at] : rewards) {
    SCOPED_TRACE(name);
    auto env = make_environment(name);
    env->reset(seed);
    const int last = golden.rbegin()->first;
    for (int t = 1; t <= last; ++t) {
      const StepResult r = env->step(block_action(t, env->action_spec().size()));
      const auto it = golden.find(t);
      if (it == golden.end()) continue;
      for (std::size_t i = 0; i < it->second.size(); ++i)
        EXPECT_NEAR(r.observation[static_cast<Eigen::Index>(i)], it->second[i], 1e-8)
            << t << " " << i;
      const double expected = at.at(t);
      EXPECT_NEAR(r.reward, expected, expected == 0.0 ? 1e-12 : 1e-6 * expected) << t;
    }
  }
}

// Sizes as dm_control's: finger position 4, velocity 3, touch 2, turn's target 2 and distance
// 1; hopper qpos[1:] 6, qvel 7, touch 2; walker 7 bodies × (xx, xz), height, qvel 9.
TEST(FingerHopperWalker, SizesAsDmControl) {
  const std::map<std::string, std::pair<int, int>> sizes = {
      {"finger-spin", {9, 2}},   {"finger-turn_easy", {12, 2}}, {"finger-turn_hard", {12, 2}},
      {"hopper-stand", {15, 4}}, {"hopper-hop", {15, 4}},       {"walker-stand", {24, 6}},
      {"walker-walk", {24, 6}},  {"walker-run", {24, 6}}};
  for (const auto& [name, dims] : sizes) {
    auto env = make_environment(name);
    EXPECT_EQ(env->observation_spec().size(), dims.first) << name;
    EXPECT_EQ(env->action_spec().size(), dims.second) << name;
    EXPECT_EQ(env->physics_steps_per_step(), name.starts_with("walker")   ? 10
                                             : name.starts_with("hopper") ? 4
                                                                          : 2)
        << name;
    EXPECT_EQ(environment_info(name).default_action_repeat, 2) << name;
  }
}

// finger-spin lowers the spinner's damping to .03 in its own model copy only; its reward is 1
// iff the hinge velocity (obs[6]) is at most −15, checked on every step of a spin-down from −20.
TEST(FingerHopperWalker, FingerSpinDampingAndReward) {
  auto spin = make_environment("finger-spin");
  auto& finger = dynamic_cast<Finger&>(*spin);
  const int hinge_dof = finger.model()->jnt_dofadr[object_id(finger.model(), mjOBJ_JOINT, "hinge")];
  EXPECT_EQ(finger.model()->dof_damping[hinge_dof], 0.03);
  auto turn = make_environment("finger-turn_easy");
  EXPECT_EQ(dynamic_cast<Finger&>(*turn).model()->dof_damping[hinge_dof], 0.5);
  spin->reset(0);
  Eigen::VectorXd qvel = Eigen::VectorXd::Zero(3);
  qvel[2] = -20.0;
  finger.set_state(qpos_of(finger), qvel);
  int above = 0, below = 0;
  for (int t = 0; t < 400; ++t) {
    const StepResult r = spin->step(Eigen::VectorXd::Zero(2));
    EXPECT_EQ(r.reward, r.observation[6] <= -15.0 ? 1.0 : 0.0) << t;
    EXPECT_EQ(r.observation[6], finger.data()->qvel[2]);
    (r.observation[6] <= -15.0 ? below : above) += 1;
  }
  EXPECT_GT(below, 0);
  EXPECT_GT(above, 0);
}

// finger-turn: the target lies on the circle of radius .13 (cap1's sizes summed) around the
// hinge, with the task's radius; with the spinner turned so that its tip is on the target's
// centre the signed distance is −radius (reward 1), turned 1 rad further it is the chord
// 2 · .13 · sin(.5) − radius (reward 0). Resets never start in contact.
TEST(FingerHopperWalker, FingerTurnTargetAndReward) {
  for (const auto& [name, radius] : std::vector<std::pair<std::string, double>>{
           {"finger-turn_easy", .07}, {"finger-turn_hard", .03}}) {
    SCOPED_TRACE(name);
    auto env = make_environment(name);
    auto& finger = dynamic_cast<Finger&>(*env);
    for (std::uint64_t seed = 0; seed < 10; ++seed) {
      const Eigen::VectorXd obs = env->reset(seed);
      EXPECT_EQ(finger.data()->ncon, 0);
      EXPECT_NEAR(std::hypot(obs[9], obs[10]), 0.13, 1e-12);
      EXPECT_EQ(finger.model()->site_size[3 * object_id(finger.model(), mjOBJ_SITE, "target")],
                radius);
      EXPECT_NEAR(obs[11], std::hypot(obs[9] - obs[2], obs[10] - obs[3]) - radius, 1e-15);
    }
    const Eigen::VectorXd obs = env->reset(4);
    // the tip at hinge angle θ sits at .13 (−sin θ, cos θ) (axis 0 −1 0); the finger hangs down
    const double on_target = -std::atan2(obs[9], obs[10]);
    for (const auto& [turn, reward] : {std::pair{0.0, 1.0}, std::pair{1.0, 0.0}}) {
      Eigen::VectorXd qpos(3);
      qpos << -std::numbers::pi / 2, 0.0, on_target + turn;
      finger.set_state(qpos, Eigen::VectorXd::Zero(3));
      const StepResult r = env->step(Eigen::VectorXd::Zero(2));
      EXPECT_EQ(finger.data()->ncon, 0);
      const double expected = turn == 0.0 ? -radius : 2 * 0.13 * std::sin(turn / 2) - radius;
      EXPECT_NEAR(r.observation[11], expected, 1e-12) << turn;
      EXPECT_NEAR(finger.dist_to_target(), expected, 1e-12);
      EXPECT_EQ(r.reward, reward) << turn;
    }
  }
}

// Touch: pressing the finger into the spinner gives positive touch readings, observed as log1p
// of the touchtop and touchbottom sensors.
TEST(FingerHopperWalker, FingerTouchIsLog1pOfTheSensors) {
  auto env = make_environment("finger-turn_hard");
  auto& finger = dynamic_cast<Finger&>(*env);
  env->reset(0);
  double most = 0.0;
  for (int t = 0; t < 200; ++t) {
    const StepResult r = env->step(block_action(t, 2));
    const double* s = finger.data()->sensordata;
    EXPECT_EQ(r.observation[7], std::log1p(s[sensor(finger, "touchtop")]));
    EXPECT_EQ(r.observation[8], std::log1p(s[sensor(finger, "touchbottom")]));
    most = std::max({most, r.observation[7], r.observation[8]});
  }
  EXPECT_GT(most, 0.0);
}

// Golden rollouts: finger-spin, finger-turn_easy and finger-turn_hard, seed 3, block actions
// (the turn tasks draw the same target and differ in its radius: .07 against .03).
TEST(FingerHopperWalker, FingerGoldenRollouts) {
  const std::map<std::string, std::map<int, std::vector<double>>> golden = {
      {"finger-spin",
       {{100,
         {1.8802502058360988, 1.3053551240110248, 0.12017810518483546, 0.049570384648322252,
          -6.0745322594681666, -3.9225160394404064, -2.6721032396440512, 0, 0}},
        {300,
         {1.8774044154860059, 1.3081573445481176, -0.029467707005259747, -0.12661616896689054,
          -6.1573499728169869, -3.9601859881978672, 0, 0, 0}}}},
      {"finger-turn_easy",
       {{100,
         {1.8651939206943957, 1.3239684635523612, -0.05006590848375736, 0.11997251688489341,
          -5.8475949744254461, -3.8505709378659487, 0, 0, 0, 0.11539365362934478,
          -0.059869062979729382, 0.17437647297328562}},
        {300,
         {1.886824195380183, 1.3124071064849003, -0.013521927547644669, -0.12929484705662575,
          -6.3132427612408222, -4.0180098885603357, 0, 0, 0, 0.11539365362934478,
          -0.059869062979729382, 0.076421195750112608}}}},
      {"finger-turn_hard",
       {{100,
         {1.8651939206943957, 1.3239684635523612, -0.05006590848375736, 0.11997251688489341,
          -5.8475949744254461, -3.8505709378659487, 0, 0, 0, 0.11539365362934478,
          -0.059869062979729382, 0.21437647297328563}},
        {300,
         {1.886824195380183, 1.3124071064849003, -0.013521927547644669, -0.12929484705662575,
          -6.3132427612408222, -4.0180098885603357, 0, 0, 0, 0.11539365362934478,
          -0.059869062979729382, 0.11642119575011262}}}}};
  for (const auto& [name, steps] : golden) {
    SCOPED_TRACE(name);
    auto env = make_environment(name);
    env->reset(3);
    for (int t = 1; t <= 300; ++t) {
      const StepResult r = env->step(block_action(t, 2));
      const auto it = steps.find(t);
      if (it == steps.end()) continue;
      for (std::size_t i = 0; i < it->second.size(); ++i)
        EXPECT_NEAR(r.observation[static_cast<Eigen::Index>(i)], it->second[i], 1e-8)
            << t << " " << i;
    }
  }
}

// Hopper's height at the straight pose against a hand computation: the torso's centre of mass
// (capsules r .0653 from z −.05 to .2 and r .03 from (.08, .13) to (.15, .14), masses ∝ πr²L +
// 4/3 πr³) above the foot's (on its capsule axis, 1 − .05 − .2 − .33 − .32 = .1 high).
TEST(FingerHopperWalker, HopperHeightAtTheStraightPose) {
  auto env = make_environment("hopper-stand");
  auto& hopper = dynamic_cast<Hopper&>(*env);
  env->reset(0);
  hopper.set_state(Eigen::VectorXd::Zero(7), Eigen::VectorXd::Zero(7));
  auto mass = [](double r, double length) {
    return std::numbers::pi * r * r * length + 4.0 / 3.0 * std::numbers::pi * r * r * r;
  };
  const double m1 = mass(0.0653, 0.25), m2 = mass(0.03, std::hypot(0.07, 0.01));
  const double torso_z = 1.0 + (m1 * 0.075 + m2 * 0.135) / (m1 + m2);
  EXPECT_NEAR(hopper.height(), torso_z - 0.1, 1e-12);
}

// Hopper rewards on every step of seeded rollouts: stand = [.6 ≤ height ≤ 2] · (4 + mean(1 −
// u²))/5 with u the action; hop = [.6 ≤ height ≤ 2] · linear tolerance of the torso subtree's x
// velocity (2, margin 1, value .5). Both the standing and the fallen case occur.
TEST(FingerHopperWalker, HopperRewardsAlongRollouts) {
  for (const bool hop : {false, true}) {
    auto env = make_environment(hop ? "hopper-hop" : "hopper-stand");
    auto& hopper = dynamic_cast<Hopper&>(*env);
    const int speed = sensor(hopper, "torso_subtreelinvel");
    int standing = 0, fallen = 0;
    for (const std::uint64_t seed : {7, 8}) {
      env->reset(seed);
      for (int t = 1; t <= 300; ++t) {
        const Eigen::VectorXd a = block_action(t, 4) * (t % 3 == 0 ? 0.5 : 1.0);
        const StepResult r = env->step(a);
        const double h = hopper.height();
        const bool up = h >= 0.6 && h <= 2.0;
        (up ? standing : fallen) += 1;
        const double small_control = (4.0 + (1.0 - a.array().square()).mean()) / 5.0;
        const double move = linear_below(hopper.data()->sensordata[speed], 2.0, 1.0, 0.5);
        EXPECT_NEAR(r.reward, (up ? 1.0 : 0.0) * (hop ? move : small_control), 1e-12) << t;
        EXPECT_EQ(r.observation[13],
                  std::log1p(hopper.data()->sensordata[sensor(hopper, "touch_toe")]));
        EXPECT_EQ(r.observation[14],
                  std::log1p(hopper.data()->sensordata[sensor(hopper, "touch_heel")]));
      }
    }
    EXPECT_GT(standing, 0);
    EXPECT_GT(fallen, 0);
  }
}

// hopper-hop at known speeds: the hopper in the air, knee at 10°, moving along x at v; after one
// step (nothing but gravity acts) the reward is 1 at v ≥ 2, 1 − .5 (2 − v) above 0 below.
TEST(FingerHopperWalker, HopperHopAtKnownSpeeds) {
  auto env = make_environment("hopper-hop");
  auto& hopper = dynamic_cast<Hopper&>(*env);
  env->reset(0);
  for (const auto& [v, reward] : std::vector<std::pair<double, double>>{
           {2.5, 1.0}, {2.0, 1.0}, {1.5, 0.75}, {1.0, 0.5}, {0.2, 0.1}, {0.0, 0.0}}) {
    Eigen::VectorXd qpos = Eigen::VectorXd::Zero(7), qvel = Eigen::VectorXd::Zero(7);
    qpos[1] = 0.5;
    qpos[5] = 10.0 * std::numbers::pi / 180.0;
    qvel[0] = v;
    hopper.set_state(qpos, qvel);
    const StepResult r = env->step(Eigen::VectorXd::Zero(4));
    EXPECT_NEAR(r.reward, reward, 1e-12) << v;
    EXPECT_EQ(hopper.data()->ncon, 0);
  }
}

// A golden rollout of hopper-stand and hopper-hop (seed 7 starts upright): observations and
// both tasks' rewards.
TEST(FingerHopperWalker, HopperGoldenRollout) {
  const std::map<int, std::vector<double>> golden = {
      {20,
       {-0.17465626382717075, 0.51064525566418029, 0.50869452293317607, -1.0270956172939827,
        0.47646168658539811, -0.60765048656687082, 0.43405407195353563, -0.6965332716285928,
        13.231496656342177, -1.4034600524828433, -13.145248288556713, -4.9348497693600519,
        3.9964838025865497, 0, 0}},
      {200,
       {-0.87988519152133537, 4.9588938643908493, -0.50766575138351, -1.1059931004932779,
        2.6809003705376915, 0.76863409766558255, 0.014873795756908961, -1.9463613516329159,
        -9.0464136901246093, 1.8648584911126915, 18.611522708692199, -2.0539406547450523,
        -1.0978126923091933, 0, 2.1681678731890104}}};
  const std::map<std::string, std::map<int, double>> rewards = {
      {"hopper-stand", {{20, 0.87199999999999989}, {200, 0.0}}},
      {"hopper-hop", {{20, 0.13279295500140242}, {200, 0.0}}}};
  expect_golden(7, golden, rewards);
}

// Walker orientations against the joint angles: a body's frame is turned about y by rooty minus
// the (axis 0 −1 0) hinge angles above it, so its (xx, xz) is (cos, sin) of that angle.
TEST(FingerHopperWalker, WalkerOrientationsAreTheChainAngles) {
  auto env = make_environment("walker-walk");
  auto& walker = dynamic_cast<Walker&>(*env);
  const Eigen::VectorXd obs = env->reset(5);
  const Eigen::VectorXd q = qpos_of(walker);
  const double root = q[2];
  const std::vector<double> angles = {
      root,        root - q[3],        root - q[3] - q[4],       root - q[3] - q[4] - q[5],
      root - q[6], root - q[6] - q[7], root - q[6] - q[7] - q[8]};
  for (std::size_t b = 0; b < angles.size(); ++b) {
    EXPECT_NEAR(obs[static_cast<Eigen::Index>(2 * b)], std::cos(angles[b]), 1e-12) << b;
    EXPECT_NEAR(obs[static_cast<Eigen::Index>(2 * b + 1)], std::sin(angles[b]), 1e-12) << b;
  }
  EXPECT_EQ(obs[14], 1.3 + q[0]);  // the torso's height: its body at z 1.3 plus rootz
}

// Walker rewards on every step of a seeded rollout: stand = (3 · gaussian tolerance of the
// torso's height (1.2, margin .6) + (1 + torso zz)/2)/4; walk and run times (5 · linear
// tolerance of the torso subtree's x velocity (speed, margin speed/2, value .5) + 1)/6.
TEST(FingerHopperWalker, WalkerRewardsAlongARollout) {
  for (const auto& [name, speed] : std::vector<std::pair<std::string, double>>{
           {"walker-stand", 0.0}, {"walker-walk", 1.0}, {"walker-run", 8.0}}) {
    SCOPED_TRACE(name);
    auto env = make_environment(name);
    auto& walker = dynamic_cast<Walker&>(*env);
    const int torso = object_id(walker.model(), mjOBJ_BODY, "torso");
    const int v_adr = sensor(walker, "torso_subtreelinvel");
    int tall = 0, low = 0;
    env->reset(3);
    for (int t = 1; t <= 300; ++t) {
      const StepResult r = env->step(block_action(t, 6));
      const double height = walker.data()->xpos[3 * torso + 2];
      const double upright = (1.0 + walker.data()->xmat[9 * torso + 8]) / 2.0;
      double expected = (3.0 * gaussian_below(height, 1.2, 0.6) + upright) / 4.0;
      if (speed > 0.0) {
        const double v = walker.data()->sensordata[v_adr];
        expected *= (5.0 * linear_below(v, speed, speed / 2, 0.5) + 1.0) / 6.0;
      }
      EXPECT_NEAR(r.reward, expected, 1e-12) << t;
      (height >= 1.2 ? tall : low) += 1;
    }
    EXPECT_GT(tall, 0);
    EXPECT_GT(low, 0);
  }
}

// Walker at known states: upright at rest, feet 1 cm above the floor, after one step: stand 1,
// walk 1/6 at rest and 1 at x velocity 1, run (5 · .5 + 1)/6 at 4.
TEST(FingerHopperWalker, WalkerRewardsAtKnownStates) {
  const std::vector<std::tuple<std::string, double, double>> cases = {
      {"walker-stand", 0.0, 1.0},
      {"walker-walk", 0.0, 1.0 / 6.0},
      {"walker-walk", 1.0, 1.0},
      {"walker-run", 4.0, 3.5 / 6.0}};
  for (const auto& [name, v, reward] : cases) {
    auto env = make_environment(name);
    auto& walker = dynamic_cast<Walker&>(*env);
    env->reset(0);
    Eigen::VectorXd qpos = Eigen::VectorXd::Zero(9), qvel = Eigen::VectorXd::Zero(9);
    qpos[0] = 0.01;
    qvel[1] = v;
    walker.set_state(qpos, qvel);
    const StepResult r = env->step(Eigen::VectorXd::Zero(6));
    EXPECT_EQ(walker.data()->ncon, 0) << name;
    EXPECT_NEAR(r.reward, reward, 1e-9) << name << " " << v;
  }
}

// A golden rollout of the walker (seed 3): observations, and each task's reward.
TEST(FingerHopperWalker, WalkerGoldenRollout) {
  const std::map<int, std::vector<double>> golden = {
      {5, {-0.47935587004411312, 0.87762061840766448,  0.60584652362459968,  0.79558154190000419,
           0.4825537180755386,   0.87586637632202391,  0.97189151645358629,  0.23542914060402223,
           0.80379085047686838,  0.59491198398559164,  0.38020591634208428,  0.92490186570169497,
           -0.16889292349247081, 0.98563440503777411,  1.2210215991480586,   -1.2995789064442882,
           0.078308056466152839, -0.12801198285068691, -0.61649596046728394, 7.7262986269625324,
           -1.5121635653046372,  -2.0044454390963669,  -3.6293295024607457,  17.417359361930874}},
      {200,
       {-0.79332838492807589,   0.6087939500910069,   -0.95590044605317448, 0.2936908872187598,
        -0.64120708468107268,   -0.76736788736224815, -0.99675043830618482, -0.080551621563002176,
        0.68505220659799382,    0.72849397680091998,  -0.9499898802009642,  0.31228068706815382,
        -0.88864490328132084,   -0.45859593965944845, 0.29824323989152934,  -0.031487396646998476,
        -0.49729977719961455,   -1.6340267479761501,  0.079423022899990328, 8.974876840757025,
        -0.0095069932721547779, -3.2937334728341634,  -10.743203374567342,  0.018502224557586773}}};
  const std::map<std::string, std::map<int, double>> rewards = {
      {"walker-stand", {{5, 0.81508051624448585}, {200, 0.029966985047258969}}},
      {"walker-walk", {{5, 0.14496750511777021}, {200, 0.0049944975078764949}}},
      {"walker-run", {{5, 0.13698684675870876}, {200, 0.0049944975078764949}}}};
  expect_golden(3, golden, rewards);
}

// A model without what a task needs is refused, naming the missing sensor or the dimensions.
TEST(FingerHopperWalker, ModelsLackingNamesAreRefused) {
  const std::string asset_dir = MAXINFO_TEST_ASSET_DIR;
  auto refused = [](const std::string& task, const std::string& file, const std::string& what) {
    try {
      make_environment(task, file);
      ADD_FAILURE() << task << " accepted " << file;
    } catch (const UsageError& e) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr(what)) << task;
    }
  };
  refused("finger-spin", asset_dir + "/hopper.xml",
          "cannot serve task finger-spin: it lacks joint 'proximal'");
  refused("hopper-hop", asset_dir + "/walker.xml", "lacks joint 'waist'");
  refused("walker-run", asset_dir + "/hopper.xml", "lacks joint 'right_hip'");
}

}  // namespace
}  // namespace maxinfo::deep
