#pragma once

// Standard normals by the ziggurat method, and the gamma and beta draws built on them, for loops
// that draw many (Thompson sampling's per-arm posteriors draw two gammas per arm per step).

#include "core/rng.hpp"

namespace maxinfo::core {

// Standard normal by Marsaglia and Tsang's ziggurat (2000) with 256 layers: about 99% of values
// cost one 64-bit draw, a table lookup and a comparison (the polar method needs two uniforms, a
// log, a sqrt and a division per value).
double ziggurat_normal(Rng& rng);

// Gamma(shape, 1) as standard_gamma, with ziggurat normals; shape > 0.
double standard_gamma_ziggurat(Rng& rng, double shape);

// Beta(a, b) as G_a / (G_a + G_b) from standard_gamma_ziggurat; a, b > 0.
double beta_variate_ziggurat(Rng& rng, double a, double b);

}  // namespace maxinfo::core
