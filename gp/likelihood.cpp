#include "maxinfo/gp/likelihood.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/parallel.hpp"
#include "maxinfo/core/rng.hpp"

namespace maxinfo::gp {

Eigen::VectorXd pack_log_params(const Hyperparameters& hp) {
  const int k = hp.kernel.num_params();
  Eigen::VectorXd theta(k + 1);
  theta.head(k) = hp.kernel.log_params();
  theta[k] = std::log(hp.noise_variance);
  return theta;
}

Hyperparameters unpack_log_params(const Hyperparameters& like, const Eigen::VectorXd& theta) {
  Hyperparameters hp = like;
  const int k = hp.kernel.num_params();
  if (theta.size() != k + 1) {
    throw UsageError("expected " + std::to_string(k + 1) + " log-hyperparameters, got " +
                     std::to_string(theta.size()));
  }
  hp.kernel.set_log_params(theta.head(k));
  hp.noise_variance = std::exp(theta[k]);
  return hp;
}

double log_marginal_likelihood(const Hyperparameters& hp, const Eigen::MatrixXd& X,
                               const Eigen::VectorXd& y, Eigen::VectorXd* grad,
                               LikelihoodWorkspace* workspace) {
  const Eigen::Index n = X.rows();
  if (y.size() != n) throw UsageError("log marginal likelihood: X and y sizes differ");
  const int k = hp.kernel.num_params();
  if (grad != nullptr) grad->setZero(k + 1);
  if (n == 0) return 0.0;
  LikelihoodWorkspace local;
  LikelihoodWorkspace& ws = workspace != nullptr ? *workspace : local;
  hp.kernel.lower_matrix(X, ws.K);
  ws.K.diagonal().array() += hp.noise_variance;
  const Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>, Eigen::Lower> llt(ws.K);  // in place: ws.K holds L
  if (llt.info() != Eigen::Success) return -std::numeric_limits<double>::infinity();
  const Eigen::VectorXd r = y.array() - hp.prior_mean;
  const Eigen::VectorXd alpha = llt.solve(r);
  const double logdet = 2.0 * ws.K.diagonal().array().log().sum();
  const double value = -0.5 * r.dot(alpha) - 0.5 * logdet -
                       0.5 * static_cast<double>(n) * std::log(2.0 * std::numbers::pi);
  if (grad != nullptr) {
    // W = ααᵀ − K_y⁻¹ (symmetric); ∂/∂θ_j = ½ Σ W ∘ ∂K_y/∂θ_j.
    ws.W.setIdentity(n, n);
    llt.solveInPlace(ws.W);
    ws.W *= -1.0;
    ws.W.noalias() += alpha * alpha.transpose();
    Eigen::VectorXd g = Eigen::VectorXd::Zero(k);
    hp.kernel.accumulate_gradient(X, ws.W, g);
    grad->head(k) = 0.5 * g;
    (*grad)[k] = 0.5 * hp.noise_variance * ws.W.trace();  // ∂K_y/∂log σ_n² = σ_n² I
  }
  return value;
}

namespace {

void check_bound(const char* name, double lo, double hi) {
  if (!(lo > 0.0) || !(hi > lo) || !std::isfinite(hi)) {
    std::ostringstream msg;
    msg << "fit bounds '" << name << "': need 0 < min < max < inf, got [" << lo << ", " << hi
        << "]";
    throw UsageError(msg.str());
  }
}

std::string format_number(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

}  // namespace

double max_target_scale(const FitOptions& o) {
  return 0.5 *
         std::sqrt(std::numeric_limits<double>::max() / std::max(o.outputscale_max, o.noise_max));
}

double min_target_scale(const FitOptions& o) {
  return 2.0 *
         std::sqrt(std::numeric_limits<double>::min() / std::min(o.outputscale_min, o.noise_min));
}

std::string describe_bound_hits(const std::vector<BoundHit>& hits) {
  std::string out;
  for (const BoundHit& h : hits) {
    out += (out.empty() ? "" : "; ") + h.parameter + " = " + format_number(h.value) + " at its " +
           (h.upper ? "upper" : "lower") + " bound " + format_number(h.bound);
  }
  return out;
}

FitResult fit_hyperparameters(const Hyperparameters& initial, const Eigen::MatrixXd& X,
                              const Eigen::VectorXd& y, const FitOptions& options) {
  if (X.rows() < 2) throw UsageError("fitting hyperparameters needs at least 2 observations");
  if (X.rows() != y.size()) throw UsageError("fit: X and y sizes differ");
  if (X.cols() != initial.kernel.dim()) {
    throw UsageError("fit: inputs of dimension " + std::to_string(X.cols()) +
                     ", kernel dimension " + std::to_string(initial.kernel.dim()));
  }
  if (!X.allFinite() || !y.allFinite()) throw UsageError("fit: data contain NaN or Inf");
  check_bound("lengthscale", options.lengthscale_min, options.lengthscale_max);
  check_bound("outputscale", options.outputscale_min, options.outputscale_max);
  check_bound("noise", options.noise_min, options.noise_max);
  if (options.restarts < 0)
    throw UsageError("fit restarts must be >= 0, got " + std::to_string(options.restarts));

  // Standardise: fit (y − m)/c, c the root mean square of y − m (computed without overflow)
  // rounded to a power of two, so that dividing by c and c² is exact.
  const double m = initial.prior_mean;
  const Eigen::ArrayXd centred = y.array() - m;
  const double top = centred.abs().maxCoeff();
  const double rms = top > 0.0 ? top * std::sqrt((centred / top).square().mean()) : 0.0;
  const double rms_max = max_target_scale(options);
  const double rms_min = min_target_scale(options);
  if (!(rms <= rms_max) || (rms > 0.0 && rms < rms_min)) {
    throw UsageError("fit: the targets' root mean square about the prior mean is " +
                     format_number(rms) + ", outside [" + format_number(rms_min) + ", " +
                     format_number(rms_max) +
                     "] where the outputscale and noise bounds, scaled by its square, stay "
                     "within a double's range; rescale y");
  }
  const double c = rms > 0.0 ? std::exp2(std::round(std::log2(rms))) : 1.0;
  const double log_c2 = 2.0 * std::log(c);
  const Eigen::VectorXd ys = centred.matrix() / c;
  Hyperparameters scaled = initial;
  scaled.prior_mean = 0.0;
  scaled.kernel = Kernel(initial.kernel.type(), initial.kernel.lengthscales(),
                         initial.kernel.outputscale() / (c * c));
  scaled.noise_variance = initial.noise_variance / (c * c);

  const int d = initial.kernel.dim();
  const int p = d + 2;
  Eigen::VectorXd lower(p), upper(p);
  lower.head(d).setConstant(std::log(options.lengthscale_min));
  upper.head(d).setConstant(std::log(options.lengthscale_max));
  lower[d] = std::log(options.outputscale_min);
  upper[d] = std::log(options.outputscale_max);
  lower[d + 1] = std::log(options.noise_min);
  upper[d + 1] = std::log(options.noise_max);

  const double fixed_log_noise = std::log(scaled.noise_variance);
  const int free = options.fit_noise ? p : p - 1;
  auto full_theta = [&](const Eigen::VectorXd& z) {
    Eigen::VectorXd t(p);
    t.head(free) = z;
    if (!options.fit_noise) t[p - 1] = fixed_log_noise;
    return t;
  };
  // Starting points: the given hyperparameters (clipped into the box), then data-scaled random
  // ones.
  const Eigen::VectorXd range = (X.colwise().maxCoeff() - X.colwise().minCoeff()).transpose();
  const double var_y = std::max((ys.array() - ys.mean()).square().mean(), 1e-12);
  core::Rng rng = core::make_rng(options.seed, {0x6669747374617274ULL});
  auto uniform_log = [&](double lo, double hi) {
    lo = std::log(lo);
    hi = std::log(hi);
    return lo + (hi - lo) * core::uniform01(rng);
  };
  std::vector<Eigen::VectorXd> starts;
  starts.push_back(pack_log_params(scaled).cwiseMax(lower).cwiseMin(upper));
  for (int s = 0; s < options.restarts; ++s) {
    Eigen::VectorXd t(p);
    for (int j = 0; j < d; ++j) {
      const double r = range[j] > 0.0 ? range[j] : 1.0;
      t[j] = uniform_log(0.05 * r, 2.0 * r);
    }
    t[d] = uniform_log(0.1 * var_y, 10.0 * var_y);
    t[d + 1] = options.fit_noise ? uniform_log(1e-3 * var_y, 0.5 * var_y) : fixed_log_noise;
    starts.push_back(t.cwiseMax(lower).cwiseMin(upper));
  }

  // Minimise −log p; a non-PD point gets a large finite value so L-BFGS backs off.
  auto make_objective = [&](LikelihoodWorkspace& ws) -> Objective {
    return [&](const Eigen::VectorXd& z, Eigen::VectorXd* g) {
      Eigen::VectorXd full_grad;
      const double lml = log_marginal_likelihood(unpack_log_params(scaled, full_theta(z)), X, ys,
                                                 g ? &full_grad : nullptr, &ws);
      if (!std::isfinite(lml)) {
        if (g) g->setZero(z.size());
        return 1e300;
      }
      if (g) *g = -full_grad.head(free);
      return -lml;
    };
  };

  // Each start is independent: run them in parallel, then pick the best in index order.
  std::vector<FitStart> outcomes(starts.size());
  std::atomic<int> done{0};
  core::parallel_for(starts.size(), options.threads, [&](std::size_t i) {
    LikelihoodWorkspace ws;
    const Objective objective = make_objective(ws);
    FitStart& start = outcomes[i];
    start.theta0 = starts[i];
    const OptimizerResult r = minimize(Algorithm::lbfgs, objective, starts[i].head(free),
                                       lower.head(free), upper.head(free), options.optimizer);
    start.theta = full_theta(r.x);
    start.evaluations = r.evaluations;
    start.status = r.status;
    start.log_likelihood = r.value < 1e299 ? -r.value : -std::numeric_limits<double>::infinity();
    // L-BFGS's generic failure is its line search giving up (near points where K_y is not
    // positive definite, as noise-free data drives σ_n² to its bound): NLopt still returns the
    // best point it reached, as for "roundoff limited", so a finite one is a usable stop.
    const bool line_search_gave_up = r.status == "failure: nlopt failure";
    start.ok = (r.ok() || line_search_gave_up) && std::isfinite(start.log_likelihood);
    const int finished = ++done;
    if (options.on_start_done) options.on_start_done(finished, static_cast<int>(starts.size()));
  });
  // Back to natural units: s² and σ_n² times c², log p(y) = log p((y − m)/c) − n log c.
  const double log_jacobian = static_cast<double>(y.size()) * std::log(c);
  auto natural = [&](Eigen::VectorXd theta) {
    theta.tail(2).array() += log_c2;
    return theta;
  };
  FitResult result{initial, -std::numeric_limits<double>::infinity(), std::move(outcomes), -1, {},
                   c};
  int best = -1;
  for (std::size_t i = 0; i < result.starts.size(); ++i) {
    const FitStart& start = result.starts[i];
    if (start.ok && (best < 0 || start.log_likelihood > result.starts[best].log_likelihood))
      best = static_cast<int>(i);
  }
  if (best >= 0) {
    const Eigen::VectorXd& t = result.starts[static_cast<std::size_t>(best)].theta;
    Hyperparameters fitted = unpack_log_params(scaled, t);
    fitted.kernel = Kernel(fitted.kernel.type(), fitted.kernel.lengthscales(),
                           fitted.kernel.outputscale() * (c * c));
    fitted.noise_variance =
        options.fit_noise ? fitted.noise_variance * (c * c) : initial.noise_variance;
    fitted.prior_mean = m;
    result.hyperparameters = fitted;
    result.best_start = best;
    for (int j = 0; j < free; ++j) {
      const bool low = t[j] - lower[j] <= 1e-4, high = upper[j] - t[j] <= 1e-4;
      if (!low && !high) continue;
      const bool scaled_unit = j >= d;  // outputscale and noise: bounds in units of c²
      BoundHit h;
      h.parameter = j < d    ? "lengthscale[" + std::to_string(j) + "]"
                    : j == d ? "outputscale"
                             : "noise_variance";
      h.value = j < d    ? fitted.kernel.lengthscales()[j]
                : j == d ? fitted.kernel.outputscale()
                         : fitted.noise_variance;
      h.upper = high;
      h.bound = std::exp(high ? upper[j] : lower[j]) * (scaled_unit ? c * c : 1.0);
      result.at_bounds.push_back(h);
    }
  }
  for (FitStart& start : result.starts) {
    start.theta0 = natural(start.theta0);
    start.theta = natural(start.theta);
    start.log_likelihood -= log_jacobian;  // −inf stays −inf
  }
  if (best >= 0)
    result.log_likelihood = result.starts[static_cast<std::size_t>(best)].log_likelihood;
  if (result.best_start < 0) {
    std::ostringstream msg;
    // A start fails when NLopt reports an error, or when it stops normally ("success": the
    // objective's sentinel has a zero gradient) at a point whose log marginal likelihood is not
    // finite; say which, so "success" is never the reason given for a failure.
    msg << "hyperparameter fit failed: no L-BFGS start reached a finite log marginal likelihood (";
    for (std::size_t i = 0; i < result.starts.size(); ++i) {
      const FitStart& s = result.starts[i];
      msg << (i ? "; " : "") << "start " << i << ": ";
      if (!std::isfinite(s.log_likelihood)) {
        msg << "the log marginal likelihood is not finite where it stopped (K + noise I is not "
               "positive definite, or the data's scale overflows)";
      } else {
        msg << "the optimizer failed";
      }
      msg << ", NLopt status '" << s.status << "' after " << s.evaluations << " evaluations";
    }
    msg << ")";
    throw Error(msg.str());
  }
  return result;
}

}  // namespace maxinfo::gp
