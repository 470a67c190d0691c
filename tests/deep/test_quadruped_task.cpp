// Tests of the quadruped tasks (deep/envs/quadruped.cpp).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "asset_variant.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/deep/envs/quadruped.hpp"
#include "maxinfo/deep/envs/registry.hpp"

namespace maxinfo::deep {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

// The observation's parts (dm_control's order, 16 hinges, 12 actuators with activations).
constexpr int kHingeQpos = 0, kHingeQvel = 16, kAct = 32, kVelocimeter = 44, kUpright = 47;
constexpr int kImu = 48, kForceTorque = 54, kObsDim = 78;

const std::string kOurFile = (fs::path(MAXINFO_TEST_ASSET_DIR) / "quadruped.xml").string();

// A folder of this process's own under the temp folder, emptied first.
fs::path scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("maxinfo_quadruped_" + std::to_string(getpid()) + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Our quadruped.xml with `from` replaced by `to`, written to a scratch file; returns its path.
std::string variant(const std::string& from, const std::string& to, const std::string& name) {
  return asset_variant("quadruped.xml", from, to, scratch(name) / "quadruped.xml");
}

// The task's environment as the registry makes it.
QuadrupedMove& as_quadruped(Environment& env) {
  return dynamic_cast<QuadrupedMove&>(env);
}

// The root at height z with orientation quat and world linear velocity v; all else at rest.
void place(QuadrupedMove& env, double z, const Eigen::Vector4d& quat, const Eigen::Vector3d& v) {
  Eigen::VectorXd qpos = Eigen::VectorXd::Zero(env.model()->nq);
  Eigen::VectorXd qvel = Eigen::VectorXd::Zero(env.model()->nv);
  qpos[2] = z;
  qpos.segment<4>(3) = quat;
  qvel.head<3>() = v;
  env.set_state(qpos, qvel);
}

// dm_control's quadruped: 78 observations (egocentric_state 44, torso_velocity 3, torso_upright
// 1, imu 6, force_torque 24), 12 actions mapped onto the ctrlranges, 4 physics steps of .005 s
// per control step, 1000 steps; the floor 10 (walk) or 100 (run), which sets the extent.
TEST(QuadrupedTasks, SizesAsDmControl) {
  const std::vector<std::pair<std::string, double>> tasks = {{"quadruped-walk", 10.0},
                                                             {"quadruped-run", 100.0}};
  for (const auto& [name, floor] : tasks) {
    SCOPED_TRACE(name);
    auto env = make_environment(name);
    auto& q = as_quadruped(*env);
    EXPECT_EQ(env->name(), name);
    EXPECT_EQ(env->observation_spec().size(), kObsDim);
    EXPECT_EQ(env->action_spec().size(), 12);
    EXPECT_EQ(env->physics_steps_per_step(), 4);
    EXPECT_EQ(q.step_limit(), 1000);
    EXPECT_EQ(q.model()->opt.timestep, 0.005);
    EXPECT_EQ(q.model()->na, 12);
    EXPECT_EQ(environment_info(name).default_action_repeat, 2);
    const int floor_geom = mj_name2id(q.model(), mjOBJ_GEOM, "floor");
    EXPECT_EQ(q.model()->geom_size[3 * floor_geom], floor);
    EXPECT_EQ(q.model()->geom_size[3 * floor_geom + 1], floor);
    EXPECT_EQ(q.model()->geom_size[3 * floor_geom + 2], 0.5);
    EXPECT_DOUBLE_EQ(q.model()->stat.extent, floor / 5.0);
    env->reset(0);
    env->step(Eigen::VectorXd::Constant(12, 1.0));
    auto ctrl = [&](const char* actuator) {
      return q.data()->ctrl[mj_name2id(q.model(), mjOBJ_ACTUATOR, actuator)];
    };
    EXPECT_NEAR(ctrl("yaw_front_left"), 1.0, 1e-15);
    EXPECT_NEAR(ctrl("lift_front_left"), 1.1, 1e-15);
    EXPECT_NEAR(ctrl("extend_back_right"), 0.8, 1e-15);
    env->step(-Eigen::VectorXd::Ones(12));
    EXPECT_NEAR(ctrl("yaw_back_left"), -1.0, 1e-15);
    EXPECT_NEAR(ctrl("lift_back_left"), -1.0, 1e-15);
    EXPECT_NEAR(ctrl("extend_front_right"), -0.8, 1e-15);
    env->step(Eigen::VectorXd::Zero(12));
    EXPECT_NEAR(ctrl("lift_front_right"), 0.05, 1e-15);  // the middle of [-1, 1.1]
  }
}

// 1000 control steps of .02 s: truncated exactly at the last (20 s), never terminated.
TEST(QuadrupedTasks, TruncatesAfter20Seconds) {
  auto env = make_environment("quadruped-walk");
  env->reset(1);
  for (int t = 1; t <= 1000; ++t) {
    const StepResult r = env->step(Eigen::VectorXd::Constant(12, t % 50 < 25 ? 0.5 : -0.5));
    ASSERT_EQ(r.truncated, t == 1000) << t;
    ASSERT_FALSE(r.terminated) << t;
  }
  EXPECT_NEAR(as_quadruped(*env).data()->time, 20.0, 1e-9);
  EXPECT_THROW(env->step(Eigen::VectorXd::Zero(12)), Error);
}

// Each part of the observation against the state, read by name (dm_control's named indexing).
TEST(QuadrupedTasks, ObservationIsDmControlsCommonObservations) {
  auto env = make_environment("quadruped-run");
  auto& q = as_quadruped(*env);
  env->reset(5);
  Eigen::VectorXd obs;
  for (int t = 0; t < 30; ++t) obs = env->step(Eigen::VectorXd::Constant(12, 0.7)).observation;
  const mjModel* m = q.model();
  const mjData* d = q.data();
  int h = 0;
  for (const char* leg : {"front_left", "front_right", "back_right", "back_left"}) {
    for (const char* part : {"yaw_", "pitch_", "knee_", "ankle_"}) {
      const int j = mj_name2id(m, mjOBJ_JOINT, (std::string(part) + leg).c_str());
      EXPECT_EQ(obs[kHingeQpos + h], d->qpos[m->jnt_qposadr[j]]) << part << leg;
      EXPECT_EQ(obs[kHingeQvel + h], d->qvel[m->jnt_dofadr[j]]) << part << leg;
      ++h;
    }
  }
  for (int i = 0; i < 12; ++i) EXPECT_EQ(obs[kAct + i], d->act[i]);
  auto sensor = [&](const std::string& name, int k) {
    return d->sensordata[m->sensor_adr[mj_name2id(m, mjOBJ_SENSOR, name.c_str())] + k];
  };
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(obs[kVelocimeter + k], sensor("velocimeter", k));
    EXPECT_EQ(obs[kImu + k], sensor("imu_accel", k));
    EXPECT_EQ(obs[kImu + 3 + k], sensor("imu_gyro", k));
    int s = 0;
    for (const char* kind : {"force_toe_", "torque_toe_"}) {
      for (const char* leg : {"front_left", "front_right", "back_right", "back_left"}) {
        EXPECT_EQ(obs[kForceTorque + 3 * s + k], std::asinh(sensor(kind + std::string(leg), k)));
        ++s;
      }
    }
  }
  EXPECT_EQ(obs[kUpright], d->xmat[9 * mj_name2id(m, mjOBJ_BODY, "torso") + 8]);
  EXPECT_GT(obs.segment(kForceTorque, 24).cwiseAbs().maxCoeff(), 0.0);  // the toes touch
}

// upright = tolerance(zz, (1, ∞), margin 2, linear, value 0) = (1 + zz)/2; move =
// tolerance(v_x, (s, ∞), margin s, linear, value .5) = 1 − (s − v_x)/(2 s) on (−s, s), 0 below.
TEST(QuadrupedTasks, RewardAtKnownPoses) {
  const std::vector<std::pair<std::string, double>> tasks = {{"quadruped-walk", 0.5},
                                                             {"quadruped-run", 5.0}};
  for (const auto& [name, s] : tasks) {
    SCOPED_TRACE(name);
    auto env = make_environment(name);
    auto& q = as_quadruped(*env);
    EXPECT_EQ(q.desired_speed(), s);
    env->reset(0);
    const Eigen::Vector4d upright(1, 0, 0, 0), upside_down(0, 1, 0, 0);
    const double c = std::cos(std::numbers::pi / 4), c60 = std::cos(std::numbers::pi / 6);
    const Eigen::Vector4d on_side(c, c, 0, 0), tilted_60(c60, 0.5, 0, 0);  // about x
    auto reward = [&](const Eigen::Vector4d& quat, double vx) {
      place(q, 1.0, quat, Eigen::Vector3d(vx, 0, 0));
      EXPECT_NEAR(q.torso_velocity()[0], vx, 1e-12);
      return q.reward();
    };
    EXPECT_NEAR(reward(upright, s), 1.0, 1e-12);  // upright at the target speed
    EXPECT_NEAR(reward(upright, 3 * s), 1.0, 1e-12);
    EXPECT_NEAR(reward(upright, s / 2), 0.75, 1e-12);  // half the margin short: 1 − .5 · .5
    EXPECT_NEAR(reward(upright, 0.0), 0.5, 1e-12);     // at the margin: the value .5
    EXPECT_NEAR(reward(upright, -s / 2), 0.25, 1e-12);
    EXPECT_NEAR(reward(upright, -1.01 * s), 0.0, 1e-12);
    EXPECT_NEAR(reward(upside_down, s), 0.0, 1e-12);  // zz = −1: the upright factor, 0
    EXPECT_NEAR(q.torso_upright(), -1.0, 1e-12);
    EXPECT_NEAR(reward(on_side, s), 0.5, 1e-12);  // zz = 0
    EXPECT_NEAR(q.upright_factor(), 0.5, 1e-12);
    EXPECT_NEAR(reward(tilted_60, s / 2), 0.75 * 0.75, 1e-12);  // zz = cos 60° = .5
    EXPECT_NEAR(q.move_factor(), 0.75, 1e-12);
    // after a step, the reward is the same formula of the observation's v_x and zz
    env->reset(1);
    for (int t = 0; t < 40; ++t) {
      const StepResult r = env->step(Eigen::VectorXd::Constant(12, t % 20 < 10 ? 1.0 : -1.0));
      const double zz = r.observation[kUpright], vx = r.observation[kVelocimeter];
      const double move = vx >= s ? 1.0 : std::max(0.0, 1.0 - (s - vx) / (2 * s));
      ASSERT_NEAR(r.reward, (1 + zz) / 2 * move, 1e-12) << t;
    }
  }
}

// Resets: a normalised N(0, I_4) orientation (both signs in every component), the root at x = y
// = 0 on the lowest rung of the 1 cm ladder up from 0 with no contact (one rung lower touches),
// the hinges, velocities and activations at 0.
TEST(QuadrupedTasks, ResetIsContactFreeAtTheLowestHeight) {
  auto env = make_environment("quadruped-walk");
  auto& q = as_quadruped(*env);
  std::set<std::uint64_t> distinct;
  Eigen::Vector4d low = Eigen::Vector4d::Constant(1), high = Eigen::Vector4d::Constant(-1);
  for (std::uint64_t seed = 0; seed < 25; ++seed) {
    SCOPED_TRACE(seed);
    const Eigen::VectorXd obs = env->reset(seed);
    const mjData* d = q.data();
    EXPECT_EQ(d->ncon, 0);
    const Eigen::Vector4d quat = Eigen::Map<const Eigen::Vector4d>(d->qpos + 3);
    EXPECT_NEAR(quat.norm(), 1.0, 1e-12);
    low = low.cwiseMin(quat);
    high = high.cwiseMax(quat);
    EXPECT_EQ(d->qpos[0], 0.0);
    EXPECT_EQ(d->qpos[1], 0.0);
    const double z = d->qpos[2];
    const double rungs = std::round(z / 0.01);
    EXPECT_NEAR(z, rungs * 0.01, 1e-12);
    EXPECT_GT(rungs, 0);
    for (int i = 7; i < q.model()->nq; ++i) EXPECT_EQ(d->qpos[i], 0.0) << i;
    for (int i = 0; i < q.model()->nv; ++i) EXPECT_EQ(d->qvel[i], 0.0) << i;
    EXPECT_TRUE(obs.segment(kHingeQpos, 44).isZero(0.0));
    EXPECT_EQ(d->time, 0.0);
    distinct.insert(static_cast<std::uint64_t>(rungs));
    place(q, z - 0.01, quat, Eigen::Vector3d::Zero());
    EXPECT_GT(q.data()->ncon, 0);
  }
  EXPECT_GT(distinct.size(), 3U);  // the height follows the orientation
  EXPECT_LT(low.maxCoeff(), 0.0);
  EXPECT_GT(high.minCoeff(), 0.0);
}

// Golden rollouts (seed 3, each actuator at ±.9 in 15-step half-periods, offset 5 steps per
// actuator): both tasks share the physics and differ in the reward. Our model's values, which
// equal those of dm_control's own quadruped.xml (through env.model) to the last digit.
TEST(QuadrupedTasks, GoldenRollouts) {
  const std::vector<int> index = {0, 7, 15, 16, 25, 31, 32, 43, 44, 46, 47, 48, 53, 54, 65, 77};
  // per step: the observation at index, then the sum of |observation|
  const std::map<int, std::vector<double>> golden = {
      {0,
       {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, -0.59006640365659413, -1.6595230608823613e-15, 0,
        -1.8422801259963363e-17, -9.5240194887542723e-17, 1.4953913908795894e-17,
        0.59006640365662144}},
      {1,
       {0.0062017728944178032, 0.0013747099593706216, 0.001374709959370607, 0.72322130255990325,
        1.1354490857319268, 0.10339481398754287, 0.16694437499999998, -0.13355550000000002,
        -0.15496534520629518, 0.12104626551715379, -0.59006640365659424, -1.5853458275967222e-15,
        -0.00031460504134267757, 3.0090381684677276, 4.1236536853750447, -0.20557057326617748,
        64.120471638432448}},
      {100,
       {0.37709939437309242, 0.52404004851521169, 0.51261665381354027, 12.641800294243156,
        -3.008541378746012, 3.8262366537432708, 0.71988475526232099, 0.31805340454832703,
        -0.12423604808560174, -1.5839606384832277, -0.042139083787910092, -6.9848588134525578,
        1.8508632435426846, 4.6780477111606222, -4.166029525639602, -0.20329414190103123,
        171.49287059303549}},
      {300,
       {-0.74487318180547113, -0.52770836965374723, -0.42712609054370609, 0.59356362781389305,
        9.269285928175611, 7.1379272629951718, -0.50154247012945952, -0.5759078037168649,
        0.39712466212796127, -1.6288607199746918, 0.05068352056082117, -1.598380226877512,
        2.7792040380374261, -4.7098901602864478, 5.5171957204755167, -0.60542395412704308,
        199.11942524439161}}};
  const std::map<std::string, std::map<int, double>> rewards = {
      {"quadruped-walk",
       {{1, 0.070720648451344501}, {100, 0.17996480163010062}, {300, 0.47129704919327176}}},
      {"quadruped-run",
       {{1, 0.099307124022400772}, {100, 0.23351518631073029}, {300, 0.28353349704551195}}}};
  auto check = [&](int t, const Eigen::VectorXd& obs) {
    const std::vector<double>& want = golden.at(t);
    for (std::size_t i = 0; i < index.size(); ++i) {
      EXPECT_NEAR(obs[index[i]], want[i], 1e-8) << t << " " << index[i];
    }
    EXPECT_NEAR(obs.cwiseAbs().sum(), want.back(), 1e-8) << t;
  };
  for (const auto& [name, reward] : rewards) {
    SCOPED_TRACE(name);
    auto env = make_environment(name);
    check(0, env->reset(3));
    for (int t = 1; t <= 300; ++t) {
      Eigen::VectorXd a(12);
      for (int k = 0; k < 12; ++k) a[k] = (t + 5 * k) % 30 < 15 ? 0.9 : -0.9;
      const StepResult r = env->step(a);
      if (!golden.contains(t)) continue;
      check(t, r.observation);
      EXPECT_NEAR(r.reward, reward.at(t), 1e-8) << t;
    }
  }
}

// A hand-written MJCF text shaped as dm_control's quadruped.xml.
const std::string kDmShaped = R"(<mujoco model="mini">
  <!-- a comment with <geom name="wall_px"/> in it stays -->
  <asset><hfield name="terrain" nrow="3" ncol="3" size="1 1 1 .1"/></asset>
  <worldbody>
    <geom name="floor" type="plane" size="15 15 .5" rgba=".2 .3 .4 1"/>
    <geom name="wall_px" type="plane" pos="-15.7 0 .7" zaxis="1 0 1" size="1 15 .5"/>
    <geom name="wall_py" type="plane" pos="0 -15.7 .7" zaxis="0 1 1" size="15 1 .5"/>
    <geom name="wall_nx" type="plane" pos="15.7 0 .7" zaxis="-1 0 1" size="1 15 .5"/>
    <geom name="wall_ny" type="plane" pos="0 15.7 .7" zaxis="0 -1 1" size="15 1 .5"/>
    <site name="target" type="cylinder" size=".4 .06" pos="0 0 .05"/>
    <geom name="terrain" type="hfield" hfield="terrain" pos="0 0 -.01"/>
    <body name="torso" pos="0 0 .5">
      <freejoint name="root"/>
      <geom name="torso" type="sphere" size=".1"/>
      <site name="torso" size=".05"/>
      <site name="rf_00" type="capsule" size=".005 .1" fromto=".1 0 0 .2 0 0"/>
    </body>
    <body name="ballast" pos="1 0 .5"><geom name="ballast" size=".05"/></body>
    <body name="ball" pos="0 0 3">
      <freejoint name="ball_root"/>
      <geom name="ball" size=".15"/>
      <body name="inside_the_ball" pos="0 0 .2"><geom size=".01"/></body>
    </body>
  </worldbody>
  <sensor>
    <velocimeter name="velocimeter" site="torso"/>
    <rangefinder name="rf_00" site="rf_00"/>
    <rangefinder name='rf_01' site='rf_00' />
  </sensor>
</mujoco>
)";

