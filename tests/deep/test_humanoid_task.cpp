// Tests of the humanoid tasks (deep/envs/humanoid.cpp).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "asset_variant.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/deep/envs/humanoid.hpp"
#include "maxinfo/deep/envs/registry.hpp"

namespace maxinfo::deep {
namespace {

const std::vector<std::string> kHumanoidTasks = {"humanoid-stand", "humanoid-walk", "humanoid-run"};

std::filesystem::path asset(const std::string& name) {
  return std::filesystem::path(MAXINFO_TEST_ASSET_DIR) / name;
}

// humanoid.xml with `from` replaced by `to`, written to the temp file `file`; returns its path.
std::string humanoid_variant(const std::string& from, const std::string& to,
                             const std::string& file) {
  return asset_variant("humanoid.xml", from, to, std::filesystem::temp_directory_path() / file);
}

// The task with its reward and observation open to the tests.
class Probe : public Humanoid {
 public:
  using Humanoid::Humanoid;
  using Humanoid::observation;
  using Humanoid::reward;
};

// The three tasks on one loaded model: stand, walk, run.
struct Probes {
  ModelPtr model = load_mujoco_model(asset("humanoid.xml"));
  Probe stand{model, "humanoid.xml", "humanoid-stand", 0.0};
  Probe walk{model, "humanoid.xml", "humanoid-walk", 1.0};
  Probe run{model, "humanoid.xml", "humanoid-run", 10.0};
  std::vector<Probe*> all() { return {&stand, &walk, &run}; }
  // Every task at (qpos, qvel) with ctrl = action (one step writes ctrl, set_state keeps it).
  void pose(const Eigen::VectorXd& qpos, const Eigen::VectorXd& qvel,
            const Eigen::VectorXd& action = Eigen::VectorXd::Zero(21)) {
    for (Probe* p : all()) {
      p->reset(0);
      p->step(action);
      p->set_state(qpos, qvel);
    }
  }
};

// The model's rest pose (torso at (0, 0, 1.5), upright, every joint at 0) with the torso at
// height z and turned by q.
Eigen::VectorXd rest_pose(const mjModel* m, double z = 1.5,
                          const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
  Eigen::VectorXd qpos = Eigen::Map<const Eigen::VectorXd>(m->qpos0, m->nq);
  qpos[2] = z;
  qpos.segment<4>(3) << q.w(), q.x(), q.y(), q.z();
  return qpos;
}

// The gaussian tolerance outside its bounds at distance d, margin w: 0.1^((d / w)^2).
double gaussian(double d, double w) {
  return std::pow(0.1, (d / w) * (d / w));
}

// dm_control's sizes: obs 67 (joint angles 21, head height, extremities 12, torso vertical 3,
// com velocity 3, qvel 27), actions 21, 5 physics steps of 0.005 s per control step, 1000 steps;
// the observation's parts where the model keeps them, and the gears of humanoid.xml.
TEST(HumanoidTasks, SizesAndLayoutAsDmControl) {
  const std::vector<double> gears = {40,  40, 40, 40, 40, 120, 80, 20, 20, 40, 40,
                                     120, 80, 20, 20, 20, 20,  40, 20, 20, 40};
  for (const std::string& name : kHumanoidTasks) {
    SCOPED_TRACE(name);
    EXPECT_EQ(environment_info(name).asset, "humanoid.xml");
    EXPECT_EQ(environment_info(name).default_action_repeat, 2);
    auto env = make_environment(name);
    auto& h = dynamic_cast<Humanoid&>(*env);
    EXPECT_EQ(env->name(), name);
    EXPECT_EQ(env->observation_spec().size(), 67);
    EXPECT_EQ(env->action_spec().size(), 21);
    EXPECT_EQ(env->physics_steps_per_step(), 5);
    EXPECT_EQ(h.step_limit(), 1000);
    const mjModel* m = h.model();
    EXPECT_EQ(m->opt.timestep, 0.005);
    EXPECT_EQ(m->nq, 28);
    EXPECT_EQ(m->nv, 27);
    ASSERT_EQ(m->nu, 21);
    for (int i = 0; i < 21; ++i) EXPECT_EQ(m->actuator_gear[6 * i], gears[i]) << i;
    const Eigen::VectorXd obs = env->reset(4);
    const mjData* d = h.data();
    for (int i = 0; i < 21; ++i) EXPECT_EQ(obs[i], d->qpos[7 + i]) << i;
    EXPECT_EQ(obs[21], d->xpos[3 * mj_name2id(m, mjOBJ_BODY, "head") + 2]);
    const int torso = mj_name2id(m, mjOBJ_BODY, "torso");
    for (int i = 0; i < 3; ++i) EXPECT_EQ(obs[34 + i], d->xmat[9 * torso + 6 + i]) << i;
    const int com = sensor_address(m, "torso_subtreelinvel");
    for (int i = 0; i < 3; ++i) EXPECT_EQ(obs[37 + i], d->sensordata[com + i]) << i;
    for (int i = 0; i < 27; ++i) EXPECT_EQ(obs[40 + i], d->qvel[i]) << i;
  }
}

// After 1000 control steps (25 s) the episode is truncated.
TEST(HumanoidTasks, TruncatesAfter25Seconds) {
  auto env = make_environment("humanoid-walk");
  env->reset(1);
  StepResult r;
  for (int t = 1; t <= 1000; ++t) {
    r = env->step(Eigen::VectorXd::Zero(21));
    ASSERT_EQ(r.truncated, t == 1000) << t;
  }
  EXPECT_NEAR(dynamic_cast<Humanoid&>(*env).data()->time, 25.0, 1e-9);
}

// The hands and feet in the torso's frame: at rest, from the bodies' offsets in humanoid.xml
// (the waist and pelvis each turned by the quaternion (1, 0, −.002, 0)); the same wherever the
// torso is and however it is turned, while the torso's z-row (zx, zy, zz) and the head's height
// follow the turn.
TEST(HumanoidTasks, ExtremitiesAndVerticalInTheTorsoFrame) {
  Probes p;
  const mjModel* m = p.model.get();
  const Eigen::Matrix3d r1 = Eigen::Quaterniond(1, 0, -0.002, 0).normalized().toRotationMatrix();
  const Eigen::Matrix3d r2 = r1 * r1;
  const Eigen::Vector3d pelvis =
      Eigen::Vector3d(-0.01, 0, -0.26) + r1 * Eigen::Vector3d(0, 0, -0.165);
  Eigen::VectorXd expected(12);
  expected << 0.36, 0.17, 0.06, pelvis + r2 * Eigen::Vector3d(0, 0.09, -0.833), 0.36, -0.17, 0.06,
      pelvis + r2 * Eigen::Vector3d(0, -0.09, -0.833);
  p.pose(rest_pose(m), Eigen::VectorXd::Zero(27));
  Eigen::VectorXd obs = p.stand.observation();
  EXPECT_NEAR(obs[21], 1.69, 1e-12);
  EXPECT_NEAR((obs.segment<12>(22) - expected).cwiseAbs().maxCoeff(), 0.0, 1e-12);
  EXPECT_NEAR((obs.segment<3>(34) - Eigen::Vector3d(0, 0, 1)).cwiseAbs().maxCoeff(), 0.0, 1e-12);
  // turned and moved: the same extremities; zx, zy, zz the turn's z-row
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()));
  const Eigen::Matrix3d r = q.toRotationMatrix();
  Eigen::VectorXd qpos = rest_pose(m, 2.0, q);
  qpos[0] = 1.2;
  qpos[1] = -0.4;
  p.pose(qpos, Eigen::VectorXd::Zero(27));
  obs = p.stand.observation();
  EXPECT_NEAR((p.stand.extremities() - expected).cwiseAbs().maxCoeff(), 0.0, 1e-12);
  EXPECT_NEAR((obs.segment<12>(22) - expected).cwiseAbs().maxCoeff(), 0.0, 1e-12);
  EXPECT_NEAR((obs.segment<3>(34) - r.row(2).transpose()).cwiseAbs().maxCoeff(), 0.0, 1e-12);
  EXPECT_NEAR(obs[21], 2.0 + 0.19 * r(2, 2), 1e-12);
  EXPECT_NEAR(p.stand.head_height(), obs[21], 0.0);
  EXPECT_NEAR(p.stand.torso_upright(), r(2, 2), 1e-12);
  // in the world the left hand is the torso's position plus r times its torso-frame offset
  const mjData* d = p.stand.data();
  const int hand = mj_name2id(m, mjOBJ_BODY, "left_hand");
  const Eigen::Vector3d world(d->xpos[3 * hand] - 1.2, d->xpos[3 * hand + 1] + 0.4,
                              d->xpos[3 * hand + 2] - 2.0);
  EXPECT_NEAR((world - r * expected.head<3>()).norm(), 0.0, 1e-12);
  EXPECT_GT((world - expected.head<3>()).norm(), 0.05);
}

