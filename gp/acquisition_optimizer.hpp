// Maximising an acquisition function over a box: DIRECT-L globally, then an L-BFGS polish.
#pragma once

#include <Eigen/Dense>

#include "maxinfo/gp/optimizer.hpp"

namespace maxinfo::gp {

/// Budgets and tolerance of maximize_in_box.
struct AcquisitionOptions {
  int global_evaluations = 0;   // DIRECT-L evaluations; 0 = 200·d (DIRECT's cost grows with d)
  int local_evaluations = 200;  // L-BFGS evaluations (>= 1)
  double relative_tolerance = 1e-10;  // NLopt xtol_rel and ftol_rel for both stages
};

/// The maximiser found and what each stage reported. In global and local, x is that stage's
/// point and value is the objective there (sign as maximised, not NLopt's negated one).
struct AcquisitionResult {
  /// The maximiser (size d).
  Eigen::VectorXd x;
  /// f(x), the largest value found.
  double value = 0.0;
  OptimizerResult global;  // DIRECT-L
  OptimizerResult local;   // L-BFGS from the DIRECT-L optimum
};

/// Maximises f(x, grad*) (an Objective whose value is to be MAXIMISED; it must fill *grad when
/// asked) over [lower, upper]: DIRECT-L (derivative-free) from the whole box, then L-BFGS from
/// its optimum (from the box centre if DIRECT-L failed), both through gp::minimize on −f. Returns
/// the better successful stage; throws Error naming both NLopt statuses if neither succeeded, and
/// UsageError on a malformed box or budget.
AcquisitionResult maximize_in_box(const Objective& f, const Eigen::VectorXd& lower,
                                  const Eigen::VectorXd& upper,
                                  const AcquisitionOptions& opts = {});

}  // namespace maxinfo::gp
