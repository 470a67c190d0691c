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

namespace {

// What the `problem` and `arms` keys say, each value checked on its own; parse_problem then
// checks them against each other (the dimension a test function fixes, the means only
// independent arms take, the arm counts each arm type allows).
struct ProblemOptions {
  ProblemSettings s;
  int dim = 0;  // problem.dim; 0 = auto
  gp::KernelType kernel = gp::KernelType::rbf;
  LengthscaleOption lengthscale;
  double outputscale = 1.0;
};

// A plain decimal integer; its range is worded by the cross-checks (arms.count: "at least 2
// arms", "at most 20000 arms (...)"), which depend on the problem and the arm type.
std::int64_t plain_integer(const core::OptionsReader& r, const std::string& key) {
  const YAML::Node v = r.node(key);
  const bool scalar = v.IsDefined() && v.IsScalar();
  if (scalar && core::is_non_decimal_integer(v.Scalar()))
    r.refuse(key, std::string("an integer") + core::kPlainDecimalNote);
  const auto x = scalar ? core::parse_int64(v.Scalar()) : std::nullopt;
  if (!x) r.refuse(key, "an integer");
  return *x;
}

// A list of numbers; an entry that is no number is refused as KEY[i].
std::vector<double> numbers(const core::OptionsReader& r, const std::string& key) {
  const YAML::Node v = r.node(key);
  if (!v.IsDefined() || !v.IsSequence()) r.refuse(key, "a list of numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const YAML::Node e = v[i];
    const auto x = e.IsScalar() ? core::parse_double(e.Scalar()) : std::nullopt;
    if (!x) {
      usage_fail("config key '" + r.dotted(key) + "[" + std::to_string(i) +
                 "]': expected a number, got " + core::describe_yaml(e));
    }
    out.push_back(*x);
  }
  return out;
}

// One of a fixed set of words (problem.name, arms.type), refused in the registries' wording.
std::string one_of(const core::OptionsReader& r, const std::string& key, const std::string& what,
                   const std::vector<std::string>& names) {
  const std::string name = r.text(key);
  if (std::find(names.begin(), names.end(), name) == names.end())
    usage_fail("config key '" + r.dotted(key) +
               "': " + core::unknown_name_message(what, name, names));
  return name;
}

std::vector<std::string> problem_names() {
  std::vector<std::string> names;
  for (const auto& [name, _] : problem_table()) names.push_back(name);
  return names;
}

// "gp-sample, rkhs, ..., gaussian-arms or bernoulli-arms".
std::string problem_names_text() {
  const std::vector<std::string> names = problem_names();
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i)
    text += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return text;
}

// problem.dim: auto (0) or an integer in [1, 50].
int read_dim(const core::OptionsReader& r, const std::string& key) {
  if (r.is(key, "auto")) return 0;
  const std::string text = r.node(key).IsScalar() ? r.node(key).Scalar() : std::string();
  if (core::is_non_decimal_integer(text))
    r.refuse(key, std::string("'auto' or an integer in [1, 50]") + core::kPlainDecimalNote);
  const auto d = core::parse_int64(text);
  if (!d || *d < 1 || *d > 50) r.refuse(key, "'auto' or an integer in [1, 50]");
  return static_cast<int>(*d);
}

