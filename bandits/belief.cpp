#include "maxinfo/bandits/belief.hpp"

#include <cmath>
#include <limits>
#include <optional>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/information_gain.hpp"
#include "maxinfo/core/numeric_text.hpp"
#include "maxinfo/core/options.hpp"
#include "maxinfo/core/ziggurat.hpp"
#include "maxinfo/gp/likelihood.hpp"

namespace maxinfo::bandits {

namespace {

// What the `model` keys say, each value checked on its own; parse_model resolves the `problem`
// keywords against the problem.
struct ModelOptions {
  ModelSettings m;
  std::optional<gp::KernelType> kernel;  // nullopt: problem
  LengthscaleOption lengthscale;
  double outputscale = 1.0;
  std::optional<double> noise_sd;  // nullopt: problem
  double prior_mean = 0.0;
};

const core::OptionSchema<ModelOptions>& model_options() {
  static const core::OptionSchema<ModelOptions> schema = [] {
    using O = ModelOptions;
    using R = core::OptionsReader;
    using K = std::string;
    const std::string kernels = "problem, rbf, matern12, matern32 or matern52";
    core::OptionSchema<O> s;
    s.option({.key = "model.kernel",
              .accepts = kernels,
              .default_yaml = "problem",
              .doc = "problem = the generating kernel of gp-sample/rkhs (the theory's setting), "
                     "or rbf with `model.lengthscale` for the test functions; or a kernel of "
                     "its own"},
             [](const R& r, const K& k, O& o) {
               o.kernel.reset();
               if (r.is(k, "problem")) return;
               try {
                 o.kernel = gp::parse_kernel_type(r.text(k));
               } catch (const UsageError& e) {
                 usage_fail("config key '" + r.dotted(k) + "': " + e.what());
               }
             })
        .option({.key = "model.lengthscale",
                 .accepts = "a number > 0, or a list of d of them",
                 .default_yaml = "!open 0.2",
                 .doc = "the model's lengthscale (one, or one per axis) unless `model.kernel` is "
                        "problem on gp-sample/rkhs"},
                [](const R& r, const K& k, O& o) { o.lengthscale = read_lengthscale(r, k); })
        .option({.key = "model.outputscale",
                 .accepts = "a number > 0",
                 .default_yaml = "1.0",
                 .doc = "the model's s², likewise"},
                [](const R& r, const K& k, O& o) { o.outputscale = r.positive(k); })
        .option({.key = "model.noise_sd",
                 .accepts = "problem, or a number > 0",
                 .default_yaml = "problem",
                 .doc = "problem = `problem.noise_sd` (0.5 for bernoulli-arms; an error if the "
                        "problem is noise-free)"},
                [](const R& r, const K& k, O& o) {
                  o.noise_sd.reset();
                  if (r.is(k, "problem")) return;
                  o.noise_sd = r.number(
                      k, [](double x) { return x > 0; }, "'problem' or a number > 0");
                })
        .number("model.prior_mean", &O::prior_mean, "0.0", "the GP's constant prior mean",
                "a number", {});
    s.option({.key = "model.refit_every",
              .accepts = "a non-negative integer",
              .default_yaml = "0",
              .doc = "refit the hyperparameters by marginal likelihood every k observations; 0 "
                     "= never"},
             [](const R& r, const K& k, O& o) { o.m.refit_every = r.integer(k, 0); })
        .option({.key = "model.refit_restarts",
                 .accepts = core::integer_range_text(0, 1000),
                 .default_yaml = "2",
                 .doc = "random L-BFGS starts per refit, besides the current hyperparameters"},
                [](const R& r, const K& k, O& o) {
                  o.m.refit_restarts = static_cast<int>(r.integer(k, 0, 1000));
                })
        .option({.key = "model.representation",
                 .accepts = "auto, arms or data",
                 .default_yaml = "auto",
                 .doc = "arms: the K × K posterior, O(K²) per step; data: O(nK + n²) per step; "
                        "auto picks the cheaper (see The model)"},
                [](const R& r, const K& k, O& o) {
                  o.m.representation = r.text(k);
                  if (o.m.representation != "auto" && o.m.representation != "arms" &&
                      o.m.representation != "data")
                    r.refuse(k, "auto, arms or data");
                })
        .option({.key = "model.arm_prior_mean",
                 .accepts = "a number",
                 .default_yaml = "0.5",
                 .doc = "independent Gaussian arms: the prior mean m0"},
                [](const R& r, const K& k, O& o) { o.m.arm_prior_mean = r.number(k); })
        .option({.key = "model.arm_prior_count",
                 .accepts = "a number > 0",
                 .default_yaml = "1.0",
                 .doc = "independent Gaussian arms: the pseudo-count κ, prior N(m0, σ²/κ)"},
                [](const R& r, const K& k, O& o) { o.m.arm_prior_count = r.positive(k); });
    return s;
  }();
  return schema;
}

}  // namespace

std::vector<core::OptionDoc> model_keys() {
  return model_options().docs();
}

YAML::Node model_defaults() {
  return core::defaults_of(model_keys(), core::NestedStyle::block);
}

ModelSettings parse_model(const core::Config& cfg, const ProblemSettings& problem) {
  const ModelOptions o = model_options().parse(cfg.root(), "");
  ModelSettings m = o.m;
  const core::OptionsReader r(cfg.root()["model"], "model");
  double noise_sd = problem.noise_sd;
  if (o.noise_sd) {
    noise_sd = *o.noise_sd;
  } else if (problem.noise() == RewardNoise::bernoulli) {
    noise_sd = 0.5;  // a Bernoulli reward is 1/2-subgaussian
  } else if (!(noise_sd > 0)) {
    r.refuse("noise_sd",
             "a number > 0: the problem is noise-free (problem.noise_sd = 0), but the model "
             "needs a positive noise");
  }
  m.arm_noise_sd = noise_sd;
  if (problem.kind() == ProblemKind::independent) return m;

  const bool generating = problem.name == "gp-sample" || problem.name == "rkhs";
  if (!o.kernel && generating) {
    m.gp = {problem.kernel, noise_sd * noise_sd, o.prior_mean};
    return m;
  }
  const Eigen::VectorXd ls = lengthscales_of(o.lengthscale, problem.dim, r, "lengthscale",
                                             "the problem has d = " + std::to_string(problem.dim));
  m.gp = {gp::Kernel(o.kernel.value_or(gp::KernelType::rbf), ls, o.outputscale),
          noise_sd * noise_sd, o.prior_mean};
  return m;
}

// ---------------------------------------------------------------------------------------------

GpBelief::GpBelief(const Eigen::MatrixXd& arms, const ModelSettings& model, std::uint64_t seed,
                   std::int64_t horizon)
    : ArmBelief(arms.rows()),
      arms_(arms),
      model_(model),
      gp_(model.gp),
      cache_(gp_, arms),
      gain_(arms.rows()),
      seed_(seed) {
  gp_.reserve(horizon);
  cache_.reserve(horizon);
  pulled_.reserve(static_cast<std::size_t>(horizon));
  refresh_gain();
}

void GpBelief::refresh_gain() {
  const Eigen::VectorXd& v = cache_.latent_variance();
  const double noise = gp_.noise_variance();
  for (Eigen::Index i = 0; i < gain_.size(); ++i)
    gain_[i] = core::gaussian_information_gain(v[i], noise);
}

gp::Hyperparameters refit_hyperparameters(const gp::Hyperparameters& current,
                                          const Eigen::Ref<const Eigen::MatrixXd>& X,
                                          const Eigen::Ref<const Eigen::VectorXd>& y,
                                          const ModelSettings& model, std::uint64_t seed) {
  gp::FitOptions options;
  options.restarts = model.refit_restarts;
  options.seed = core::derive_seed(seed, {static_cast<std::uint64_t>(y.size())});
  options.threads = 1;
  return gp::fit_hyperparameters(current, X, y, options).hyperparameters;
}

void GpBelief::refit() {
  gp_.set_hyperparameters(
      refit_hyperparameters(gp_.hyperparameters(), gp_.inputs(), gp_.targets(), model_, seed_));
}

void GpBelief::observe(Eigen::Index arm, double y) {
  gp_.add(arms_.row(arm).transpose(), y);
  pulled_.push_back(arm);
  ++counts_[static_cast<std::size_t>(arm)];
  if (model_.refit_every > 0 && gp_.size() % model_.refit_every == 0) refit();
  cache_.sync(gp_);
  refresh_gain();
}

void GpBelief::sample(core::Rng& rng, Eigen::VectorXd& out) {
  const Eigen::Index K = arms_.rows();
  if (K > kMaxSampledArms) {
    usage_fail("joint posterior samples over " + std::to_string(K) + " arms need a " +
               std::to_string(K) + " x " + std::to_string(K) + " factor; at most " +
               std::to_string(kMaxSampledArms) + " arms (use arms.type=continuous)");
  }
  if (factor_generation_ != gp_.generation()) {
    prior_cov_ = gp_.kernel().matrix(arms_);
    // Jitter relative to the prior variance: arms closer than the lengthscale make K(X, X)
    // numerically singular; 1e-8·s² perturbs a draw far below the observation noise.
    Eigen::LLT<Eigen::MatrixXd> llt;
    for (double jitter = 1e-10;; jitter *= 10) {
      llt.compute(prior_cov_ + jitter * gp_.kernel().diagonal() * Eigen::MatrixXd::Identity(K, K));
      if (llt.info() == Eigen::Success) break;
      if (jitter > 1e-4) fail("gp-ts: K(X, X) is not positive definite even with jitter 1e-4");
    }
    prior_factor_ = llt.matrixL();
    factor_generation_ = gp_.generation();
    z_.resize(K);
    per_arm_.resize(K);
  }
  for (Eigen::Index i = 0; i < K; ++i) z_[i] = core::standard_normal(rng);
  out.noalias() = prior_factor_.triangularView<Eigen::Lower>() * z_;  // f₀ ~ GP prior on X
  const Eigen::Index n = gp_.size();
  const double m = gp_.prior_mean(), sd = std::sqrt(gp_.noise_variance());
  residual_.resize(n);
  const auto y = gp_.targets();
  for (Eigen::Index j = 0; j < n; ++j)
    residual_[j] =
        y[j] - m - out[pulled_[static_cast<std::size_t>(j)]] - sd * core::standard_normal(rng);
  if (n > 0) {
    const auto L = gp_.cholesky();
    L.triangularView<Eigen::Lower>().solveInPlace(residual_);
    L.triangularView<Eigen::Lower>().transpose().solveInPlace(residual_);  // (K_n + σ²I)⁻¹ r
    // K(X, X_n) u = K(X, X) c with c_a the sum of u over the observations of arm a.
    per_arm_.setZero();
    for (Eigen::Index j = 0; j < n; ++j)
      per_arm_[pulled_[static_cast<std::size_t>(j)]] += residual_[j];
    out.noalias() += prior_cov_.selfadjointView<Eigen::Lower>() * per_arm_;
  }
  out.array() += m;
}

// ---------------------------------------------------------------------------------------------

bool use_arm_space(Eigen::Index K, std::int64_t T, const std::string& representation) {
  if (representation == "arms") return true;
  if (representation == "data") return false;
  const double k = static_cast<double>(K), t = static_cast<double>(T);
  return K <= 6000 && k * k <= k * t / 2 + t * t / 6;
}

namespace {

// A lower Cholesky factor of K(X, X) with the smallest relative jitter 1e-10·10^j that works.
Eigen::MatrixXd prior_cholesky(const Eigen::MatrixXd& cov, double scale) {
  const Eigen::Index K = cov.rows();
  Eigen::LLT<Eigen::MatrixXd> llt;
  for (double jitter = 1e-10;; jitter *= 10) {
    llt.compute(cov + jitter * scale * Eigen::MatrixXd::Identity(K, K));
    if (llt.info() == Eigen::Success) return llt.matrixL();
    if (jitter > 1e-4) fail("gp-ts: K(X, X) is not positive definite even with jitter 1e-4");
  }
}

}  // namespace

ArmSpaceGpBelief::ArmSpaceGpBelief(const Eigen::MatrixXd& arms, const ModelSettings& model,
                                   std::uint64_t seed, std::int64_t horizon)
    : ArmBelief(arms.rows()), arms_(arms), model_(model), hp_(model.gp), seed_(seed) {
  if (arms.rows() > 6000) {
    usage_fail("model.representation=arms keeps a K x K covariance; at most 6000 arms, got " +
               std::to_string(arms.rows()) + " (use model.representation=data)");
  }
  pulled_.reserve(static_cast<std::size_t>(horizon));
  y_.reserve(static_cast<std::size_t>(horizon));
  sums_ = Eigen::VectorXd::Zero(arms.rows());
  rebuild();
}

void ArmSpaceGpBelief::rebuild() {
  const Eigen::Index K = arms_.rows();
  const double m = hp_.prior_mean, noise = hp_.noise_variance;
  residual_sq_ = 0.0;
  for (const double v : y_) residual_sq_ += (v - m) * (v - m);
  hp_.kernel.lower_matrix(arms_, cov_);
  cov_.triangularView<Eigen::StrictlyUpper>() = cov_.transpose();  // full prior K(X, X)
  mean_ = Eigen::VectorXd::Constant(K, m);
  // Pulled arms A with counts N and sums S: conditioning on ȳ_A with noise σ²/N_A is the same
  // posterior as on every observation; Σ = K − K_XA (K_AA + σ² N⁻¹)⁻¹ K_AX.
  std::vector<Eigen::Index> A;
  for (Eigen::Index i = 0; i < K; ++i)
    if (counts_[static_cast<std::size_t>(i)] > 0) A.push_back(i);
  if (!A.empty()) {
    const auto a = static_cast<Eigen::Index>(A.size());
    Eigen::MatrixXd KXA(K, a), KAA(a, a);
    Eigen::VectorXd r(a);
    for (Eigen::Index j = 0; j < a; ++j) {
      const double n = static_cast<double>(counts_[static_cast<std::size_t>(A[j])]);
      KXA.col(j) = cov_.col(A[j]);
      r[j] = sums_[A[j]] / n - m;
    }
    for (Eigen::Index j = 0; j < a; ++j) {
      for (Eigen::Index i = 0; i < a; ++i) KAA(i, j) = cov_(A[i], A[j]);
      KAA(j, j) += noise / static_cast<double>(counts_[static_cast<std::size_t>(A[j])]);
    }
    const Eigen::LLT<Eigen::MatrixXd> llt(KAA);
    if (llt.info() != Eigen::Success) fail("gp model: K_AA + noise is not positive definite");
    Eigen::MatrixXd W = llt.matrixL().solve(KXA.transpose());  // L⁻¹ K_AX, a × K
    mean_.noalias() += W.transpose() * llt.matrixL().solve(r);
    cov_.noalias() -= W.transpose() * W;
  }
  var_ = cov_.diagonal().cwiseMax(0.0);
  gain_.resize(K);
  for (Eigen::Index i = 0; i < K; ++i) gain_[i] = core::gaussian_information_gain(var_[i], noise);
  factor_ready_ = false;
}

void ArmSpaceGpBelief::refit() {
  const auto n = static_cast<Eigen::Index>(y_.size());
  Eigen::MatrixXd X(n, arms_.cols());
  for (Eigen::Index j = 0; j < n; ++j) X.row(j) = arms_.row(pulled_[static_cast<std::size_t>(j)]);
  hp_ =
      refit_hyperparameters(hp_, X, Eigen::Map<const Eigen::VectorXd>(y_.data(), n), model_, seed_);
  rebuild();
}

void ArmSpaceGpBelief::observe(Eigen::Index a, double y) {
  const Eigen::Index K = arms_.rows();
  {
    // the data form's check (GaussianProcess::add), before anything changes
    const double m = hp_.prior_mean;
    const double sum_sq = residual_sq_ + (y - m) * (y - m);
    const double reach = gp::posterior_mean_reach(hp_.kernel.diagonal(), hp_.noise_variance,
                                                  static_cast<double>(y_.size() + 1), sum_sq);
    if (!(reach <= gp::kMaxPosteriorReach)) {
      fail("gp model: observation " + std::to_string(y_.size() + 1) + " (arm " + std::to_string(a) +
           "), y = " + core::format_double(y) +
           ", overflows the posterior: its mean can reach m + s^2 sqrt(n) |y - m| / noise = " +
           core::format_double(reach) + " (at most " + core::format_double(gp::kMaxPosteriorReach) +
           "); rescale the observations");
    }
  }
  ++counts_[static_cast<std::size_t>(a)];
  sums_[a] += y;
  pulled_.push_back(a);
  y_.push_back(y);
  residual_sq_ += (y - hp_.prior_mean) * (y - hp_.prior_mean);
  if (model_.refit_every > 0 && static_cast<std::int64_t>(y_.size()) % model_.refit_every == 0) {
    refit();
    return;
  }
  // s = Σ e_a from the lower triangle: row a left of the diagonal, column a from it down.
  column_.resize(K);
  column_.head(a) = cov_.row(a).head(a).transpose();
  column_.tail(K - a) = cov_.col(a).tail(K - a);
  const double d = hp_.noise_variance + column_[a];
  mean_ += column_ * ((y - mean_[a]) / d);
  cov_.selfadjointView<Eigen::Lower>().rankUpdate(column_, -1.0 / d);
  const double noise = hp_.noise_variance;
  for (Eigen::Index i = 0; i < K; ++i) {
    var_[i] = std::max(cov_(i, i), 0.0);  // round-off can push a variance just below 0
    gain_[i] = core::gaussian_information_gain(var_[i], noise);
  }
}

void ArmSpaceGpBelief::sample(core::Rng& rng, Eigen::VectorXd& out) {
  const Eigen::Index K = arms_.rows();
  if (!factor_ready_) {
    Eigen::MatrixXd prior;
    hp_.kernel.lower_matrix(arms_, prior);
    prior.triangularView<Eigen::StrictlyUpper>() = prior.transpose();
    prior_factor_ = prior_cholesky(prior, hp_.kernel.diagonal());
    factor_ready_ = true;
  }
  z_.resize(K);
  for (Eigen::Index i = 0; i < K; ++i) z_[i] = core::standard_normal(rng);
  out.noalias() = prior_factor_.triangularView<Eigen::Lower>() * z_;  // f₀ ~ GP(0, k) on X
  // c = Hᵀ(y − m − H f₀ − ε) summed per arm; the N_a noise draws of an arm sum to √N_a·N(0, σ²).
  const double m = hp_.prior_mean, sd = std::sqrt(hp_.noise_variance);
  c_.resize(K);
  for (Eigen::Index i = 0; i < K; ++i) {
    const double n = static_cast<double>(counts_[static_cast<std::size_t>(i)]);
    c_[i] =
        n > 0 ? sums_[i] - n * (m + out[i]) - sd * std::sqrt(n) * core::standard_normal(rng) : 0.0;
  }
  out.noalias() += cov_.selfadjointView<Eigen::Lower>() * (c_ / hp_.noise_variance);
  out.array() += m;
}

// ---------------------------------------------------------------------------------------------

IndependentBelief::IndependentBelief(Eigen::Index num_arms, RewardNoise noise,
                                     const ModelSettings& model)
    : ArmBelief(num_arms),
      noise_(noise),
      m0_(model.arm_prior_mean),
      kappa_(noise == RewardNoise::bernoulli ? 2.0 : model.arm_prior_count),
      sigma_(model.arm_noise_sd),
      sums_(Eigen::VectorXd::Zero(num_arms)),
      mean_(num_arms),
      var_(num_arms),
      gain_(num_arms),
      gain_is_stale_(static_cast<std::size_t>(num_arms), 0),
      sd_(num_arms),
      beta_a_(Eigen::VectorXd::Zero(num_arms)),  // 0: no shape yet
      beta_b_(Eigen::VectorXd::Zero(num_arms)),
      shape_(static_cast<std::size_t>(num_arms)),
      draw_is_stale_(static_cast<std::size_t>(num_arms), 0) {
  for (Eigen::Index i = 0; i < num_arms; ++i) update_arm(i);
  information_gain();  // the prior's gains
}

void IndependentBelief::update_arm(Eigen::Index i) {
  const double N = static_cast<double>(counts_[static_cast<std::size_t>(i)]);
  if (noise_ == RewardNoise::bernoulli) {
    const double a = 1.0 + sums_[i], b = 1.0 + N - sums_[i];  // Beta(1, 1) prior
    mean_[i] = a / (a + b);
    var_[i] = a * b / ((a + b) * (a + b) * (a + b + 1.0));
  } else {
    mean_[i] = (kappa_ * m0_ + sums_[i]) / (kappa_ + N);
    var_[i] = sigma_ * sigma_ / (kappa_ + N);
  }
  const auto k = static_cast<std::size_t>(i);
  if (!gain_is_stale_[k]) {
    gain_is_stale_[k] = 1;
    stale_gain_.push_back(i);
  }
  if (!draw_is_stale_[k]) {
    draw_is_stale_[k] = 1;
    stale_draw_.push_back(i);
  }
}

const Eigen::VectorXd& IndependentBelief::information_gain() const {
  for (const Eigen::Index i : stale_gain_) {
    const double N = static_cast<double>(counts_[static_cast<std::size_t>(i)]);
    gain_[i] = 0.5 * std::log1p(1.0 / (kappa_ + N));
    gain_is_stale_[static_cast<std::size_t>(i)] = 0;
  }
  stale_gain_.clear();
  return gain_;
}

void IndependentBelief::observe(Eigen::Index arm, double y) {
  if (noise_ == RewardNoise::bernoulli && !(y >= 0.0 && y <= 1.0)) {
    usage_fail("observation y = " + core::format_double(y) + " of arm " + std::to_string(arm) +
               ": Bernoulli rewards must lie in [0, 1]");
  }
  {
    // refused before anything changes: a sum or mean that overflows
    const double sum = sums_[arm] + y;
    const double n = static_cast<double>(counts_[static_cast<std::size_t>(arm)] + 1);
    const double mean = (kappa_ * m0_ + sum) / (kappa_ + n);
    if (!std::isfinite(sum) || !std::isfinite(mean)) {
      fail("observation y = " + core::format_double(y) + " of arm " + std::to_string(arm) +
           " overflows its posterior: the sum of its observations becomes " +
           core::format_double(sum) + "; rescale the observations");
    }
  }
  ++counts_[static_cast<std::size_t>(arm)];
  sums_[arm] += y;
  ++n_;
  update_arm(arm);
}

void IndependentBelief::sample(core::Rng& rng, Eigen::VectorXd& out) {
  for (const Eigen::Index i : stale_draw_) {
    if (noise_ == RewardNoise::bernoulli) {
      // An observation changes a (y = 1) or b (y = 0): only that gamma's constants are redone.
      const double N = static_cast<double>(counts_[static_cast<std::size_t>(i)]);
      const double a = 1.0 + sums_[i], b = 1.0 + N - sums_[i];
      auto& shape = shape_[static_cast<std::size_t>(i)];
      if (a != beta_a_[i]) shape.a = core::gamma_shape(beta_a_[i] = a);
      if (b != beta_b_[i]) shape.b = core::gamma_shape(beta_b_[i] = b);
    } else {
      sd_[i] = std::sqrt(var_[i]);
    }
    draw_is_stale_[static_cast<std::size_t>(i)] = 0;
  }
  stale_draw_.clear();
  out.resize(mean_.size());
  const std::span<double> draws(out.data(), static_cast<std::size_t>(out.size()));
  if (noise_ == RewardNoise::bernoulli) {
    // Beta(1 + S_i, 1 + N_i − S_i) from each arm's gamma constants
    core::beta_variates_ziggurat(rng, shape_, draws);
  } else {
    core::ziggurat_normals(rng, draws);
    out = mean_ + sd_.cwiseProduct(out);
  }
}

std::unique_ptr<ArmBelief> make_belief(const BanditInstance& instance, const ModelSettings& model,
                                       std::uint64_t seed, std::int64_t horizon) {
  if (instance.kind == ProblemKind::independent) {
    return std::make_unique<IndependentBelief>(instance.num_arms(), instance.noise, model);
  }
  if (use_arm_space(instance.arms.rows(), horizon, model.representation)) {
    return std::make_unique<ArmSpaceGpBelief>(instance.arms, model, seed, horizon);
  }
  return std::make_unique<GpBelief>(instance.arms, model, seed, horizon);
}

}  // namespace maxinfo::bandits