// The edit removes the walls, the target, the terrain geom, the ball with what it holds and the
// rangefinders, sets the floor's size, and keeps everything else as written.
TEST(QuadrupedXmlEdit, RemovesWhatMakeModelRemoves) {
  const std::string out = quadruped_walk_run_xml(kDmShaped, 10.0, "mini.xml");
  EXPECT_THAT(out, HasSubstr(R"(<geom name="floor" type="plane" size="10 10 .5" rgba=)"));
  for (const char* gone : {"<geom name=\"wall_px\" type", "wall_py", "wall_nx", "wall_ny",
                           "name=\"target\"", "<geom name=\"terrain\"", "name=\"ball\"",
                           "ball_root", "inside_the_ball", "<rangefinder", "15 15 .5", "zaxis"}) {
    EXPECT_THAT(out, Not(HasSubstr(gone))) << gone;
  }
  for (const char* kept :
       {"<!-- a comment with <geom name=\"wall_px\"/> in it stays -->", "<hfield name=\"terrain\"",
        "<body name=\"ballast\" pos=\"1 0 .5\"><geom name=\"ballast\" size=\".05\"/></body>",
        "<site name=\"rf_00\"", "<velocimeter name=\"velocimeter\" site=\"torso\"/>",
        "<freejoint name=\"root\"/>"}) {
    EXPECT_THAT(out, HasSubstr(kept)) << kept;
  }
  // the same text without the removed elements (as ours): only the floor's size changes
  const std::string again = quadruped_walk_run_xml(out, 100.0, "mini.xml");
  std::string expected = out;
  expected.replace(expected.find("10 10 .5"), 8, "100 100 .5");
  EXPECT_EQ(again, expected);
  // a floor without a size gets one
  EXPECT_THAT(quadruped_walk_run_xml("<mujoco><worldbody><geom name=\"floor\" type=\"plane\"/>"
                                     "</worldbody></mujoco>",
                                     2.5, "f.xml"),
              HasSubstr("<geom size=\"2.5 2.5 .5\" name=\"floor\" type=\"plane\"/>"));
}