const core::OptionSchema<ProblemOptions>& problem_options() {
  static const core::OptionSchema<ProblemOptions> schema = [] {
    using O = ProblemOptions;
    using R = core::OptionsReader;
    using K = std::string;
    core::OptionSchema<O> s;
    s.option(
         {.key = "problem.name",
          .accepts = problem_names_text(),
          .default_yaml = "gp-sample",
          .doc = "the problem: what f is and how it is observed (see Problems)"},
         [](const R& r, const K& k, O& o) { o.s.name = one_of(r, k, "problem", problem_names()); })
        .option({.key = "problem.dim",
                 .accepts = "auto, or an integer in [1, 50]",
                 .default_yaml = "auto",
                 .doc = "auto = 2 for gp-sample, rkhs and ackley, the function's own dimension "
                        "otherwise"},
                [](const R& r, const K& k, O& o) { o.dim = read_dim(r, k); })
        .option({.key = "problem.noise_sd",
                 .accepts = "a number >= 0",
                 .default_yaml = "0.1",
                 .doc = "σ_n of the Gaussian observation noise"},
                [](const R& r, const K& k, O& o) {
                  o.s.noise_sd = r.number(
                      k, [](double x) { return x >= 0; }, "a number >= 0");
                })
        .option({.key = "problem.kernel",
                 .accepts = "rbf, matern12, matern32 or matern52",
                 .default_yaml = "rbf",
                 .doc = "the generating kernel of gp-sample and rkhs"},
                [](const R& r, const K& k, O& o) {
                  try {
                    o.kernel = gp::parse_kernel_type(r.text(k));
                  } catch (const UsageError& e) {
                    usage_fail("config key '" + r.dotted(k) + "': " + e.what());
                  }
                })
        .option({.key = "problem.lengthscale",
                 .accepts = "a number > 0, or a list of d of them",
                 .default_yaml = "!open 0.2",
                 .doc = "of the generating kernel: one for every axis, or one per axis (ARD)"},
                [](const R& r, const K& k, O& o) { o.lengthscale = read_lengthscale(r, k); })
        .option({.key = "problem.outputscale",
                 .accepts = "a number > 0",
                 .default_yaml = "1.0",
                 .doc = "s² of the generating kernel"},
                [](const R& r, const K& k, O& o) { o.outputscale = r.positive(k); })
        .option({.key = "problem.rkhs_norm",
                 .accepts = "a number > 0",
                 .default_yaml = "1.0",
                 .doc = "rkhs: ‖f‖_k"},
                [](const R& r, const K& k, O& o) { o.s.rkhs_norm = r.positive(k); })
        .option({.key = "problem.rkhs_centers",
                 .accepts = core::integer_range_text(1, kMaxRkhsCenters),
                 .default_yaml = "20",
                 .doc = "rkhs: the number of centres z_j (their c × c Gram matrix is built)"},
                [](const R& r, const K& k, O& o) {
                  o.s.rkhs_centers = r.integer(k, 1, kMaxRkhsCenters);
                })
        .option({.key = "problem.means",
                 .accepts = "a list of numbers (in [0, 1] for bernoulli-arms)",
                 .default_yaml = "[]",
                 .doc = "independent arms: the means; [] = `arms.count` means drawn from U[0,1] "
                        "per replicate"},
                [](const R& r, const K& k, O& o) { o.s.arm_means = numbers(r, k); })
        .option(
            {.key = "arms.type",
             .accepts = "random, grid, file or continuous",
             .default_yaml = "random",
             .doc = "random points in [0,1]^d, a grid, a file, or continuous: the whole box "
                    "(test functions; policies maximise over it); see Problems"},
            [](const R& r, const K& k, O& o) {
              o.s.arms_type = one_of(r, k, "arms type", {"random", "grid", "file", "continuous"});
            })
        .option({.key = "arms.count",
                 .accepts = "an integer >= 2: at most 20000 random arms, 1000000 independent arms",
                 .default_yaml = "500",
                 .doc = "K for random arms, and for independent arms without means (refused "
                        "before any arm is built)"},
                [](const R& r, const K& k, O& o) { o.s.arm_count = plain_integer(r, k); })
        .option({.key = "arms.per_axis",
                 .accepts = "an integer >= 2 (per_axis^d <= 20000 arms)",
                 .default_yaml = "20",
                 .doc = "grid arms: points per axis"},
                [](const R& r, const K& k, O& o) { o.s.grid_per_axis = plain_integer(r, k); })
        .option({.key = "arms.file",
                 .accepts = "a file path, or empty",
                 .default_yaml = "\"\"",
                 .doc = "file arms: a CSV with a header row, one arm's coordinates per row"},
                [](const R& r, const K& k, O& o) { o.s.arms_file = r.text(k); });
    return s;
  }();
  return schema;
}

}  // namespace
LengthscaleOption read_lengthscale(const core::OptionsReader& r, const std::string& key) {
  LengthscaleOption l;
  l.list = r.node(key).IsSequence();
  if (l.list) {
    l.values = numbers(r, key);
  } else {
    const YAML::Node v = r.node(key);
    const auto x = v.IsScalar() ? core::parse_double(v.Scalar()) : std::nullopt;
    l.values = {x ? *x : std::nan("")};
  }
  for (double x : l.values)
    if (!(x > 0) || !std::isfinite(x)) r.refuse(key, "a number > 0, or a list of them");
  return l;
}

