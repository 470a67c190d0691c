#include "maxinfo/gp/optimizer.hpp"

#include <cmath>
#include <nlopt.hpp>
#include <sstream>
#include <vector>

#include "maxinfo/core/error.hpp"

namespace maxinfo::gp {
namespace {

struct Context {
  const Objective* f;
  int evaluations = 0;
  Eigen::VectorXd x, g;
  std::string error;  // what the objective threw, surfaced in the status
};

double trampoline(unsigned n, const double* x, double* grad, void* data) {
  auto* ctx = static_cast<Context*>(data);
  ++ctx->evaluations;
  ctx->x = Eigen::Map<const Eigen::VectorXd>(x, n);
  try {
    if (grad != nullptr) {
      ctx->g.setZero(n);
      const double v = (*ctx->f)(ctx->x, &ctx->g);
      Eigen::Map<Eigen::VectorXd>(grad, n) = ctx->g;
      return v;
    }
    return (*ctx->f)(ctx->x, nullptr);
  } catch (const std::exception& e) {
    ctx->error = e.what();
    throw nlopt::forced_stop();
  }
}

std::string describe(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS:
      return "success";
    case nlopt::STOPVAL_REACHED:
      return "stopval reached";
    case nlopt::FTOL_REACHED:
      return "ftol reached";
    case nlopt::XTOL_REACHED:
      return "xtol reached";
    case nlopt::MAXEVAL_REACHED:
      return "maxeval reached";
    case nlopt::MAXTIME_REACHED:
      return "maxtime reached";
    case nlopt::FAILURE:
      return "failure";
    case nlopt::INVALID_ARGS:
      return "invalid arguments";
    case nlopt::OUT_OF_MEMORY:
      return "out of memory";
    case nlopt::ROUNDOFF_LIMITED:
      return "roundoff limited";
    case nlopt::FORCED_STOP:
      return "forced stop";
    default:
      return "nlopt code " + std::to_string(static_cast<int>(r));
  }
}

}  // namespace

OptimizerResult minimize(Algorithm algorithm, const Objective& f, const Eigen::VectorXd& x0,
                         const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                         const OptimizerOptions& options) {
  const auto n = static_cast<unsigned>(x0.size());
  if (n == 0 || lower.size() != x0.size() || upper.size() != x0.size()) {
    throw UsageError("optimizer: x0, lower and upper must have the same positive size");
  }
  for (unsigned i = 0; i < n; ++i) {
    if (!(lower[i] < upper[i]) || !(x0[i] >= lower[i] && x0[i] <= upper[i])) {
      std::ostringstream msg;
      msg << "optimizer: coordinate " << i
          << " needs lower < upper and x0 inside, got lower=" << lower[i] << " x0=" << x0[i]
          << " upper=" << upper[i];
      throw UsageError(msg.str());
    }
  }
  if (options.max_evaluations < 1 || !(options.relative_tolerance > 0.0)) {
    throw UsageError("optimizer: max_evaluations must be >= 1 and relative_tolerance > 0");
  }
  nlopt::opt opt(algorithm == Algorithm::lbfgs ? nlopt::LD_LBFGS : nlopt::GN_DIRECT_L, n);
  opt.set_lower_bounds(std::vector<double>(lower.data(), lower.data() + n));
  opt.set_upper_bounds(std::vector<double>(upper.data(), upper.data() + n));
  opt.set_maxeval(options.max_evaluations);
  opt.set_xtol_rel(options.relative_tolerance);
  opt.set_ftol_rel(options.relative_tolerance);
  Context ctx{&f, 0, {}, {}, {}};
  opt.set_min_objective(trampoline, &ctx);

  std::vector<double> x(x0.data(), x0.data() + n);
  OptimizerResult out;
  double value = HUGE_VAL;
  try {
    const nlopt::result r = opt.optimize(x, value);
    out.nlopt_code = static_cast<int>(r);
    out.status = describe(r);
  } catch (const nlopt::roundoff_limited&) {
    // L-BFGS often stops here at a good point: report it, and keep the best point NLopt holds.
    out.nlopt_code = static_cast<int>(nlopt::ROUNDOFF_LIMITED);
    out.status = "roundoff limited";
    value = opt.last_optimum_value();
  } catch (const nlopt::forced_stop&) {
    out.nlopt_code = static_cast<int>(nlopt::FORCED_STOP);
    out.status = ctx.error.empty() ? "forced stop" : "failure: objective threw: " + ctx.error;
  } catch (const std::exception& e) {
    out.nlopt_code = static_cast<int>(nlopt::FAILURE);
    out.status = std::string("failure: ") + e.what();
  }
  out.x = Eigen::Map<const Eigen::VectorXd>(x.data(), n);
  out.value = value;
  out.evaluations = ctx.evaluations;
  return out;
}

}  // namespace maxinfo::gp