// Rewards at poses worked out by hand (qvel 0 and ctrl 0 unless said): upright at rest every
// factor is 1 but walk's and run's move (speed 0: (5 · 0 + 1) / 6); the head below 1.4 m scales
// by the gaussian standing term, 0.1^((d / .35)²); a tilt to zz < .9 by the linear upright term
// 1 − (.9 − zz) / 1.9, 0 upside down.
TEST(HumanoidTasks, RewardsAtKnownPoses) {
  Probes p;
  const mjModel* m = p.model.get();
  const Eigen::VectorXd still = Eigen::VectorXd::Zero(27);
  p.pose(rest_pose(m), still);
  EXPECT_NEAR(p.stand.reward(), 1.0, 1e-12);
  EXPECT_NEAR(p.walk.reward(), 1.0 / 6.0, 1e-12);
  EXPECT_NEAR(p.run.reward(), 1.0 / 6.0, 1e-12);
  p.pose(rest_pose(m, 1.3), still);  // head at 1.49
  EXPECT_NEAR(p.stand.reward(), 1.0, 1e-12);
  p.pose(rest_pose(m, 1.0), still);  // head at 1.19: .21 below the bound
  EXPECT_NEAR(p.stand.reward() / gaussian(0.21, 0.35), 1.0, 1e-9);
  EXPECT_NEAR(p.walk.reward() / (gaussian(0.21, 0.35) / 6.0), 1.0, 1e-9);
  // lying on the floor, face up (turned by 90° about y): head at .1, zz = 0
  const Eigen::Quaterniond lying(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitY()));
  p.pose(rest_pose(m, 0.1, lying), still);
  EXPECT_NEAR(p.stand.head_height(), 0.1, 1e-12);
  const double lying_reward = gaussian(1.3, 0.35) * (1.0 - 0.9 / 1.9);
  EXPECT_NEAR(p.stand.reward() / lying_reward, 1.0, 1e-9);
  EXPECT_NEAR(p.run.reward() / (lying_reward / 6.0), 1.0, 1e-9);
  // tilted about x at height 1.5 (head above 1.4): zz = .95 keeps upright 1, zz = .5 does not
  for (const double zz : {0.95, 0.5}) {
    const Eigen::Quaterniond tilt(Eigen::AngleAxisd(std::acos(zz), Eigen::Vector3d::UnitX()));
    p.pose(rest_pose(m, 1.5, tilt), still);
    EXPECT_NEAR(p.stand.reward(), zz >= 0.9 ? 1.0 : 1.0 - (0.9 - zz) / 1.9, 1e-12) << zz;
  }
  const Eigen::Quaterniond upside_down(
      Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()));
  p.pose(rest_pose(m, 2.0, upside_down), still);
  for (Probe* task : p.all()) EXPECT_NEAR(task->reward(), 0.0, 1e-12) << task->name();
}