Eigen::VectorXd lengthscales_of(const LengthscaleOption& l, int d, const core::OptionsReader& r,
                                const std::string& key, const std::string& why) {
  if (!l.list) return Eigen::VectorXd::Constant(d, l.values.front());
  if (static_cast<int>(l.values.size()) != d)
    r.refuse(key, "one lengthscale per dimension (" + why + "), or one number");
  return Eigen::Map<const Eigen::VectorXd>(l.values.data(), d);
}

std::vector<core::OptionDoc> problem_keys() {
  return problem_options().docs();
}

YAML::Node problem_defaults() {
  return core::defaults_of(problem_keys(), core::NestedStyle::block);
}

std::vector<std::pair<std::string, std::string>> list_problems() {
  return problem_table();
}

namespace {

// The dimension: fixed by a test function, else problem.dim (auto = 2).
int resolve_dim(const ProblemOptions& o, const core::OptionsReader& problem) {
  const std::string& name = o.s.name;
  if (!is_test_function(name)) return o.dim != 0 ? o.dim : 2;
  const TestFunction tf = test_function(name);
  if (tf.dim != 0 && o.dim != 0 && o.dim != tf.dim) {
    problem.refuse("dim", "auto or " + std::to_string(tf.dim) + " (" + name + " is " +
                              std::to_string(tf.dim) + "-dimensional)");
  }
  return tf.dim != 0 ? tf.dim : (o.dim != 0 ? o.dim : 2);
}

// Independent arms: their means (or count) and the arm type they allow.
void check_independent(ProblemSettings& s, const core::OptionsReader& problem,
                       const core::OptionsReader& arms) {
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
}

// Kernel problems' arms: their count, grid or file against the dimension, and the box.
void check_kernel_arms(ProblemSettings& s, const ProblemOptions& o, const Eigen::VectorXd& ls,
                       const core::OptionsReader& arms) {
  if (s.arms_type == "random" && s.arm_count < 2)
    arms.refuse("count", "at least 2 arms (a bandit needs K >= 2)");
  if (s.arms_type == "random" && s.arm_count > 20000) {
    arms.refuse("count",
                "at most 20000 arms (the GP cache holds K x T values; use arms.type=continuous)");
  }
  if (s.arms_type == "grid") {
    if (s.grid_per_axis < 2) arms.refuse("per_axis", "an integer >= 2");
    const double K = std::pow(static_cast<double>(s.grid_per_axis), s.dim);
    if (K > 20000) {
      arms.refuse("per_axis", "at most 20000 arms in all (per_axis^d = " + format_double(K) +
                                  " in " + std::to_string(s.dim) + " dimensions)");
    }
  }
  if (s.arms_type == "file") {
    const Eigen::MatrixXd X = read_arm_file(s.arms_file);  // validated once here
    if (o.dim != 0 && X.cols() != s.dim) {
      usage_fail(s.arms_file + ": " + std::to_string(X.cols()) + " coordinate columns, but " +
                 "problem.dim is " + std::to_string(s.dim));
    }
    if (is_test_function(s.name) && X.cols() != s.dim) {
      usage_fail(s.arms_file + ": " + std::to_string(X.cols()) + " coordinate columns, but " +
                 s.name + " is " + std::to_string(s.dim) + "-dimensional");
    }
    s.dim = static_cast<int>(X.cols());
    if (s.dim != s.kernel.dim())
      s.kernel = gp::Kernel::isotropic(o.kernel, s.dim, ls[0], o.outputscale);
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
}

}  // namespace

ProblemSettings parse_problem(const core::Config& cfg) {
  const ProblemOptions o = problem_options().parse(cfg.root(), "");
  const core::OptionsReader problem(cfg.root()["problem"], "problem"),
      arms(cfg.root()["arms"], "arms");
  ProblemSettings s = o.s;
  s.dim = resolve_dim(o, problem);
  if (s.kind() == ProblemKind::independent) {
    check_independent(s, problem, arms);
    return s;
  }
  if (!s.arm_means.empty())
    problem.refuse("means", "an empty list (only gaussian-arms and bernoulli-arms take means)");
  const Eigen::VectorXd ls =
      lengthscales_of(o.lengthscale, s.dim, problem, "lengthscale", std::to_string(s.dim));
  s.kernel = gp::Kernel(o.kernel, ls, o.outputscale);
  check_kernel_arms(s, o, ls, arms);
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
