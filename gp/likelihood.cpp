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

}  // namespace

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

  const int d = initial.kernel.dim();
  const int p = d + 2;
  Eigen::VectorXd lower(p), upper(p);
  lower.head(d).setConstant(std::log(options.lengthscale_min));
  upper.head(d).setConstant(std::log(options.lengthscale_max));
  lower[d] = std::log(options.outputscale_min);
  upper[d] = std::log(options.outputscale_max);
  lower[d + 1] = std::log(options.noise_min);
  upper[d + 1] = std::log(options.noise_max);

  const double fixed_log_noise = std::log(initial.noise_variance);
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
  const double var_y = std::max((y.array() - y.mean()).square().mean(), 1e-12);
  core::Rng rng = core::make_rng(options.seed, {0x6669747374617274ULL});
  auto uniform_log = [&](double lo, double hi) {
    lo = std::log(lo);
    hi = std::log(hi);
    return lo + (hi - lo) * core::uniform01(rng);
  };
  std::vector<Eigen::VectorXd> starts;
  starts.push_back(pack_log_params(initial).cwiseMax(lower).cwiseMin(upper));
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
      const double lml = log_marginal_likelihood(unpack_log_params(initial, full_theta(z)), X, y,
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
    start.ok = r.ok() && std::isfinite(start.log_likelihood);
    const int finished = ++done;
    if (options.on_start_done) options.on_start_done(finished, static_cast<int>(starts.size()));
  });
  FitResult result{initial, -std::numeric_limits<double>::infinity(), std::move(outcomes), -1};
  for (std::size_t i = 0; i < result.starts.size(); ++i) {
    const FitStart& start = result.starts[i];
    if (start.ok && start.log_likelihood > result.log_likelihood) {
      result.log_likelihood = start.log_likelihood;
      result.hyperparameters = unpack_log_params(initial, start.theta);
      result.best_start = static_cast<int>(i);
    }
  }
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
