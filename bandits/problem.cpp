#include "maxinfo/bandits/problem.hpp"

#include <algorithm>
#include <cmath>

#include "maxinfo/bandits/test_functions.hpp"
#include "maxinfo/core/csv.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"
#include "maxinfo/core/options.hpp"
#include "maxinfo/core/registry.hpp"
#include "maxinfo/core/rng.hpp"

namespace maxinfo::bandits {
namespace {

using core::format_double;

// The most independent arms (gaussian-arms, bernoulli-arms without problem.means).
constexpr std::int64_t kMaxIndependentArms = 1'000'000;
constexpr std::int64_t kMaxRkhsCenters = 10'000;

// The one list of the families: problem_table, ProblemSettings::kind and register_test_function
// (through problem_families) all read it. constexpr, so a test function registered from another
// file's static initialiser finds it in place.
constexpr ProblemFamily kFamilies[] = {
    {.name = "gp-sample",
     .description = "f drawn from the GP prior on the arm set (the theory's own setting)",
     .kind = ProblemKind::kernel},
    {.name = "rkhs",
     .description = "f = sum_j a_j k(., z_j) on random centres, scaled to problem.rkhs_norm",
     .kind = ProblemKind::kernel},
    {.name = "gaussian-arms",
     .description = "independent arms, Gaussian rewards N(mean, noise_sd^2)",
     .kind = ProblemKind::independent},
    {.name = "bernoulli-arms",
     .description = "independent arms, Bernoulli(mean) rewards",
     .kind = ProblemKind::independent},
};

// Every problem: the families, with the test functions (built-in and registered) between the
// kernel families and the independent arms.
std::vector<std::pair<std::string, std::string>> problem_table() {
  std::vector<std::pair<std::string, std::string>> table;
  for (const ProblemFamily& f : kFamilies)
    if (f.kind == ProblemKind::kernel) table.emplace_back(f.name, f.description);
  for (const std::string& name : test_function_names())
    table.emplace_back(name, test_function(name).description);
  for (const ProblemFamily& f : kFamilies)
    if (f.kind == ProblemKind::independent) table.emplace_back(f.name, f.description);
  return table;
}

bool is_test_function(const std::string& name) {
  return find_test_function(name) != nullptr;
}

// Arm coordinates from a CSV file: a header row, then one arm per row, every field a finite number.
Eigen::MatrixXd read_arm_file(const std::string& file) {
  if (file.empty()) usage_fail("config key 'arms.file' is empty but arms.type is 'file'");
  const core::CsvTable table = core::read_csv(file);
  if (table.rows.size() < 2) {
    usage_fail(file + ": an arm file needs at least 2 arms (rows), found " +
               std::to_string(table.rows.size()));
  }
  Eigen::MatrixXd X(table.rows.size(), table.header.size());
  for (std::size_t r = 0; r < table.rows.size(); ++r)
    for (std::size_t c = 0; c < table.header.size(); ++c)
      X(r, c) = core::parse_double_field(table, r, c, file);
  return X;
}

Eigen::MatrixXd grid_arms(int d, std::int64_t per_axis) {
  Eigen::Index K = 1;
  for (int j = 0; j < d; ++j) K *= per_axis;
  Eigen::MatrixXd X(K, d);
  for (Eigen::Index i = 0; i < K; ++i) {
    Eigen::Index rest = i;
    for (int j = 0; j < d; ++j) {
      X(i, j) = static_cast<double>(rest % per_axis) / static_cast<double>(per_axis - 1);
      rest /= per_axis;
    }
  }
  return X;
}

// A lower Cholesky factor of the PSD matrix K, with the smallest jitter 1e-10·10^k that works.
Eigen::MatrixXd jittered_cholesky(const Eigen::MatrixXd& K) {
  for (double jitter = 1e-10; jitter <= 1e-4 * 1.0001; jitter *= 10) {
    Eigen::LLT<Eigen::MatrixXd> llt(K + jitter * K.diagonal().mean() *
                                            Eigen::MatrixXd::Identity(K.rows(), K.cols()));
    if (llt.info() == Eigen::Success) return llt.matrixL();
  }
  fail("problem: the prior covariance of the arms is not positive definite even with jitter 1e-4");
}

}  // namespace

std::span<const ProblemFamily> problem_families() {
  return kFamilies;
}

ProblemKind ProblemSettings::kind() const {
  for (const ProblemFamily& f : kFamilies)
    if (f.name == name) return f.kind;
  return ProblemKind::kernel;  // a test function
}

RewardNoise ProblemSettings::noise() const {
  return name == "bernoulli-arms" ? RewardNoise::bernoulli : RewardNoise::gaussian;
}

YAML::Node problem_defaults() {
  return YAML::Load(R"(
problem:
  name: gp-sample     # gp-sample | rkhs | branin | hartmann3 | hartmann6 | ackley | gaussian-arms | bernoulli-arms
  dim: auto           # auto = 2 for gp-sample, rkhs and ackley, the function's own otherwise
  noise_sd: 0.1       # observation noise sigma_n (gaussian problems), >= 0
  kernel: rbf         # the generating kernel of gp-sample and rkhs: rbf | matern12 | matern32 | matern52
  lengthscale: !open 0.2   # a number, or a list of d numbers (ARD)
  outputscale: 1.0
  rkhs_norm: 1.0      # rkhs: the RKHS norm of f
  rkhs_centers: 20    # rkhs: number of kernel centres
  means: []           # gaussian-arms / bernoulli-arms: the arm means; [] = arms.count means ~ U[0,1]
arms:
  type: random        # random | grid | file | continuous (test functions; policies maximise over the box)
  count: 500          # random arms (and independent arms without means)
  per_axis: 20        # grid arms: points per axis (per_axis^d arms)
  file: ""            # file arms: CSV with a header row, one arm's coordinates per row
)");
}

std::vector<std::pair<std::string, std::string>> list_problems() {
  return problem_table();
}

ProblemSettings parse_problem(const core::Config& cfg) {
  ProblemSettings s;
  const core::OptionsReader problem(cfg.root()["problem"], "problem"),
      arms(cfg.root()["arms"], "arms");
  s.name = cfg.get<std::string>("problem.name");
  std::vector<std::string> names;
  for (const auto& [name, _] : problem_table()) names.push_back(name);
  if (std::find(names.begin(), names.end(), s.name) == names.end())
    usage_fail("config key 'problem.name': " +
               core::unknown_name_message("problem", s.name, names));
  s.noise_sd = problem.number(
      "noise_sd", [](double x) { return x >= 0; }, "a number >= 0");
  s.arms_type = cfg.get<std::string>("arms.type");
  const std::vector<std::string> arm_types = {"random", "grid", "file", "continuous"};
  if (std::find(arm_types.begin(), arm_types.end(), s.arms_type) == arm_types.end()) {
    usage_fail("config key 'arms.type': " +
               core::unknown_name_message("arms type", s.arms_type, arm_types));
  }
  s.arm_count = cfg.get<std::int64_t>("arms.count");
  s.grid_per_axis = cfg.get<std::int64_t>("arms.per_axis");
  s.arms_file = cfg.get<std::string>("arms.file");

  // Dimension: fixed by a test function, else problem.dim (auto = 2).
  const std::string dim_text = cfg.node("problem.dim").Scalar();
  int requested = 0;
  if (!problem.is("dim", "auto")) {
    const auto d = core::parse_int64(dim_text);
    if (core::is_non_decimal_integer(dim_text)) {
      problem.refuse("dim",
                     std::string("'auto' or an integer in [1, 50]") + core::kPlainDecimalNote);
    }
    if (!d || *d < 1 || *d > 50) problem.refuse("dim", "'auto' or an integer in [1, 50]");
    requested = static_cast<int>(*d);
  }
  if (is_test_function(s.name)) {
    const TestFunction tf = test_function(s.name);
    if (tf.dim != 0 && requested != 0 && requested != tf.dim) {
      problem.refuse("dim", "auto or " + std::to_string(tf.dim) + " (" + s.name + " is " +
                                std::to_string(tf.dim) + "-dimensional)");
    }
    s.dim = tf.dim != 0 ? tf.dim : (requested != 0 ? requested : 2);
  } else {
    s.dim = requested != 0 ? requested : 2;
  }

  if (s.kind() == ProblemKind::independent) {
    s.arm_means = cfg.get<std::vector<double>>("problem.means");
    if (s.arms_type != "random") {
      arms.refuse("type", "random (" + s.name +
                              " has independent arms without coordinates; give problem.means or "
                              "arms.count)");
    }
    for (std::size_t i = 0; i < s.arm_means.size(); ++i) {
      const double m = s.arm_means[i];
      // Rewards, their squares and T-step regret sums must stay finite and exact enough:
      // |mean| <= 1e12 keeps squared sums over any feasible horizon far below overflow.
      constexpr double kMaxMean = 1e12;
      const bool ok = std::isfinite(m) && std::abs(m) <= kMaxMean &&
                      (s.noise() == RewardNoise::gaussian || (m >= 0 && m <= 1));
      if (!ok) {
        usage_fail("config key 'problem.means[" + std::to_string(i) + "]': expected " +
                   (s.noise() == RewardNoise::bernoulli
                        ? "a mean in [0, 1] (Bernoulli means must lie in [0, 1])"
                        : "a Gaussian mean, finite with |mean| <= 1e12") +
                   ", got '" + format_double(m) + "'");
      }
    }
    const std::int64_t K = s.arm_means.empty() ? s.arm_count : std::int64_t(s.arm_means.size());
    // Checked before any arm exists: each policy keeps statistics per arm and scans them all
    // every step, so 10^8 arms took gigabytes before anything else could fail.
    if (s.arm_means.empty() && K > kMaxIndependentArms) {
      arms.refuse("count", "at most " + std::to_string(kMaxIndependentArms) + " arms (" + s.name +
                               ": every policy keeps and scans statistics for each arm)");
    }
    if (K < 2) {
      if (s.arm_means.empty()) arms.refuse("count", "at least 2 arms (a bandit needs K >= 2)");
      problem.refuse("means", "at least 2 means (a bandit needs K >= 2 arms)");
    }
    if (!s.arm_means.empty()) s.arm_count = K;
    return s;
  }
  if (!s.arm_means.empty() || cfg.get<std::vector<double>>("problem.means").size() > 0) {
    problem.refuse("means", "an empty list (only gaussian-arms and bernoulli-arms take means)");
  }

  // The generating kernel (gp-sample, rkhs).
  const gp::KernelType type = gp::parse_kernel_type(cfg.get<std::string>("problem.kernel"));
  const YAML::Node ls = cfg.node("problem.lengthscale");
  Eigen::VectorXd lengthscales(s.dim);
  if (ls.IsSequence()) {
    const auto v = cfg.get<std::vector<double>>("problem.lengthscale");
    if (static_cast<int>(v.size()) != s.dim) {
      problem.refuse("lengthscale", "one lengthscale per dimension (" + std::to_string(s.dim) +
                                        "), or one number");
    }
    for (int j = 0; j < s.dim; ++j) lengthscales[j] = v[j];
  } else {
    lengthscales.setConstant(cfg.get<double>("problem.lengthscale"));
  }
  for (int j = 0; j < s.dim; ++j) {
    if (!(lengthscales[j] > 0) || !std::isfinite(lengthscales[j]))
      problem.refuse("lengthscale", "a number > 0, or a list of them");
  }
  const double outputscale = problem.positive("outputscale");
  s.kernel = gp::Kernel(type, lengthscales, outputscale);
  s.rkhs_norm = problem.positive("rkhs_norm");
  // The centres' Gram matrix (c x c doubles) is built: 10000 centres are 800 MB.
  s.rkhs_centers = problem.integer("rkhs_centers", 1, kMaxRkhsCenters);

  if (s.arms_type == "random" && s.arm_count < 2)
    arms.refuse("count", "at least 2 arms (a bandit needs K >= 2)");
  if (s.arms_type == "random" && s.arm_count > 20000) {
    arms.refuse("count",
                "at most 20000 arms (the GP cache holds K x T values; use arms.type=continuous)");
  }
  if (s.arms_type == "grid") {
    s.grid_per_axis = arms.integer("per_axis", 2);
    const double K = std::pow(static_cast<double>(s.grid_per_axis), s.dim);
    if (K > 20000) {
      arms.refuse("per_axis", "at most 20000 arms in all (per_axis^d = " + format_double(K) +
                                  " in " + std::to_string(s.dim) + " dimensions)");
    }
  }
  if (s.arms_type == "file") {
    const Eigen::MatrixXd X = read_arm_file(s.arms_file);  // validated once here
    if (requested != 0 && X.cols() != s.dim) {
      usage_fail(s.arms_file + ": " + std::to_string(X.cols()) + " coordinate columns, but " +
                 "problem.dim is " + std::to_string(s.dim));
    }
    if (is_test_function(s.name) && X.cols() != s.dim) {
      usage_fail(s.arms_file + ": " + std::to_string(X.cols()) + " coordinate columns, but " +
                 s.name + " is " + std::to_string(s.dim) + "-dimensional");
    }
    s.dim = static_cast<int>(X.cols());
    if (s.dim != s.kernel.dim()) {
      s.kernel = gp::Kernel::isotropic(type, s.dim, lengthscales[0], outputscale);
    }
    if (is_test_function(s.name) && ((X.array() < 0).any() || (X.array() > 1).any())) {
      usage_fail(s.arms_file + ": " + s.name + " is defined on [0,1]^" + std::to_string(s.dim) +
                 " but some arm coordinates lie outside it");
    }
  }
  if (s.continuous() && !is_test_function(s.name)) {
    std::string functions;
    for (const std::string& name : test_function_names())
      functions += (functions.empty() ? "" : ", ") + name;
    arms.refuse("type", "a finite arm set for " + s.name +
                            " (the continuous mode needs a test function with a known maximum: " +
                            functions + ")");
  }
  return s;
}

double BanditInstance::observe(Eigen::Index arm, std::int64_t t) const {
  const double shock = shocks[static_cast<std::size_t>(t - 1)];
  const double v = values[arm];
  return noise == RewardNoise::bernoulli ? (shock < v ? 1.0 : 0.0) : v + noise_sd * shock;
}

double BanditInstance::observe_value(double value, std::int64_t t) const {
  return value + noise_sd * shocks[static_cast<std::size_t>(t - 1)];
}

double BanditInstance::value_at(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  return test_function(function).value(x);
}

BanditInstance draw_instance(const ProblemSettings& s, std::uint64_t master_seed,
                             std::int64_t replicate, std::int64_t horizon) {
  using core::StreamPurpose;
  const auto rep = static_cast<std::uint64_t>(replicate);
  core::Rng problem_rng =
      core::make_rng(master_seed, {core::stream_id(StreamPurpose::problem), rep});
  core::Rng noise_rng = core::make_rng(master_seed, {core::stream_id(StreamPurpose::noise), rep});
  BanditInstance inst;
  inst.kind = s.kind();
  inst.noise = s.noise();
  inst.noise_sd = s.noise_sd;
  inst.dim = s.dim;
  inst.shocks.resize(static_cast<std::size_t>(horizon));
  for (double& z : inst.shocks)
    z = inst.noise == RewardNoise::bernoulli ? core::uniform01(noise_rng)
                                             : core::standard_normal(noise_rng);

  if (inst.kind == ProblemKind::independent) {
    const Eigen::Index K = s.arm_count;
    inst.arms.resize(K, 0);
    inst.values.resize(K);
    for (Eigen::Index i = 0; i < K; ++i)
      inst.values[i] = s.arm_means.empty() ? core::uniform01(problem_rng) : s.arm_means[i];
  } else if (s.continuous()) {
    const TestFunction tf = test_function(s.name);
    inst.function = s.name;
    inst.best_value = tf.max_value;
    return inst;
  } else {
    if (s.arms_type == "random") {
      inst.arms.resize(s.arm_count, s.dim);
      for (Eigen::Index i = 0; i < inst.arms.rows(); ++i)
        for (int j = 0; j < s.dim; ++j) inst.arms(i, j) = core::uniform01(problem_rng);
    } else if (s.arms_type == "grid") {
      inst.arms = grid_arms(s.dim, s.grid_per_axis);
    } else {
      inst.arms = read_arm_file(s.arms_file);
    }
    const Eigen::Index K = inst.arms.rows();
    if (s.name == "gp-sample") {
      const Eigen::MatrixXd L = jittered_cholesky(s.kernel.matrix(inst.arms));
      Eigen::VectorXd z(K);
      for (Eigen::Index i = 0; i < K; ++i) z[i] = core::standard_normal(problem_rng);
      inst.values = L.triangularView<Eigen::Lower>() * z;
    } else if (s.name == "rkhs") {
      Eigen::MatrixXd Z(s.rkhs_centers, s.dim);
      for (Eigen::Index i = 0; i < Z.rows(); ++i)
        for (int j = 0; j < s.dim; ++j) Z(i, j) = core::uniform01(problem_rng);
      Eigen::VectorXd a(Z.rows());
      for (Eigen::Index i = 0; i < a.size(); ++i) a[i] = core::standard_normal(problem_rng);
      const double norm = std::sqrt(a.dot(s.kernel.matrix(Z) * a));  // ‖f‖_k² = aᵀ K_ZZ a
      a *= s.rkhs_norm / norm;
      inst.values = s.kernel.matrix(inst.arms, Z) * a;
    } else {
      const TestFunction tf = test_function(s.name);
      inst.values.resize(K);
      for (Eigen::Index i = 0; i < K; ++i) inst.values[i] = tf.value(inst.arms.row(i).transpose());
    }
  }
  inst.best_value = inst.values.maxCoeff(&inst.best_arm);
  return inst;
}

}  // namespace maxinfo::bandits
