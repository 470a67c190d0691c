// One optimiser signature for every objective: f(x, grad*) → value, minimised in a box with NLopt.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <string>

namespace maxinfo::gp {

/// Objective to minimise: returns f(x); fills *grad (same size as x) when grad is not null.
using Objective = std::function<double(const Eigen::VectorXd& x, Eigen::VectorXd* grad)>;

/// The NLopt algorithms maxinfo uses: gradient L-BFGS, and derivative-free DIRECT-L (global).
enum class Algorithm { lbfgs, direct_l };

/// Stopping rules; every field must be positive.
struct OptimizerOptions {
  /// The most objective evaluations (>= 1).
  int max_evaluations = 500;
  double relative_tolerance = 1e-10;  // on x and on f
};

/// What the optimiser returned, including NLopt's status, never swallowed.
struct OptimizerResult {
  /// The point NLopt returned (size n).
  Eigen::VectorXd x;
  /// f(x) as NLopt reported it (meaningful when ok()).
  double value = 0.0;
  /// How many times f was called.
  int evaluations = 0;
  int nlopt_code = 0;  // the nlopt_result value (negative = failure)
  std::string status;  // e.g. "success", "ftol reached", "roundoff limited", "failure: ..."
  /// Whether x is usable: NLopt succeeded (code > 0) or stopped roundoff-limited.
  bool ok() const { return nlopt_code > 0 || status == "roundoff limited"; }
};

/// Minimises f over the box [lower, upper] from x0 (clipped into the box is NOT done: x0 must lie
/// inside). Throws UsageError on inconsistent sizes or bounds; an NLopt failure is returned in the
/// status.
OptimizerResult minimize(Algorithm algorithm, const Objective& f, const Eigen::VectorXd& x0,
                         const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                         const OptimizerOptions& options = {});

}  // namespace maxinfo::gp
