// Log marginal likelihood of GP hyperparameters, its analytic gradient, and NLopt fitting.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "maxinfo/gp/gaussian_process.hpp"
#include "maxinfo/gp/optimizer.hpp"

namespace maxinfo::gp {

/// θ = [log ℓ_1..log ℓ_d, log s², log σ_n²]: the fitted parameters in log space.
Eigen::VectorXd pack_log_params(const Hyperparameters& hp);
/// Hyperparameters with θ applied to a template (kernel family and prior mean kept).
/// θ must have d + 2 entries (else UsageError).
Hyperparameters unpack_log_params(const Hyperparameters& like, const Eigen::VectorXd& theta);

/// Scratch matrices reused across likelihood evaluations (one per thread): large n × n buffers
/// allocated once instead of on every call, which matters when each allocation page-faults.
struct LikelihoodWorkspace {
  Eigen::MatrixXd K;  // K_y, factorised in place
  Eigen::MatrixXd W;  // ααᵀ − K_y⁻¹ for the gradient
};

/// log p(y | X, θ) = −½ (y−m)ᵀ K_y⁻¹ (y−m) − ½ log|K_y| − n/2 log 2π, K_y = K + σ_n² I.
/// When grad is not null it receives ∂/∂θ = ½ tr((ααᵀ − K_y⁻¹) ∂K_y/∂θ) in the pack_log_params
/// order. Returns −inf if K_y is not positive definite at θ. Cost O(n³), about 2n³ more for the
/// K_y⁻¹ of the gradient; the workspace, when given, is reused.
double log_marginal_likelihood(const Hyperparameters& hp, const Eigen::MatrixXd& X,
                               const Eigen::VectorXd& y, Eigen::VectorXd* grad = nullptr,
                               LikelihoodWorkspace* workspace = nullptr);

/// Box bounds on the hyperparameters (all positive) and the multi-start plan. The fit runs on the
/// standardised targets (y − m)/c, c the root mean square of y − m (rounded to a power of two, so
/// the scaling is exact), so the outputscale and noise bounds are in units of c² ≈ var(y): y of
/// any amplitude fits inside the same box.
struct FitOptions {
  /// Box on each lengthscale ℓ (the inputs' own units).
  double lengthscale_min = 1e-3, lengthscale_max = 1e3;
  /// Box on the outputscale s², in units of c².
  double outputscale_min = 1e-4, outputscale_max = 1e4;
  /// Box on the noise variance σ_n², in units of c².
  double noise_min = 1e-8, noise_max = 1e4;
  bool fit_noise = true;   // false keeps σ_n² fixed at its starting value
  int restarts = 5;        // random starts in addition to the given hyperparameters
  std::uint64_t seed = 0;  // for the random starts
  /// Budget and tolerance of each L-BFGS start.
  OptimizerOptions optimizer{200, 1e-9};
  std::size_t threads = 1;  // starts run in parallel on this many threads (0 = all cores)
  /// Progress hook, called after each start (from worker threads when threads > 1).
  std::function<void(int done, int total)> on_start_done;
};

/// One L-BFGS start: where it began, where it ended and NLopt's status.
struct FitStart {
  /// θ where the start began (clipped into the box) and where it stopped (pack_log_params order).
  Eigen::VectorXd theta0, theta;
  /// log p(y | X, θ) where it stopped (−inf if not finite there).
  double log_likelihood = 0.0;
  /// Objective evaluations used.
  int evaluations = 0;
  /// NLopt's status, e.g. "success" or "roundoff limited".
  std::string status;
  /// Whether NLopt succeeded and log_likelihood is finite.
  bool ok = false;
};

/// A fitted parameter that ended on a bound of the search box (where the likelihood may still
/// rise: the box, not the data, decided its value).
struct BoundHit {
  /// "lengthscale[j]" (0-based input column), "outputscale" or "noise_variance".
  std::string parameter;
  /// Its fitted value and the bound it sits on, in natural units (the outputscale and noise
  /// bounds scaled by c²).
  double value = 0.0, bound = 0.0;
  /// Whether it is the upper bound (else the lower one).
  bool upper = false;
};

/// The best hyperparameters found, their log marginal likelihood, and every start's outcome.
struct FitResult {
  /// The best successful start's hyperparameters.
  Hyperparameters hyperparameters;
  /// Their log marginal likelihood.
  double log_likelihood = 0.0;
  /// Every start's outcome: the given hyperparameters first, then the random starts.
  std::vector<FitStart> starts;
  /// The index in starts of the best one.
  int best_start = -1;
  /// The best start's free parameters that ended within 1e-4 (in log space) of a bound.
  std::vector<BoundHit> at_bounds;
  /// The scale c the targets were divided by (a power of two; 1 when y equals m everywhere).
  double target_scale = 1.0;
};

/// "outputscale = 10000 at its upper bound 10000; ..." for the hits (empty for none).
std::string describe_bound_hits(const std::vector<BoundHit>& hits);

/// The largest root mean square of y − m a fit takes: above it the outputscale and noise box,
/// scaled by c², would leave a double's range (about 1.3e152 with the default bounds).
double max_target_scale(const FitOptions& options = {});
/// The smallest nonzero root mean square of y − m a fit takes: below it c² times the smallest
/// outputscale or noise bound would leave the normal doubles (about 3e-150 by default).
double min_target_scale(const FitOptions& options = {});

/// Maximises the log marginal likelihood with NLopt LD_LBFGS from `initial` plus random starts,
/// on the standardised targets (FitOptions); the result is in natural units, the prior mean
/// (not fitted) kept. Random starts are drawn in a data-scaled box (ℓ in [0.05, 2]·range of each
/// input, s² and σ_n² relative to c²) intersected with the bounds. Parameters that end on a
/// bound are listed in at_bounds. Throws Error listing each start's status if no start
/// succeeded; UsageError on bad bounds, empty or non-finite data, or targets whose root mean
/// square about m exceeds max_target_scale. The result does not depend on options.threads (ties
/// go to the lowest start index).
FitResult fit_hyperparameters(const Hyperparameters& initial, const Eigen::MatrixXd& X,
                              const Eigen::VectorXd& y, const FitOptions& options = {});

}  // namespace maxinfo::gp