// The velocity terms, upright at rest with the whole body translating at (vx, vy): the com
// velocity is (vx, vy, 0); stand's dont_move is the mean of 0.1^((v / 2)²) over x and y; move is
// min(speed / target, 1) (target 1 walk, 10 run), entering as (5 move + 1) / 6. The small control
// term is (4 + mean(1 − u²)) / 5, with 1 − u² taken as 0 for |u| ≥ 1.
TEST(HumanoidTasks, VelocityAndControlTerms) {
  Probes p;
  const mjModel* m = p.model.get();
  struct Case {
    double vx, vy, walk_move, run_move;
  };
  for (const Case& c :
       {Case{0.3, 0.4, 0.5, 0.05}, Case{0.6, 0.8, 1.0, 0.1}, Case{-6.0, 8.0, 1.0, 1.0}}) {
    SCOPED_TRACE(c.vx);
    Eigen::VectorXd qvel = Eigen::VectorXd::Zero(27);
    qvel[0] = c.vx;
    qvel[1] = c.vy;
    p.pose(rest_pose(m), qvel);
    const Eigen::Vector3d com = p.walk.center_of_mass_velocity();
    EXPECT_NEAR((com - Eigen::Vector3d(c.vx, c.vy, 0)).norm(), 0.0, 1e-12);
    EXPECT_NEAR(p.walk.observation().segment<3>(37).norm(), com.norm(), 0.0);
    const double dont_move = (gaussian(c.vx, 2.0) + gaussian(c.vy, 2.0)) / 2.0;
    EXPECT_NEAR(p.stand.reward() / dont_move, 1.0, 1e-9);
    EXPECT_NEAR(p.walk.reward(), (5.0 * c.walk_move + 1.0) / 6.0, 1e-12);
    EXPECT_NEAR(p.run.reward(), (5.0 * c.run_move + 1.0) / 6.0, 1e-12);
  }
  Eigen::VectorXd action = Eigen::VectorXd::Zero(21);
  action.head<5>() << 0.5, -0.5, 1.0, -1.0, 0.2;
  p.pose(rest_pose(m), Eigen::VectorXd::Zero(27), action);
  EXPECT_EQ(p.stand.data()->ctrl[4], 0.2);
  const double small_control = (4.0 + (0.75 + 0.75 + 0.0 + 0.0 + 0.96 + 16.0) / 21.0) / 5.0;
  EXPECT_NEAR(p.stand.reward(), small_control, 1e-12);
  EXPECT_NEAR(p.walk.reward(), small_control / 6.0, 1e-12);
}

