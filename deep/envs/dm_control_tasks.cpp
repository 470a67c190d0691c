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

// ---------------------------------------------------------------------------- finger

namespace {

constexpr double kFingerSpinVelocity = 15.0;  // dm_control finger _SPIN_VELOCITY
constexpr double kFingerSpinDamping = 0.03;   // the spinner's damping in finger-spin
constexpr int kFingerMaxResets = 1000;        // dm_control's _set_random_joint_angles attempts

// UsageError unless model (from file) has nq and nv as task needs.
void require_dofs(const mjModel* m, const std::string& file, const std::string& task, int nq,
                  int nv) {
  if (m->nq != nq || m->nv != nv)
    usage_fail("env.model '" + file + "' cannot serve task " + task +
               ": it has nq = " + std::to_string(m->nq) + ", nv = " + std::to_string(m->nv) +
               " (needs " + std::to_string(nq) + " and " + std::to_string(nv) + ")");
}

}  // namespace

Finger::Finger(ModelPtr model, std::string model_file, std::string name, double target_radius)
    : MujocoEnvironment(
          std::move(name), std::move(model), std::move(model_file),
          {.joints = {"proximal", "distal", "hinge"},
           .actuators = {"proximal", "distal"},
           .geoms = {"cap1"},
           .sites = {"tip", "target", "touchtop", "touchbottom"},
           .sensors = {"proximal", "distal", "proximal_velocity", "distal_velocity",
                       "hinge_velocity", "tip", "target", "spinner", "touchtop", "touchbottom"}},
          target_radius > 0.0 ? 12 : 9, 2),
      target_radius_(target_radius) {
  // the copy is made here, before anyone (a renderer) holds the model
  mjModel* m = own_model();
  hinge_joint_ = object_id(m, mjOBJ_JOINT, "hinge");
  target_site_ = object_id(m, mjOBJ_SITE, "target");
  cap1_geom_ = object_id(m, mjOBJ_GEOM, "cap1");
  proximal_adr_ = sensor_address(m, "proximal");
  distal_adr_ = sensor_address(m, "distal");
  proximal_vel_adr_ = sensor_address(m, "proximal_velocity");
  distal_vel_adr_ = sensor_address(m, "distal_velocity");
  hinge_vel_adr_ = sensor_address(m, "hinge_velocity");
  tip_adr_ = sensor_address(m, "tip");
  target_adr_ = sensor_address(m, "target");
  spinner_adr_ = sensor_address(m, "spinner");
  touchtop_adr_ = sensor_address(m, "touchtop");
  touchbottom_adr_ = sensor_address(m, "touchbottom");
  if (target_radius_ == 0.0) {
    // spin: a freer spinner, and neither the target nor the tip is drawn
    m->dof_damping[m->jnt_dofadr[hinge_joint_]] = kFingerSpinDamping;
    m->site_rgba[4 * target_site_ + 3] = 0.0f;
    m->site_rgba[4 * object_id(m, mjOBJ_SITE, "tip") + 3] = 0.0f;
  }
}

void Finger::initialize_episode(core::Rng& rng) {
  mjModel* m = own_model();
  mjData* d = mutable_data();
  if (target_radius_ > 0.0) {
    // the target on the circle the tip sweeps: radius = cap1's size summed, as dm_control
    const double angle = uniform(rng, -std::numbers::pi, std::numbers::pi);
    const double hinge_x = d->xanchor[3 * hinge_joint_], hinge_z = d->xanchor[3 * hinge_joint_ + 2];
    const double radius = m->geom_size[3 * cap1_geom_] + m->geom_size[3 * cap1_geom_ + 1] +
                          m->geom_size[3 * cap1_geom_ + 2];
    m->site_pos[3 * target_site_] = hinge_x + radius * std::sin(angle);
    m->site_pos[3 * target_site_ + 2] = hinge_z + radius * std::cos(angle);
    m->site_size[3 * target_site_] = target_radius_;
  }
  for (int attempt = 0; attempt < kFingerMaxResets; ++attempt) {
    randomize_limited_and_rotational_joints(rng);
    mj_forward(m, d);
    if (d->ncon == 0) return;
  }
  fail(name() + ": no contact-free initial state in " + std::to_string(kFingerMaxResets) +
       " draws");
}

Eigen::VectorXd Finger::observation() const {
  const double* s = data()->sensordata;
  Eigen::VectorXd obs(observation_spec().size());
  obs.head(9) << s[proximal_adr_], s[distal_adr_], s[tip_adr_] - s[spinner_adr_],
      s[tip_adr_ + 2] - s[spinner_adr_ + 2], s[proximal_vel_adr_], s[distal_vel_adr_],
      s[hinge_vel_adr_], std::log1p(s[touchtop_adr_]), std::log1p(s[touchbottom_adr_]);
  if (target_radius_ > 0.0) {
    obs.tail(3) << s[target_adr_] - s[spinner_adr_], s[target_adr_ + 2] - s[spinner_adr_ + 2],
        dist_to_target();
  }
  return obs;
}

double Finger::dist_to_target() const {
  const double* s = data()->sensordata;
  // dm_control's (target − spinner) − (tip − spinner), in x and z
  const double dx = (s[target_adr_] - s[spinner_adr_]) - (s[tip_adr_] - s[spinner_adr_]);
  const double dz =
      (s[target_adr_ + 2] - s[spinner_adr_ + 2]) - (s[tip_adr_ + 2] - s[spinner_adr_ + 2]);
  return std::sqrt(dx * dx + dz * dz) - model()->site_size[3 * target_site_];
}

