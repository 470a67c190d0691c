#include "maxinfo/gp/acquisition_optimizer.hpp"

#include <cmath>
#include <sstream>

#include "maxinfo/core/error.hpp"

namespace maxinfo::gp {
namespace {

void check_box(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  if (lower.size() == 0 || lower.size() != upper.size()) {
    throw UsageError("maximize_in_box: lower and upper must have the same positive size, got " +
                     std::to_string(lower.size()) + " and " + std::to_string(upper.size()));
  }
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    if (!std::isfinite(lower[i]) || !std::isfinite(upper[i]) || !(lower[i] < upper[i])) {
      std::ostringstream msg;
      msg << "maximize_in_box: coordinate " << i
          << " needs finite lower < upper, got lower=" << lower[i] << " upper=" << upper[i];
      throw UsageError(msg.str());
    }
  }
}

void check_options(const AcquisitionOptions& opts) {
  if (opts.global_evaluations < 0) {
    throw UsageError("maximize_in_box: global_evaluations must be >= 0 (0 = 200·d), got " +
                     std::to_string(opts.global_evaluations));
  }
  if (opts.local_evaluations < 1) {
    throw UsageError("maximize_in_box: local_evaluations must be >= 1, got " +
                     std::to_string(opts.local_evaluations));
  }
  if (!(opts.relative_tolerance > 0.0) || !std::isfinite(opts.relative_tolerance)) {
    std::ostringstream msg;
    msg << "maximize_in_box: relative_tolerance must be positive and finite, got "
        << opts.relative_tolerance;
    throw UsageError(msg.str());
  }
}

}  // namespace

AcquisitionResult maximize_in_box(const Objective& f, const Eigen::VectorXd& lower,
                                  const Eigen::VectorXd& upper, const AcquisitionOptions& opts) {
  check_box(lower, upper);
  check_options(opts);
  const auto d = static_cast<int>(lower.size());
  // NLopt minimises: hand it −f and −∇f, and flip the reported values back.
  const Objective negated = [&f](const Eigen::VectorXd& x, Eigen::VectorXd* grad) {
    const double v = f(x, grad);
    if (grad != nullptr) *grad = -*grad;
    return -v;
  };
  const Eigen::VectorXd centre = 0.5 * (lower + upper);

  OptimizerOptions global_opts;
  global_opts.max_evaluations = opts.global_evaluations > 0 ? opts.global_evaluations : 200 * d;
  global_opts.relative_tolerance = opts.relative_tolerance;
  AcquisitionResult out;
  out.global = minimize(Algorithm::direct_l, negated, centre, lower, upper, global_opts);
  out.global.value = -out.global.value;

  OptimizerOptions local_opts;
  local_opts.max_evaluations = opts.local_evaluations;
  local_opts.relative_tolerance = opts.relative_tolerance;
  // A failed DIRECT-L leaves no trustworthy point, so the polish then starts from the centre.
  const Eigen::VectorXd& start = out.global.ok() ? out.global.x : centre;
  out.local = minimize(Algorithm::lbfgs, negated, start, lower, upper, local_opts);
  out.local.value = -out.local.value;

  const bool global_ok = out.global.ok() && std::isfinite(out.global.value);
  const bool local_ok = out.local.ok() && std::isfinite(out.local.value);
  if (!global_ok && !local_ok) {
    throw Error("maximize_in_box: both stages failed: DIRECT-L: " + out.global.status +
                "; L-BFGS: " + out.local.status);
  }
  const OptimizerResult& best =
      local_ok && (!global_ok || out.local.value >= out.global.value) ? out.local : out.global;
  out.x = best.x;
  out.value = best.value;
  return out;
}

}  // namespace maxinfo::gp