// Strict: a missing floor, only some of the named elements, unbalanced tags are refused, naming
// the file and what was not found.
TEST(QuadrupedXmlEdit, RefusesRatherThanGuesses) {
  auto refusal = [](const std::string& text) {
    try {
      quadruped_walk_run_xml(text, 10.0, "/some/where/q.xml");
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string("no refusal");
  };
  auto without = [](std::string text, const std::string& cut) {
    text.erase(text.find(cut), cut.size());
    return text;
  };
  std::string msg = refusal(without(kDmShaped, R"(<site name="target" type="cylinder" )"
                                               R"(size=".4 .06" pos="0 0 .05"/>)"));
  EXPECT_THAT(msg, HasSubstr("'/some/where/q.xml'"));
  EXPECT_THAT(msg, HasSubstr("not site 'target'"));
  EXPECT_THAT(msg, Not(HasSubstr("wall_px'")));
  msg = refusal(without(kDmShaped, R"(<geom name="wall_nx")"));  // the rest is left as text
  EXPECT_THAT(msg, HasSubstr("not geom 'wall_nx' (it must hold all or none)"));
  msg = refusal(without(kDmShaped, R"(<geom name="floor" type="plane" size="15 15 .5" )"
                                   R"(rgba=".2 .3 .4 1"/>)"));
  EXPECT_THAT(msg, HasSubstr("'/some/where/q.xml': lacks geom 'floor'"));
  msg = refusal(without(kDmShaped, "</body>\n  </worldbody>"));
  EXPECT_THAT(msg, HasSubstr("an end tag </mujoco> where <body> is open at line 29"));
  msg = refusal("<mujoco><worldbody><geom name=\"floor\"/>\n");
  EXPECT_THAT(msg, HasSubstr("<worldbody> is never closed at line 1"));
  msg = refusal("<geom name=\"floor\"/></mujoco>");
  EXPECT_THAT(msg, HasSubstr("an end tag </mujoco> with no open element"));
  msg = refusal("<mujoco><geom name=\"floor\" size=15/></mujoco>");
  EXPECT_THAT(msg, HasSubstr("an unquoted or unterminated attribute value"));
  msg = refusal("<mujoco><!-- <geom name=\"floor\"/> </mujoco>");
  EXPECT_THAT(msg, HasSubstr("an unterminated comment"));
}

// load_quadruped_model compiles the edited text with the file's relative includes resolving
// (here a material and the heightfield), writes nothing beside it, and serves the task.
TEST(QuadrupedXmlEdit, LoadResolvesIncludesAndWritesNothing) {
  const fs::path dir = scratch("includes");
  fs::create_directories(dir / "common");
  std::string text = kDmShaped;
  const std::string hfield =
      R"(<asset><hfield name="terrain" nrow="3" ncol="3" size="1 1 1 .1"/></asset>)";
  text.replace(text.find(hfield), hfield.size(), R"(<include file="./common/assets.xml"/>)");
  const std::string floor_rgba = R"(rgba=".2 .3 .4 1")";
  text.replace(text.find(floor_rgba), floor_rgba.size(), R"(material="grid")");
  std::ofstream(dir / "mini.xml") << text;
  std::ofstream(dir / "common" / "assets.xml")
      << "<mujoco><asset>" << hfield.substr(7, hfield.size() - 15)
      << "<material name=\"grid\" rgba=\".1 .2 .3 1\"/></asset></mujoco>";
  const ModelPtr m = load_quadruped_model((dir / "mini.xml").string(), 7.0);
  for (const auto& [type, name] :
       std::vector<std::pair<mjtObj, const char*>>{{mjOBJ_GEOM, "wall_px"},
                                                   {mjOBJ_GEOM, "terrain"},
                                                   {mjOBJ_BODY, "ball"},
                                                   {mjOBJ_SITE, "target"},
                                                   {mjOBJ_SENSOR, "rf_00"}}) {
    EXPECT_EQ(mj_name2id(m.get(), type, name), -1) << name;
  }
  EXPECT_EQ(m->nsensor, 1);
  EXPECT_GE(mj_name2id(m.get(), mjOBJ_SITE, "rf_00"), 0);
  EXPECT_GE(mj_name2id(m.get(), mjOBJ_MATERIAL, "grid"), 0);
  EXPECT_EQ(m->geom_size[3 * mj_name2id(m.get(), mjOBJ_GEOM, "floor")], 7.0);
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    files.push_back(fs::relative(e.path(), dir).string());
  }
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{"common", "common/assets.xml", "mini.xml"}));
  // the task on it: no hinges and no actuators, so velocimeter, zz and no sensors of the imu
  auto env = make_environment("quadruped-walk", (dir / "mini.xml").string());
  EXPECT_EQ(env->observation_spec().size(), 4);
  env->reset(0);
  EXPECT_EQ(as_quadruped(*env).data()->ncon, 0);
  // a missing include is MuJoCo's refusal, naming our file
  fs::remove(dir / "common" / "assets.xml");
  try {
    load_quadruped_model((dir / "mini.xml").string(), 7.0);
    ADD_FAILURE() << "a missing include accepted";
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("MuJoCo could not load '" + (dir / "mini.xml").string()));
  }
  fs::remove_all(dir);
}

