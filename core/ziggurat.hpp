#pragma once

// Standard normals by the ziggurat method, and the gamma and beta draws built on them, for loops
// that draw many (Thompson sampling's per-arm posteriors draw two gammas per arm per step).

#include <cstddef>
#include <span>

#include "maxinfo/core/rng.hpp"

namespace maxinfo::core {

// Standard normal by Marsaglia and Tsang's ziggurat (2000) with 256 layers: about 99% of values
// cost one 64-bit draw, a table lookup and a comparison (the polar method needs two uniforms, a
// log, a sqrt and a division per value).
double ziggurat_normal(Rng& rng);

// out[i] = ziggurat_normal(rng) for i = 0, 1, ... in order (the same draws), in one inlined loop.
void ziggurat_normals(Rng& rng, std::span<double> out);

// Gamma(shape, 1) by Marsaglia and Tsang's squeeze (as standard_gamma) with one 64-bit draw per
// candidate: its bits 0–7 and 16–63 are a ziggurat normal (layer, and u with 48 bits), bits 8–15
// the squeeze uniform's leading byte, whose other 45 bits are drawn only when that byte alone
// cannot decide (about 1% of candidates for large shapes); shape > 0 (else throws core::Error).
double standard_gamma_ziggurat(Rng& rng, double shape);

// Beta(a, b) as G_a / (G_a + G_b) from standard_gamma_ziggurat; a, b > 0.
double beta_variate_ziggurat(Rng& rng, double a, double b);

// The constants of Marsaglia and Tsang's squeeze for one gamma shape, computed once (a sqrt and a
// division) for loops that draw the same shape many times: d = s − 1/3 and c = 1/sqrt(9d) for
// s = shape, or s = shape + 1 with boost = 1/shape when shape < 1 (Gamma(a) = Gamma(a + 1) ·
// U^(1/a)); boost = 0 otherwise.
struct GammaShape {
  double d = 0.0, c = 0.0, boost = 0.0;  // built by gamma_shape()
};

// The constants of Gamma(shape, 1); shape > 0 and finite (else throws core::Error).
GammaShape gamma_shape(double shape);

// Gamma(shape, 1) from its constants: the same draws, consumed in the same order, as
// standard_gamma_ziggurat(rng, shape).
double standard_gamma_ziggurat(Rng& rng, const GammaShape& shape);

// The constants of Beta(a, b) = G_a / (G_a + G_b).
struct BetaShape {
  // The constants of G_a and of G_b.
  GammaShape a, b;
};
// The constants of Beta(a, b); a, b > 0 and finite (else throws core::Error).
BetaShape beta_shape(double a, double b);

// out[i] = beta_variate_ziggurat(rng, a_i, b_i) for the shapes' (a_i, b_i), i = 0, 1, ... in
// order (the same draws), in one inlined loop; out.size() == shapes.size().
void beta_variates_ziggurat(Rng& rng, std::span<const BetaShape> shapes, std::span<double> out);

}  // namespace maxinfo::core