// Resets as dm_control's: every hinge ~ U(range) and the root's quaternion a normalised
// U[0, 1)^4 (components >= 0) at (0, 0, 1.5), at rest, drawn until nothing touches; the same
// pose for the same seed in every task, another for another seed.
TEST(HumanoidTasks, ResetsAreContactFree) {
  Probes p;
  const mjModel* m = p.model.get();
  for (std::uint64_t seed = 0; seed < 8; ++seed) {
    SCOPED_TRACE(seed);
    const Eigen::VectorXd obs = p.stand.reset(seed);
    const mjData* d = p.stand.data();
    EXPECT_EQ(d->ncon, 0);
    EXPECT_EQ(d->time, 0.0);
    EXPECT_EQ(Eigen::Vector3d(d->qpos[0], d->qpos[1], d->qpos[2]), Eigen::Vector3d(0, 0, 1.5));
    const Eigen::Map<const Eigen::Vector4d> quat(d->qpos + 3);
    EXPECT_NEAR(quat.norm(), 1.0, 1e-12);
    EXPECT_GE(quat.minCoeff(), 0.0);
    for (int j = 1; j < m->njnt; ++j) {
      EXPECT_GE(d->qpos[m->jnt_qposadr[j]], m->jnt_range[2 * j]) << j;
      EXPECT_LE(d->qpos[m->jnt_qposadr[j]], m->jnt_range[2 * j + 1]) << j;
    }
    for (int i = 0; i < m->nv; ++i) EXPECT_EQ(d->qvel[i], 0.0) << i;
    EXPECT_EQ(p.walk.reset(seed), obs);
    EXPECT_EQ(p.run.reset(seed), obs);
    EXPECT_NE(p.stand.reset(seed + 100), obs);
  }
}