double Finger::reward() const {
  if (target_radius_ > 0.0) return dist_to_target() <= 0.0 ? 1.0 : 0.0;
  return data()->sensordata[hinge_vel_adr_] <= -kFingerSpinVelocity ? 1.0 : 0.0;
}

// ---------------------------------------------------------------------------- hopper

namespace {

constexpr double kHopperStandHeight = 0.6;  // dm_control hopper _STAND_HEIGHT
constexpr double kHopperHopSpeed = 2.0;     // dm_control hopper _HOP_SPEED

}  // namespace

Hopper::Hopper(ModelPtr model, std::string model_file, bool hopping)
    : MujocoEnvironment(hopping ? "hopper-hop" : "hopper-stand", std::move(model),
                        std::move(model_file),
                        {.joints = {"rootx", "rootz", "rooty", "waist", "hip", "knee", "ankle"},
                         .actuators = {"waist", "hip", "knee", "ankle"},
                         .bodies = {"torso", "foot"},
                         .sensors = {"torso_subtreelinvel", "touch_toe", "touch_heel"}},
                        15, 4),
      hopping_(hopping) {
  const mjModel* m = this->model();
  require_dofs(m, this->model_file(), name(), 7, 7);
  torso_body_ = object_id(m, mjOBJ_BODY, "torso");
  foot_body_ = object_id(m, mjOBJ_BODY, "foot");
  speed_adr_ = sensor_address(m, "torso_subtreelinvel");
  toe_adr_ = sensor_address(m, "touch_toe");
  heel_adr_ = sensor_address(m, "touch_heel");
}

void Hopper::initialize_episode(core::Rng& rng) {
  randomize_limited_and_rotational_joints(rng);
}

Eigen::VectorXd Hopper::observation() const {
  const mjData* d = data();
  Eigen::VectorXd obs(15);
  for (int i = 1; i < 7; ++i) obs[i - 1] = d->qpos[i];
  for (int i = 0; i < 7; ++i) obs[6 + i] = d->qvel[i];
  obs[13] = std::log1p(d->sensordata[toe_adr_]);
  obs[14] = std::log1p(d->sensordata[heel_adr_]);
  return obs;
}

double Hopper::height() const {
  return data()->xipos[3 * torso_body_ + 2] - data()->xipos[3 * foot_body_ + 2];
}

double Hopper::reward() const {
  const mjData* d = data();
  const double standing = tolerance(height(), kHopperStandHeight, 2.0);
  if (hopping_) {
    return standing * tolerance(d->sensordata[speed_adr_], kHopperHopSpeed,
                                std::numeric_limits<double>::infinity(), kHopperHopSpeed / 2,
                                Sigmoid::linear, 0.5);
  }
  double control = 0.0;
  for (int i = 0; i < model()->nu; ++i) control += small_control_term(d->ctrl[i]);
  return standing * (control / model()->nu + 4.0) / 5.0;
}

// ---------------------------------------------------------------------------- walker

namespace {

constexpr double kWalkerStandHeight = 1.2;  // dm_control walker _STAND_HEIGHT
constexpr int kXX = 0;                      // row-major xmat entry xx

}  // namespace

Walker::Walker(ModelPtr model, std::string model_file, std::string name, double move_speed)
    : MujocoEnvironment(std::move(name), std::move(model), std::move(model_file),
                        {.joints = {"rootz", "rootx", "rooty", "right_hip", "right_knee",
                                    "right_ankle", "left_hip", "left_knee", "left_ankle"},
                         .actuators = {"right_hip", "right_knee", "right_ankle", "left_hip",
                                       "left_knee", "left_ankle"},
                         .bodies = {"torso"},
                         .sensors = {"torso_subtreelinvel"}},
                        24, 10),
      move_speed_(move_speed) {
  const mjModel* m = this->model();
  require_dofs(m, this->model_file(), this->name(), 9, 9);
  if (m->nbody != 8)
    usage_fail("env.model '" + this->model_file() + "' cannot serve task " + this->name() +
               ": it has " + std::to_string(m->nbody - 1) + " bodies (needs 7: the observation " +
               "holds two entries of each one's orientation)");
  torso_body_ = object_id(m, mjOBJ_BODY, "torso");
  speed_adr_ = sensor_address(m, "torso_subtreelinvel");
}

void Walker::initialize_episode(core::Rng& rng) {
  randomize_limited_and_rotational_joints(rng);
}

Eigen::VectorXd Walker::observation() const {
  const mjData* d = data();
  Eigen::VectorXd obs(24);
  for (int b = 1; b < 8; ++b) {
    obs[2 * (b - 1)] = d->xmat[9 * b + kXX];
    obs[2 * (b - 1) + 1] = d->xmat[9 * b + kXZ];
  }
  obs[14] = d->xpos[3 * torso_body_ + 2];
  for (int i = 0; i < 9; ++i) obs[15 + i] = d->qvel[i];
  return obs;
}

double Walker::reward() const {
  const mjData* d = data();
  const double inf = std::numeric_limits<double>::infinity();
  const double standing =
      tolerance(d->xpos[3 * torso_body_ + 2], kWalkerStandHeight, inf, kWalkerStandHeight / 2);
  const double upright = (1.0 + d->xmat[9 * torso_body_ + kZZ]) / 2.0;
  const double stand = (3.0 * standing + upright) / 4.0;
  if (move_speed_ == 0.0) return stand;
  const double move =
      tolerance(d->sensordata[speed_adr_], move_speed_, inf, move_speed_ / 2, Sigmoid::linear, 0.5);
  return stand * (5.0 * move + 1.0) / 6.0;
}

}  // namespace maxinfo::deep
