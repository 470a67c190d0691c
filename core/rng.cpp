#include "maxinfo/core/rng.hpp"

#include <cmath>

#include "maxinfo/core/error.hpp"

namespace maxinfo::core {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

std::uint64_t derive_seed(std::uint64_t master, std::initializer_list<std::uint64_t> stream_ids) {
  // Each id is mixed on its own before it is folded in, and the fold is itself mixed, so the
  // result depends on the ids, their order and their number.
  std::uint64_t h = splitmix64(master);
  for (std::uint64_t id : stream_ids) h = splitmix64(h ^ splitmix64(id));
  return h;
}

Rng make_rng(std::uint64_t master, std::initializer_list<std::uint64_t> stream_ids) {
  return Rng(derive_seed(master, stream_ids));
}

double uniform01(Rng& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

double open_uniform01(Rng& rng) {
  return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
}

double standard_normal(Rng& rng) {
  for (;;) {
    const double u = 2.0 * uniform01(rng) - 1.0;
    const double v = 2.0 * uniform01(rng) - 1.0;
    const double s = u * u + v * v;
    if (s > 0.0 && s < 1.0) return u * std::sqrt(-2.0 * std::log(s) / s);
  }
}

std::size_t uniform_index(Rng& rng, std::size_t n) {
  if (n == 0) fail("uniform_index: n must be positive, got 0");
  const std::uint64_t range = n;
  // Reject the lowest (2^64 mod n) values so every residue is equally likely.
  const std::uint64_t threshold = (0 - range) % range;
  for (;;) {
    const std::uint64_t r = rng();
    if (r >= threshold) return static_cast<std::size_t>(r % range);
  }
}

double standard_gumbel(Rng& rng) {
  const double u = open_uniform01(rng);
  return -std::log(-std::log(u));
}

double standard_gamma(Rng& rng, double shape) {
  if (!(shape > 0.0) || !std::isfinite(shape)) {
    throw Error("standard_gamma: shape must be positive and finite");
  }
  if (shape < 1.0) {
    // Gamma(a) = Gamma(a + 1) · U^(1/a): keeps the squeeze method's a >= 1 requirement. U is
    // uniform01 redrawn while 0 (tabular PSRL's draws depend on this exact sequence).
    double u;
    do u = uniform01(rng);
    while (u <= 0.0);
    return standard_gamma(rng, shape + 1.0) * std::pow(u, 1.0 / shape);
  }
  const double d = shape - 1.0 / 3.0, c = 1.0 / std::sqrt(9.0 * d);
  for (;;) {
    double x, v;
    do {
      x = standard_normal(rng);
      v = 1.0 + c * x;
    } while (v <= 0.0);
    v = v * v * v;
    const double u = uniform01(rng);
    if (u < 1.0 - 0.0331 * x * x * x * x) return d * v;
    if (u > 0.0 && std::log(u) < 0.5 * x * x + d * (1.0 - v + std::log(v))) return d * v;
  }
}

double beta_variate(Rng& rng, double a, double b) {
  const double x = standard_gamma(rng, a);
  const double y = standard_gamma(rng, b);
  return x / (x + y);
}

}  // namespace maxinfo::core
