#include "maxinfo/deep/envs/dm_control_tasks.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include "maxinfo/core/error.hpp"
#include "maxinfo/deep/envs/rewards.hpp"

namespace maxinfo::deep {
namespace {

// Row-major 3x3 xmat entries: zz = 8, xz = 2 (dm_control's naming).
constexpr int kZZ = 8;
constexpr int kXZ = 2;

// dm_control's quadratic small-control term tolerance(u, margin 1, value 0): 1 - u^2 on |u| < 1.
double small_control_term(double u) {
  return tolerance(u, 0.0, 0.0, 1.0, Sigmoid::quadratic, 0.0);
}

}  // namespace

// ---------------------------------------------------------------------------- pendulum

PendulumSwingup::PendulumSwingup(ModelPtr model, std::string model_file)
    : MujocoEnvironment("pendulum-swingup", std::move(model), std::move(model_file),
                        {.joints = {"hinge"}, .actuators = {"torque"}, .bodies = {"pole"}}, 3) {
  const int hinge = object_id(this->model(), mjOBJ_JOINT, "hinge");
  hinge_qpos_ = this->model()->jnt_qposadr[hinge];
  hinge_dof_ = this->model()->jnt_dofadr[hinge];
  pole_body_ = object_id(this->model(), mjOBJ_BODY, "pole");
}

void PendulumSwingup::initialize_episode(core::Rng& rng) {
  mutable_data()->qpos[hinge_qpos_] = uniform(rng, -std::numbers::pi, std::numbers::pi);
}

Eigen::VectorXd PendulumSwingup::observation() const {
  const mjData* d = data();
  Eigen::VectorXd obs(3);
  obs << d->xmat[9 * pole_body_ + kZZ], d->xmat[9 * pole_body_ + kXZ], d->qvel[hinge_dof_];
  return obs;
}

double PendulumSwingup::reward() const {
  const double cos_bound = std::cos(8.0 * std::numbers::pi / 180.0);
  return tolerance(data()->xmat[9 * pole_body_ + kZZ], cos_bound, 1.0);
}

// ---------------------------------------------------------------------------- cartpole

namespace {

std::string cartpole_name(bool swing_up, bool sparse) {
  return std::string("cartpole-") + (swing_up ? "swingup" : "balance") + (sparse ? "_sparse" : "");
}

}  // namespace

Cartpole::Cartpole(ModelPtr model, std::string model_file, bool swing_up, bool sparse)
    : MujocoEnvironment(
          cartpole_name(swing_up, sparse), std::move(model), std::move(model_file),
          {.joints = {"slider", "hinge_1"}, .actuators = {"slide"}, .bodies = {"pole_1"}}, 5),
      swing_up_(swing_up),
      sparse_(sparse) {
  const mjModel* m = this->model();
  const int slider = object_id(m, mjOBJ_JOINT, "slider");
  const int hinge = object_id(m, mjOBJ_JOINT, "hinge_1");
  slider_qpos_ = m->jnt_qposadr[slider];
  hinge_qpos_ = m->jnt_qposadr[hinge];
  slider_dof_ = m->jnt_dofadr[slider];
  hinge_dof_ = m->jnt_dofadr[hinge];
  pole_body_ = object_id(m, mjOBJ_BODY, "pole_1");
}

void Cartpole::initialize_episode(core::Rng& rng) {
  mjData* d = mutable_data();
  if (swing_up_) {
    d->qpos[slider_qpos_] = 0.01 * core::standard_normal(rng);
    d->qpos[hinge_qpos_] = std::numbers::pi + 0.01 * core::standard_normal(rng);
  } else {
    d->qpos[slider_qpos_] = uniform(rng, -0.1, 0.1);
    d->qpos[hinge_qpos_] = uniform(rng, -0.034, 0.034);
  }
  for (int i = 0; i < model()->nv; ++i) d->qvel[i] = 0.01 * core::standard_normal(rng);
}

Eigen::VectorXd Cartpole::observation() const {
  const mjData* d = data();
  Eigen::VectorXd obs(5);
  obs << d->qpos[slider_qpos_], d->xmat[9 * pole_body_ + kZZ], d->xmat[9 * pole_body_ + kXZ],
      d->qvel[slider_dof_], d->qvel[hinge_dof_];
  return obs;
}

double Cartpole::reward() const {
  const mjData* d = data();
  const double x = d->qpos[slider_qpos_];
  const double cos_theta = d->xmat[9 * pole_body_ + kZZ];
  if (sparse_) {
    return tolerance(x, -0.25, 0.25) * tolerance(cos_theta, 0.995, 1.0);
  }
  const double upright = (cos_theta + 1.0) / 2.0;
  const double centered = (1.0 + tolerance(x, 0.0, 0.0, 2.0)) / 2.0;
  const double small_control = (4.0 + small_control_term(d->ctrl[0])) / 5.0;
  const double small_velocity = (1.0 + tolerance(d->qvel[hinge_dof_], 0.0, 0.0, 5.0)) / 2.0;
  return upright * small_control * small_velocity * centered;
}

// ---------------------------------------------------------------------------- point mass

PointMass::PointMass(ModelPtr model, std::string model_file)
    : MujocoEnvironment("point_mass-easy", std::move(model), std::move(model_file),
                        {.joints = {"root_x", "root_y"},
                         .actuators = {"t1", "t2"},
                         .geoms = {"pointmass", "target"}},
                        4) {
  mass_geom_ = object_id(this->model(), mjOBJ_GEOM, "pointmass");
  target_geom_ = object_id(this->model(), mjOBJ_GEOM, "target");
}

void PointMass::initialize_episode(core::Rng& rng) {
  randomize_limited_and_rotational_joints(rng);
}

Eigen::VectorXd PointMass::observation() const {
  const mjData* d = data();
  Eigen::VectorXd obs(4);
  obs << d->qpos[0], d->qpos[1], d->qvel[0], d->qvel[1];
  return obs;
}

double PointMass::reward() const {
  const mjModel* m = model();
  const mjData* d = data();
  const Eigen::Map<const Eigen::Vector3d> mass(d->geom_xpos + 3 * mass_geom_);
  const Eigen::Map<const Eigen::Vector3d> target(d->geom_xpos + 3 * target_geom_);
  const double target_size = m->geom_size[3 * target_geom_];
  const double near = tolerance((mass - target).norm(), 0.0, target_size, target_size);
  double control = 0.0;
  for (int i = 0; i < m->nu; ++i) control += small_control_term(d->ctrl[i]);
  control /= m->nu;
  return near * (control + 4.0) / 5.0;
}

// ---------------------------------------------------------------------------- reacher

Reacher::Reacher(ModelPtr model, std::string model_file, std::string name, double target_size)
    : MujocoEnvironment(std::move(name), std::move(model), std::move(model_file),
                        {.joints = {"shoulder", "wrist"},
                         .actuators = {"shoulder", "wrist"},
                         .geoms = {"finger"}},
                        6),
      target_size_(target_size) {
  finger_geom_ = object_id(this->model(), mjOBJ_GEOM, "finger");
}

void Reacher::initialize_episode(core::Rng& rng) {
  randomize_limited_and_rotational_joints(rng);
  const double angle = uniform(rng, 0.0, 2.0 * std::numbers::pi);
  const double radius = uniform(rng, 0.05, 0.20);
  target_ = {radius * std::sin(angle), radius * std::cos(angle)};
}

Eigen::VectorXd Reacher::observation() const {
  const mjData* d = data();
  const double* finger = d->geom_xpos + 3 * finger_geom_;
  Eigen::VectorXd obs(6);
  obs << d->qpos[0], d->qpos[1], target_.x() - finger[0], target_.y() - finger[1], d->qvel[0],
      d->qvel[1];
  return obs;
}

double Reacher::reward() const {
  const double* finger = data()->geom_xpos + 3 * finger_geom_;
  const double dist = (target_ - Eigen::Vector2d(finger[0], finger[1])).norm();
  const double radii = target_size_ + model()->geom_size[3 * finger_geom_];
  return tolerance(dist, 0.0, radii);
}

// ---------------------------------------------------------------------------- cheetah

namespace {

// dm_control's cheetah: physics steps run at reset to let the randomised pose settle.
constexpr int kCheetahSettleSteps = 200;
// dm_control's run speed: the reward is 1 from this torso subtree x velocity on.
constexpr double kCheetahRunSpeed = 10.0;

}  // namespace

CheetahRun::CheetahRun(ModelPtr model, std::string model_file)
    : MujocoEnvironment("cheetah-run", std::move(model), std::move(model_file),
                        {.joints = {"rootx", "rootz", "rooty", "bthigh", "bshin", "bfoot", "fthigh",
                                    "fshin", "ffoot"},
                         .actuators = {"bthigh", "bshin", "bfoot", "fthigh", "fshin", "ffoot"},
                         .bodies = {"torso"}},
                        17) {
  const mjModel* m = this->model();
  // obs = (qpos[1:], qvel) has 17 entries only for the 9 one-DoF joints with rootx first
  if (m->nq != 9 || m->nv != 9 || m->jnt_qposadr[object_id(m, mjOBJ_JOINT, "rootx")] != 0) {
    usage_fail("env.model '" + this->model_file() +
               "' cannot serve task cheetah-run: it has nq = " + std::to_string(m->nq) +
               ", nv = " + std::to_string(m->nv) + " (needs 9 and 9, joint 'rootx' first)");
  }
  const int torso = object_id(m, mjOBJ_BODY, "torso");
  speed_adr_ = -1;
  for (int s = 0; s < m->nsensor; ++s) {
    if (m->sensor_type[s] == mjSENS_SUBTREELINVEL && m->sensor_objid[s] == torso) {
      speed_adr_ = m->sensor_adr[s];
      break;
    }
  }
  if (speed_adr_ < 0) {
    usage_fail("env.model '" + this->model_file() +
               "' cannot serve task cheetah-run: it lacks a subtreelinvel sensor on body 'torso'");
  }
}

double CheetahRun::speed() const {
  return data()->sensordata[speed_adr_];
}

void CheetahRun::initialize_episode(core::Rng& rng) {
  const mjModel* m = model();
  mjData* d = mutable_data();
  // limited joints only (rooty is an unlimited hinge and stays 0), in joint order
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_limited[j]) {
      d->qpos[m->jnt_qposadr[j]] = uniform(rng, m->jnt_range[2 * j], m->jnt_range[2 * j + 1]);
    }
  }
  // dm_control's physics.step(nstep=200), legacy_step: as MujocoEnvironment::step, the first
  // sub-step is mj_step2 on the stages that the reset's mj_forward left (ctrl is 0 throughout)
  constexpr std::array<int, 3> kBad{mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC};
  std::array<int, 3> before{};
  for (std::size_t i = 0; i < kBad.size(); ++i) before[i] = d->warning[kBad[i]].number;
  if (m->opt.integrator == mjINT_RK4) {
    for (int i = 0; i < kCheetahSettleSteps; ++i) mj_step(m, d);
  } else {
    mj_step2(m, d);
    for (int i = 1; i < kCheetahSettleSteps; ++i) mj_step(m, d);
  }
  mj_step1(m, d);
  for (std::size_t i = 0; i < kBad.size(); ++i) {
    if (d->warning[kBad[i]].number != before[i]) {
      fail("cheetah-run: MuJoCo found a bad state while the initial pose settled");
    }
  }
  d->time = 0.0;
}