// Models that cannot serve the task are refused with the missing piece named; a timestep that
// divides the control step of 0.025 s sets the physics steps per control step.
TEST(HumanoidTasks, ModelLackingANameIsRefused) {
  auto refusal = [](const std::string& file) -> std::string {
    try {
      make_environment("humanoid-walk", file);
    } catch (const UsageError& e) {
      return e.what();
    }
    return "accepted";
  };
  const std::string no_head = humanoid_variant("<body name=\"head\"", "<body name=\"skull\"",
                                               "maxinfo_humanoid_nohead.xml");
  std::string msg = refusal(no_head);
  EXPECT_THAT(msg, ::testing::HasSubstr("cannot serve task humanoid-walk: it lacks body 'head'"));
  EXPECT_THAT(msg, ::testing::HasSubstr(no_head));
  const std::string no_sensor =
      humanoid_variant("<subtreelinvel name=\"torso_subtreelinvel\" body=\"torso\"/>", "",
                       "maxinfo_humanoid_ns.xml");
  EXPECT_THAT(refusal(no_sensor), ::testing::HasSubstr("it lacks sensor 'torso_subtreelinvel'"));
  EXPECT_THAT(
      refusal(humanoid_variant("<subtreelinvel name=\"torso_subtreelinvel\" body=\"torso\"/>",
                               "<touch name=\"torso_subtreelinvel\" site=\"torso\"/>",
                               "maxinfo_humanoid_touch.xml")),
      ::testing::HasSubstr("'torso_subtreelinvel' is 1-dimensional (needs 3)"));
  EXPECT_THAT(
      refusal(humanoid_variant("<geom name=\"head\"",
                               "<joint name=\"neck\" limited=\"false\"/><geom name=\"head\"",
                               "maxinfo_humanoid_neck.xml")),
      ::testing::HasSubstr("nq = 29, nv = 28 (needs 28 and 27"));
  EXPECT_THAT(refusal(asset("cheetah.xml").string()),
              ::testing::HasSubstr("body 'head', body 'left_hand'"));
  EXPECT_THAT(
      refusal(
          humanoid_variant("timestep=\"0.005\"", "timestep=\"0.004\"", "maxinfo_humanoid_dt4.xml")),
      ::testing::HasSubstr("its timestep 0.004 s does not divide the control timestep of 0.025 s"));
  auto fine = make_environment(
      "humanoid-walk",
      humanoid_variant("timestep=\"0.005\"", "timestep=\"0.0025\"", "maxinfo_humanoid_dt25.xml"));
  EXPECT_EQ(fine->physics_steps_per_step(), 10);
}

// The observation entries a golden rollout pins.
const std::vector<int> kPinned = {0, 20, 21, 22, 26, 30, 33, 34, 36, 37, 38, 39, 40, 43, 66};

// Seed 3, each motor at ±0.7 in 20-step blocks offset by 7 steps per motor and by offset per
// task, for 300 steps: kPinned of the observation, then the reward, at the steps of golden; the
// return over the 300 steps. Our model's values, which equal those of dm_control's own
// humanoid.xml (with its includes, through env.model) to the last digit over whole episodes.
void check_golden_rollout(const std::string& task, int offset,
                          const std::map<int, std::vector<double>>& golden, double total) {
  auto env = make_environment(task);
  const Eigen::VectorXd first = env->reset(3);
  const std::vector<double> reset = {0.61644425246942736,
                                     -1.4412833118896675,
                                     1.4911676635827511,
                                     0.47519378837147969,
                                     0.22713047139980375,
                                     0.12873775683341016,
                                     -1.0857313206939763,
                                     -0.22714839747269661,
                                     -0.046485981143415039,
                                     0,
                                     0,
                                     0,
                                     0,
                                     0,
                                     0};
  for (std::size_t i = 0; i < kPinned.size(); ++i)
    EXPECT_NEAR(first[kPinned[i]], reset[i], 1e-12) << kPinned[i];
  double sum = 0.0;
  for (int t = 1; t <= 300; ++t) {
    Eigen::VectorXd a(21);
    for (int k = 0; k < 21; ++k) a[k] = (t + 7 * k + offset) % 40 < 20 ? 0.7 : -0.7;
    const StepResult r = env->step(a);
    sum += r.reward;
    const auto it = golden.find(t);
    if (it == golden.end()) continue;
    for (std::size_t i = 0; i < kPinned.size(); ++i)
      EXPECT_NEAR(r.observation[kPinned[i]], it->second[i], 1e-8) << t << " " << kPinned[i];
    EXPECT_NEAR(r.reward / it->second.back(), 1.0, 1e-8) << t;
  }
  EXPECT_NEAR(sum / total, 1.0, 1e-8);
}

