#include "core/rng.hpp"

#include <cmath>

#include "core/error.hpp"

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
  const double u = (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
  return -std::log(-std::log(u));
}

}  // namespace maxinfo::core