Eigen::VectorXd CheetahRun::observation() const {
  const mjData* d = data();
  Eigen::VectorXd obs(17);
  for (int i = 1; i < 9; ++i) obs[i - 1] = d->qpos[i];
  for (int i = 0; i < 9; ++i) obs[8 + i] = d->qvel[i];
  return obs;
}

double CheetahRun::reward() const {
  return tolerance(speed(), kCheetahRunSpeed, std::numeric_limits<double>::infinity(),
                   kCheetahRunSpeed, Sigmoid::linear, 0.0);
}

// ---------------------------------------------------------------------------- acrobot

Acrobot::Acrobot(ModelPtr model, std::string model_file, bool sparse)
    : MujocoEnvironment(sparse ? "acrobot-swingup_sparse" : "acrobot-swingup", std::move(model),
                        std::move(model_file),
                        {.joints = {"shoulder", "elbow"},
                         .actuators = {"elbow"},
                         .bodies = {"upper_arm", "lower_arm"},
                         .sites = {"tip", "target"}},
                        6),
      sparse_(sparse) {
  const mjModel* m = this->model();
  shoulder_qpos_ = m->jnt_qposadr[object_id(m, mjOBJ_JOINT, "shoulder")];
  elbow_qpos_ = m->jnt_qposadr[object_id(m, mjOBJ_JOINT, "elbow")];
  upper_body_ = object_id(m, mjOBJ_BODY, "upper_arm");
  lower_body_ = object_id(m, mjOBJ_BODY, "lower_arm");
  tip_site_ = object_id(m, mjOBJ_SITE, "tip");
  target_site_ = object_id(m, mjOBJ_SITE, "target");
}

