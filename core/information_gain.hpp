// Information-gain formulas shared by every module (docs/theory.md §1).
#pragma once

#include <cmath>

namespace maxinfo::core {

/// I(y; f) for one Gaussian observation: ½ log(1 + σ²/σ_n²), σ² the LATENT variance.
inline double gaussian_information_gain(double latent_variance, double noise_variance) {
  return 0.5 * std::log1p(latent_variance / noise_variance);
}

}  // namespace maxinfo::core
