// Bandit problems: what the learner does not know (the arm values) and how it is observed.
// A BanditInstance is one draw of a problem for one replicate, read-only while policies run on it.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "maxinfo/core/config.hpp"
#include "maxinfo/core/option_schema.hpp"
#include "maxinfo/gp/kernel.hpp"

namespace maxinfo::bandits {

/// Kernel problems have arms in [0,1]^d and a smooth f; independent problems have unrelated arms.
enum class ProblemKind { kernel, independent };
/// How an arm's observation is drawn around its value.
enum class RewardNoise { gaussian, bernoulli };

/// A problem's settings, validated: the config's `problem` and `arms` sections.
struct ProblemSettings {
  std::string name;  // gp-sample | rkhs | branin | hartmann3 | hartmann6 | ackley |
                     // gaussian-arms | bernoulli-arms
  /// The arms' dimension d (for test functions, the function's own).
  int dim = 2;
  /// The observation noise σ_n of gaussian problems (>= 0).
  double noise_sd = 0.1;
  gp::Kernel kernel = gp::Kernel::isotropic(gp::KernelType::rbf, 2, 0.2, 1.0);  // gp-sample, rkhs
  /// rkhs: the RKHS norm of f.
  double rkhs_norm = 1.0;
  /// rkhs: the number of kernel centres.
  std::int64_t rkhs_centers = 20;
  std::vector<double> arm_means;  // independent arms: given means ([] = drawn uniformly in [0,1])
  std::string arms_type = "random";  // random | grid | file | continuous
  std::int64_t arm_count = 500;      // random arms; independent arms when no means are given
  std::int64_t grid_per_axis = 20;   // grid arms
  std::string arms_file;             // file arms: a CSV of coordinates, one arm per row

  /// independent for gaussian-arms and bernoulli-arms, kernel otherwise.
  ProblemKind kind() const;
  /// bernoulli for bernoulli-arms, gaussian otherwise.
  RewardNoise noise() const;
  /// Whether the arms are the whole unit cube (arms.type = continuous).
  bool continuous() const { return arms_type == "continuous"; }
};

/// A built-in problem family (every other problem is a test function): its `problem.name`, its
/// kind and one line for `maxinfo list problems`.
struct ProblemFamily {
  std::string_view name, description;
  ProblemKind kind = ProblemKind::kernel;
};
/// The families gp-sample, rkhs, gaussian-arms and bernoulli-arms (names no test function takes).
std::span<const ProblemFamily> problem_families();

/// The config keys of `problem` and `arms`, dotted from the config's root ("problem.noise_sd"),
/// each declared once: parse_problem reads them through the same declaration.
std::vector<core::OptionDoc> problem_keys();
/// The config keys of `problem` and `arms` with their defaults (part of `maxinfo bandit`'s config).
YAML::Node problem_defaults();
/// Reads and validates the `problem` and `arms` sections; errors name the key, value and range.
ProblemSettings parse_problem(const core::Config& cfg);

/// A lengthscale key as written: one number for every axis, or a list of d numbers (ARD).
struct LengthscaleOption {
  std::vector<double> values{0.2};
  bool list = false;
};
/// Reads r's key: a number > 0, or a list of them; a list entry that is no number is refused
/// as KEY[i].
LengthscaleOption read_lengthscale(const core::OptionsReader& r, const std::string& key);
/// The d lengthscales of l; a list of another length is refused as "expected one lengthscale
/// per dimension (WHY), or one number".
Eigen::VectorXd lengthscales_of(const LengthscaleOption& l, int d, const core::OptionsReader& r,
                                const std::string& key, const std::string& why);
/// Every problem name, with a one-line description, for `maxinfo list problems`.
std::vector<std::pair<std::string, std::string>> list_problems();

/// One draw of a problem: arm values, the best arm, and the replicate's common noise sequence.
struct BanditInstance {
  /// Kernel (correlated arms) or independent.
  ProblemKind kind = ProblemKind::kernel;
  /// How an observation is drawn around the arm's value.
  RewardNoise noise = RewardNoise::gaussian;
  /// σ_n of gaussian observations.
  double noise_sd = 0.1;
  Eigen::MatrixXd arms;  // K × d arm coordinates (K × 0 for independent arms; empty if continuous)
  Eigen::VectorXd values;  // f at each arm (the expected reward)
  /// f*, the largest value (the regret's reference; the function's maximum if continuous).
  double best_value = 0.0;
  Eigen::Index best_arm = -1;  // -1 in continuous mode
  std::string function;        // continuous mode: the test-function name
  /// The arms' dimension d.
  int dim = 0;
  // Common random numbers: step t (1-based) uses shocks[t − 1] whichever arm is played, so every
  // policy of a replicate sees the same noise sequence: y = f + σ·z (gaussian) or [u < p]
  // (bernoulli).
  std::vector<double> shocks;

  /// The number of arms K (0 in continuous mode).
  Eigen::Index num_arms() const { return values.size(); }
  /// The observation of an arm at step t (1-based, t ≤ horizon).
  double observe(Eigen::Index arm, std::int64_t t) const;
  /// The observation of a value f(x) at step t (continuous mode).
  double observe_value(double value, std::int64_t t) const;
  /// f(x) at a point of the unit cube (continuous mode only).
  double value_at(const Eigen::Ref<const Eigen::VectorXd>& x) const;
};

/// Draws replicate r's instance from its own problem and noise streams under the master seed, so
/// that every policy, thread count and rerun of a subset sees the same draw.
BanditInstance draw_instance(const ProblemSettings& settings, std::uint64_t master_seed,
                             std::int64_t replicate, std::int64_t horizon);

}  // namespace maxinfo::bandits