// Our own file loads through the same load as plain MuJoCo compiles it, the floor's size apart.
TEST(QuadrupedXmlEdit, OurFileLoadsUnchangedButTheFloor) {
  const ModelPtr plain = load_mujoco_model(kOurFile);
  const ModelPtr loaded = load_quadruped_model(kOurFile, 100.0);
  ASSERT_EQ(plain->ngeom, loaded->ngeom);
  EXPECT_EQ(plain->nsite, loaded->nsite);
  EXPECT_EQ(plain->nsensordata, loaded->nsensordata);
  const int floor = mj_name2id(plain.get(), mjOBJ_GEOM, "floor");
  for (int i = 0; i < 3 * plain->ngeom; ++i) {
    if (i / 3 != floor) {
      EXPECT_EQ(plain->geom_size[i], loaded->geom_size[i]) << i;
    }
  }
  EXPECT_EQ(plain->geom_size[3 * floor], 10.0);
  EXPECT_EQ(loaded->geom_size[3 * floor], 100.0);
  for (int b = 0; b < plain->nbody; ++b) EXPECT_EQ(plain->body_mass[b], loaded->body_mass[b]);
}

// Models that cannot serve the tasks are refused, naming what they lack and the file.
TEST(QuadrupedTasks, ModelOverrideErrors) {
  const std::string renamed = variant(R"(<velocimeter name="velocimeter")",
                                      R"(<velocimeter name="speedometer")", "renamed");
  try {
    make_environment("quadruped-run", renamed);
    ADD_FAILURE() << "a model without the velocimeter accepted";
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("env.model '" + renamed +
                                    "' cannot serve task quadruped-run: it lacks sensor "
                                    "'velocimeter'"));
  }
  const std::string pendulum = (fs::path(MAXINFO_TEST_ASSET_DIR) / "pendulum.xml").string();
  try {
    make_environment("quadruped-walk", pendulum);
    ADD_FAILURE() << "the pendulum accepted";
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("joint 'root', body 'torso', sensor 'velocimeter'"));
  }
  const std::string slow =
      variant(R"(<option timestep=".005"/>)", R"(<option timestep=".003"/>)", "timestep");
  try {
    make_environment("quadruped-walk", slow);
    ADD_FAILURE() << "a timestep of .003 s accepted";
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("integer multiple of the model's timestep 0.003"));
  }
  EXPECT_THROW(make_environment("quadruped-walk", "/no/such/quadruped.xml"), UsageError);
  for (const std::string& file : {renamed, slow}) fs::remove_all(fs::path(file).parent_path());
}

}  // namespace
}  // namespace maxinfo::deep
