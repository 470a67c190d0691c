#pragma once

// Standard normals two at a time, and the gamma and beta draws built on them, for loops that draw
// many (Thompson sampling's per-arm posteriors).

#include "core/rng.hpp"

namespace maxinfo::core {

// Standard normals by the polar method using both values of each accepted pair (standard_normal
// keeps one): half the uniforms and logarithms per value, for loops that draw many.
class NormalPairs {
 public:
  // The next standard normal; deterministic given the engine's state and this object's.
  double next(Rng& rng);

 private:
  double spare_ = 0.0;
  bool has_spare_ = false;
};

// standard_gamma with its normals drawn from normals.
double standard_gamma(Rng& rng, double shape, NormalPairs& normals);

// beta_variate with its normals drawn from normals.
double beta_variate(Rng& rng, double a, double b, NormalPairs& normals);

}  // namespace maxinfo::core