void Acrobot::initialize_episode(core::Rng& rng) {
  mutable_data()->qpos[shoulder_qpos_] = uniform(rng, -std::numbers::pi, std::numbers::pi);
  mutable_data()->qpos[elbow_qpos_] = uniform(rng, -std::numbers::pi, std::numbers::pi);
}

Eigen::VectorXd Acrobot::observation() const {
  const mjData* d = data();
  Eigen::VectorXd obs(6);
  // dm_control's orientations: the horizontal (xz) then the vertical (zz) parts of both z-axes
  obs << d->xmat[9 * upper_body_ + kXZ], d->xmat[9 * lower_body_ + kXZ],
      d->xmat[9 * upper_body_ + kZZ], d->xmat[9 * lower_body_ + kZZ], d->qvel[0], d->qvel[1];
  return obs;
}

double Acrobot::to_target() const {
  const mjData* d = data();
  double sq = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double diff = d->site_xpos[3 * target_site_ + k] - d->site_xpos[3 * tip_site_ + k];
    sq += diff * diff;
  }
  return std::sqrt(sq);
}

double Acrobot::reward() const {
  const double radius = model()->site_size[3 * target_site_];
  return tolerance(to_target(), 0.0, radius, sparse_ ? 0.0 : 1.0);
}

// ---------------------------------------------------------------------------- ball in cup

