// `maxinfo gp`'s settings and the one declaration of its config keys (a core::OptionSchema): the
// parse, the defaults and `maxinfo list keys gp` come from gp_options().
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "maxinfo/core/option_schema.hpp"
#include "maxinfo/gp/kernel.hpp"

namespace maxinfo::experiments {

// The most points a fit takes: its n x n kernel matrix and Cholesky factor, 16 n² bytes.
inline constexpr std::int64_t kMaxGpPoints = 20000;

// One run's settings: every key of its config, parsed by gp_options().
struct GpSettings {
  std::uint64_t seed = 0;
  std::string data;            // CSV file; "" = the built-in synthetic 1-D data set
  std::vector<std::string> x;  // input columns (with data); [] = every column except y
  std::string y = "y";         // target column (with data)
  gp::KernelType kernel = gp::KernelType::matern52;
  bool fit_noise = true;            // false holds the noise variance at noise_init * var(y)
  double noise_init = 0.1;          // initial noise variance as a fraction of var(y), > 0
  int restarts = 5;                 // random L-BFGS starts beside the initial guess, in [0, 1000]
  int max_evaluations = 200;        // per L-BFGS start, in [1, 10^6]
  std::int64_t grid_points = 0;     // per axis of the prediction grid; 0 = automatic, else >= 2
  std::int64_t synthetic_n = 60;    // points of the built-in data set, in [2, kMaxGpPoints]
  double synthetic_noise_sd = 0.2;  // its observation noise sd, >= 0
  bool builtin() const { return data.empty(); }
};

/// Every key `maxinfo gp` accepts, declared once: the parse, the defaults (config.yaml keeps its
/// block layout) and `maxinfo list keys gp` come from it. synthetic.* are read only without data.
const core::OptionSchema<GpSettings>& gp_options();

}  // namespace maxinfo::experiments