TEST(HumanoidTasks, StandGoldenRollout) {
  check_golden_rollout(
      "humanoid-stand", 0,
      {{1,
        {0.5747705819303891, -1.694231672212579, 1.493531703497373, 0.45515846258395892,
         0.24161903614748684, 0.10995985127550215, -1.0892663044515309, -0.21643932558570061,
         -0.039561347707020494, 0.057655444558398876, 0.0093373733501287328, -0.21074340446889653,
         -0.041798842960005238, -0.18762448066339157, -7.7723913936413975, 0.45550834489228759}},
       {150,
        {-0.25015645554468552, 0.88139733129698672, 0.47791771750384082, 0.082544757895570073,
         0.1201296695572571, 0.15503004849711541, -0.42194380820848798, -0.13685947580634295,
         0.37469966834035884, -0.36192501063548682, 0.14995734109163184, 0.2500798162693797,
         -0.34244853967251981, -2.1547925445857645, 0.051963939276622267, 7.1612364305131327e-08}},
       {300,
        {0.11519722106417053, -1.267183119932936, 0.11669213731082194, 0.48989186398803969,
         -0.019173645777512141, 0.11125551208203584, -1.0585161178182332, 0.66762196881337599,
         -0.34655395785070936, -0.41549255020777076, -0.56860912107794792, 0.1378386256874338,
         -0.28807082187318284, 1.4455911007827029, 19.806980769623671, 9.6864893215797463e-15}}},
      4.7082316768370527);
}

TEST(HumanoidTasks, WalkGoldenRollout) {
  check_golden_rollout(
      "humanoid-walk", 11,
      {{1,
        {0.71747045973951151, -1.6802673759017743, 1.4783742099530981, 0.48268801598510763,
         0.23773828450911932, 0.099242226614003573, -1.1145267235001211, -0.2102387456197195,
         -0.071284198255029102, 0.056856752680043851, -0.0097642038328145074, -0.25593801543311823,
         0.51345022361233095, 1.5799601631375024, -3.5054551241265175, 0.094678319599992428}},
       {150,
        {-0.83079723700260866, 0.63312819933311903, 0.30938575783526823, -0.02677392557755949,
         -0.23568665348003626, -0.16603627620067291, -0.094223724644317136, -0.34555295481452236,
         0.42153679822654655, -0.36495055167789592, 0.086340922252732905, 0.68667579828453484,
         -0.64002157986386921, -0.26800807777358421, -0.91930082056894658, 6.3096728020225062e-11}},
       {300,
        {-0.79267769302638835, 0.84469981988698262, 0.27060092664338664, 0.10438668639001564,
         -0.029241280187954119, -0.33520192880398936, -0.60325192155293661, 0.49728583415165317,
         0.40800978867776022, -0.25557002835503284, -0.13964132900241941, 0.051667332893124682,
         -0.63663458566144315, -1.2780671718916281, -1.7804212412180798, 1.0582141592873402e-11}}},
      0.51834297929646878);
}

TEST(HumanoidTasks, RunGoldenRollout) {
  check_golden_rollout(
      "humanoid-run", 23,
      {{1,
        {0.64451315361175598, -1.1636785134916396, 1.4833734706583028, 0.47778955905832426,
         0.21250692026070833, 0.1501769321745331, -1.0589019302590037, -0.19867656926989768,
         -0.056974861015320066, 0.036223939904043254, -0.015920681523283478, -0.21518348729327721,
         -0.24225031675102121, 0.077155374775093308, 17.358205084087089, 0.07609098242245281}},
       {150,
        {-0.58315543304343498, -1.5796588502666868, 0.087537869216670616, 0.39397298148545506,
         -0.64117376153623984, 0.11249357719627769, -0.60084488728048335, 0.99988465885006983,
         0.0077992092389210389, 0.21639639028131438, -0.18061632281667908, 0.41563535687903436,
         -0.035469164923354009, -2.3525170419377579, -0.0091652015535875798,
         7.8931021222536849e-16}},
       {300,
        {0.19168838774568575, 0.73587127316692325, 0.12691157307675849, 0.081996499965624109,
         0.10648163176646226, -0.012898320380182328, -0.45097650284389751, -0.44917596525562764,
         -0.40108195526322787, -1.046036560267311, 0.18020613074963174, 0.20530352843297656,
         -0.47122206309007636, 0.4837135306223016, -4.0001511682415813, 4.2650052504587277e-15}}},
      0.90909753626572987);
}

}  // namespace
}  // namespace maxinfo::deep