BallInCup::BallInCup(ModelPtr model, std::string model_file)
    : MujocoEnvironment("ball_in_cup-catch", std::move(model), std::move(model_file),
                        {.joints = {"cup_x", "cup_z", "ball_x", "ball_z"},
                         .actuators = {"x", "z"},
                         .bodies = {"ball"},
                         .geoms = {"ball"},
                         .sites = {"target"}},
                        8, 10) {
  const mjModel* m = this->model();
  if (m->nq != 4 || m->nv != 4)
    usage_fail("env.model '" + this->model_file() +
               "' cannot serve task ball_in_cup-catch: it has nq = " + std::to_string(m->nq) +
               ", nv = " + std::to_string(m->nv) + " (needs 4 and 4)");
  ball_x_qpos_ = m->jnt_qposadr[object_id(m, mjOBJ_JOINT, "ball_x")];
  ball_z_qpos_ = m->jnt_qposadr[object_id(m, mjOBJ_JOINT, "ball_z")];
  ball_body_ = object_id(m, mjOBJ_BODY, "ball");
  ball_geom_ = object_id(m, mjOBJ_GEOM, "ball");
  target_site_ = object_id(m, mjOBJ_SITE, "target");
}

void BallInCup::initialize_episode(core::Rng& rng) {
  const mjModel* m = model();
  mjData* d = mutable_data();
  // dm_control draws the ball again until the forward pass finds no contact
  do {
    d->qpos[ball_x_qpos_] = uniform(rng, -0.2, 0.2);
    d->qpos[ball_z_qpos_] = uniform(rng, 0.2, 0.5);
    mj_forward(m, d);
  } while (d->ncon > 0);
}

Eigen::VectorXd BallInCup::observation() const {
  const mjData* d = data();
  Eigen::VectorXd obs(8);
  for (int i = 0; i < 4; ++i) obs[i] = d->qpos[i];
  for (int i = 0; i < 4; ++i) obs[4 + i] = d->qvel[i];
  return obs;
}

double BallInCup::reward() const {
  return in_target() ? 1.0 : 0.0;
}

bool BallInCup::in_target() const {
  const mjModel* m = model();
  const mjData* d = data();
  const double ball = m->geom_size[3 * ball_geom_];
  // x and z of the target site minus the ball body's, against the box's x and z half-sizes
  for (int k : {0, 2}) {
    const double gap = std::abs(d->site_xpos[3 * target_site_ + k] - d->xpos[3 * ball_body_ + k]);
    if (!(gap < m->site_size[3 * target_site_ + k] - ball)) return false;
  }
  return true;
}

}  // namespace maxinfo::deep
