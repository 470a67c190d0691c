#include "maxinfo/deep/envs/humanoid.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <utility>

#include "maxinfo/core/error.hpp"
#include "maxinfo/deep/envs/rewards.hpp"

namespace maxinfo::deep {
namespace {

// dm_control's humanoid constants (dm_control/suite/humanoid.py).
constexpr double kControlTimestep = 0.025;  // seconds per control step
constexpr int kStepLimit = 1000;            // 25 s of control steps
constexpr double kStandHeight = 1.4;        // head height from which standing is 1
constexpr double kWalkSpeed = 1.0;          // horizontal speeds from which move is 1
constexpr double kRunSpeed = 10.0;
constexpr int kMaxResetDraws = 100000;  // initial poses tried before giving up (dm_control: ∞)

// Row-major 3x3 xmat entries of the z-axis row: zx, zy, zz (dm_control's naming).
constexpr int kZX = 6;
constexpr int kZY = 7;
constexpr int kZZ = 8;

const char* const kLimbs[] = {"left_hand", "left_foot", "right_hand", "right_foot"};

// Physics steps per control step: the control timestep over the model's timestep.
double sub_step_ratio(const mjModel* m) {
  return kControlTimestep / m->opt.timestep;
}

// dm_control's compute_n_steps condition: the model's timestep divides the control timestep (the
// ratio is at least 1 and within 1e-8 of a whole number).
bool divides_control_step(const mjModel* m) {
  const double ratio = sub_step_ratio(m);
  return ratio >= 1.0 && std::abs(ratio - std::round(ratio)) <= 1e-8;
}

// The physics steps per control step (1 for a null model or one whose timestep does not divide
// the control step: the constructor refuses those after the base checked the names).
int humanoid_sub_steps(const mjModel* m) {
  if (m == nullptr || !divides_control_step(m)) return 1;
  return static_cast<int>(std::round(sub_step_ratio(m)));
}

// The names every humanoid task reads.
ModelRequirements humanoid_needs() {
  return {.bodies = {"torso", "head", "left_hand", "left_foot", "right_hand", "right_foot"},
          .sensors = {"torso_subtreelinvel"}};
}

// dm_control's quadratic small-control term tolerance(u, margin 1, value 0): 1 - u^2 on |u| < 1.
double small_control_term(double u) {
  return tolerance(u, 0.0, 0.0, 1.0, Sigmoid::quadratic, 0.0);
}

}  // namespace

Humanoid::Humanoid(ModelPtr model, std::string model_file, std::string name, double move_speed)
    : MujocoEnvironment(std::move(name), model, model_file, humanoid_needs(), 67,
                        humanoid_sub_steps(model.get()), kStepLimit),
      move_speed_(move_speed) {
  const mjModel* m = this->model();
  if (!divides_control_step(m)) {
    std::ostringstream dt;
    dt << m->opt.timestep;
    usage_fail("env.model '" + this->model_file() + "' cannot serve task " + this->name() +
               ": its timestep " + dt.str() + " s does not divide the control timestep of 0.025 s");
  }
  // obs = (qpos[7:], ..., qvel) has 67 entries only for a free root and 21 one-DoF joints
  if (m->nq != 28 || m->nv != 27 || m->njnt < 1 || m->jnt_type[0] != mjJNT_FREE) {
    usage_fail("env.model '" + this->model_file() + "' cannot serve task " + this->name() +
               ": it has nq = " + std::to_string(m->nq) + ", nv = " + std::to_string(m->nv) +
               " (needs 28 and 27, a free joint first)");
  }
  const int sensor = object_id(m, mjOBJ_SENSOR, "torso_subtreelinvel");
  if (m->sensor_dim[sensor] != 3) {
    usage_fail("env.model '" + this->model_file() + "' cannot serve task " + this->name() +
               ": its sensor 'torso_subtreelinvel' is " + std::to_string(m->sensor_dim[sensor]) +
               "-dimensional (needs 3)");
  }
  com_velocity_adr_ = m->sensor_adr[sensor];
  torso_body_ = object_id(m, mjOBJ_BODY, "torso");
  head_body_ = object_id(m, mjOBJ_BODY, "head");
  for (const char* limb : kLimbs) limb_bodies_.push_back(object_id(m, mjOBJ_BODY, limb));
}

double Humanoid::head_height() const {
  return data()->xpos[3 * head_body_ + 2];
}

double Humanoid::torso_upright() const {
  return data()->xmat[9 * torso_body_ + kZZ];
}

Eigen::Vector3d Humanoid::center_of_mass_velocity() const {
  const double* v = data()->sensordata + com_velocity_adr_;
  return {v[0], v[1], v[2]};
}

Eigen::VectorXd Humanoid::extremities() const {
  const mjData* d = data();
  const double* frame = d->xmat + 9 * torso_body_;  // row-major: frame[3 i + j]
  const double* torso = d->xpos + 3 * torso_body_;
  Eigen::VectorXd out(12);
  for (std::size_t l = 0; l < limb_bodies_.size(); ++l) {
    const double* limb = d->xpos + 3 * limb_bodies_[l];
    // dm_control's torso_to_limb.dot(torso_frame): the row vector times the matrix
    for (int j = 0; j < 3; ++j) {
      double sum = 0.0;
      for (int i = 0; i < 3; ++i) sum += (limb[i] - torso[i]) * frame[3 * i + j];
      out[static_cast<Eigen::Index>(3 * l + j)] = sum;
    }
  }
  return out;
}

void Humanoid::initialize_episode(core::Rng& rng) {
  const mjModel* m = model();
  mjData* d = mutable_data();
  // dm_control draws the pose again until the forward pass finds no contact
  for (int draw = 0; draw < kMaxResetDraws; ++draw) {
    randomize_limited_and_rotational_joints(rng);
    mj_forward(m, d);
    if (d->ncon == 0) return;
  }
  fail(name() + ": no contact-free initial pose in " + std::to_string(kMaxResetDraws) + " draws");
}

Eigen::VectorXd Humanoid::observation() const {
  const mjModel* m = model();
  const mjData* d = data();
  Eigen::VectorXd obs(67);
  Eigen::Index k = 0;
  for (int i = 7; i < m->nq; ++i) obs[k++] = d->qpos[i];
  obs[k++] = head_height();
  const Eigen::VectorXd limbs = extremities();
  for (Eigen::Index i = 0; i < limbs.size(); ++i) obs[k++] = limbs[i];
  for (int i : {kZX, kZY, kZZ}) obs[k++] = d->xmat[9 * torso_body_ + i];
  const Eigen::Vector3d com = center_of_mass_velocity();
  for (int i = 0; i < 3; ++i) obs[k++] = com[i];
  for (int i = 0; i < m->nv; ++i) obs[k++] = d->qvel[i];
  return obs;
}

double Humanoid::reward() const {
  const mjModel* m = model();
  const mjData* d = data();
  const double inf = std::numeric_limits<double>::infinity();
  const double standing = tolerance(head_height(), kStandHeight, inf, kStandHeight / 4);
  const double upright = tolerance(torso_upright(), 0.9, inf, 1.9, Sigmoid::linear, 0.0);
  const double stand_reward = standing * upright;
  double control = 0.0;
  for (int i = 0; i < m->nu; ++i) control += small_control_term(d->ctrl[i]);
  const double small_control = (4.0 + control / m->nu) / 5.0;
  const Eigen::Vector3d com = center_of_mass_velocity();
  if (move_speed_ == 0.0) {
    const double dont_move =
        (tolerance(com[0], 0.0, 0.0, 2.0) + tolerance(com[1], 0.0, 0.0, 2.0)) / 2.0;
    return small_control * stand_reward * dont_move;
  }
  const double speed = std::sqrt(com[0] * com[0] + com[1] * com[1]);
  const double move = tolerance(speed, move_speed_, inf, move_speed_, Sigmoid::linear, 0.0);
  const double move_term = (5.0 * move + 1.0) / 6.0;
  return small_control * stand_reward * move_term;
}

namespace {

// The registry entry of the humanoid task called name with target speed move_speed.
EnvironmentEntry humanoid_entry(const std::string& name, double move_speed,
                                const std::string& reward) {
  return {.info = {.name = name,
                   .source = "dm_control humanoid " + name.substr(name.find('-') + 1),
                   .reward = reward,
                   .asset = "humanoid.xml",
                   .default_action_repeat = 2},
          .make = [name, move_speed](ModelPtr m, std::string f) -> std::unique_ptr<Environment> {
            return std::make_unique<Humanoid>(std::move(m), std::move(f), name, move_speed);
          }};
}

}  // namespace

std::vector<EnvironmentEntry> humanoid_entries() {
  return {
      humanoid_entry("humanoid-stand", 0.0,
                     "small_control · standing(head ≥ 1.4) · upright · dont_move(com v_xy)"),
      humanoid_entry("humanoid-walk", kWalkSpeed,
                     "small_control · standing(head ≥ 1.4) · upright · (5 move(‖v_xy‖ ≥ 1) + 1)/6"),
      humanoid_entry(
          "humanoid-run", kRunSpeed,
          "small_control · standing(head ≥ 1.4) · upright · (5 move(‖v_xy‖ ≥ 10) + 1)/6"),
  };
}

}  // namespace maxinfo::deep
