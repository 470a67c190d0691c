#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <random>

namespace maxinfo::core {

// The one engine type everywhere: its output sequence is fixed by the C++ standard.
using Rng = std::mt19937_64;

// Readable stream ids for the purpose of a stream (pass through stream_id()).
enum class StreamPurpose : std::uint64_t { problem = 1, noise = 2, policy = 3, init = 4, eval = 5 };

// The numeric id of a purpose, for use in derive_seed's id list.
constexpr std::uint64_t stream_id(StreamPurpose p) {
  return static_cast<std::uint64_t>(p);
}

// One splitmix64 step: a bijective 64-bit mix, the building block of derive_seed.
std::uint64_t splitmix64(std::uint64_t x);

// A seed for the stream named by stream_ids under master; order-sensitive, so that
// (replicate, policy, purpose) tuples give independent streams whatever the thread order.
// Contract: a stream's draws depend only on (master, stream_ids), never on which thread or in
// which order it is drawn; every run's results rest on this (Rng.DeriveSeedIsDeterministic,
// Rng.DeriveSeedIsOrderAndLengthSensitive, Rng.ParallelStreamsMatchAcrossThreadCounts).
std::uint64_t derive_seed(std::uint64_t master, std::initializer_list<std::uint64_t> stream_ids);

// An engine seeded with derive_seed(master, stream_ids).
Rng make_rng(std::uint64_t master, std::initializer_list<std::uint64_t> stream_ids);

// Uniform on [0, 1) with 53 random bits; our own so results match across standard libraries.
double uniform01(Rng& rng);

// Uniform strictly inside (0, 1) (53 bits, shifted by half a step), safe to take the log of.
double open_uniform01(Rng& rng);

// Standard normal by the Marsaglia polar method (no trigonometry; one value per call).
double standard_normal(Rng& rng);

// Uniform integer in [0, n) without modulo bias; n must be positive.
std::size_t uniform_index(Rng& rng, std::size_t n);

// Standard Gumbel(0, 1) by inversion of a uniform strictly inside (0, 1).
double standard_gumbel(Rng& rng);

// Gamma(shape, 1) by Marsaglia and Tsang (2000); shape > 0 (shape < 1 via the u^(1/shape) boost).
double standard_gamma(Rng& rng, double shape);

// Beta(a, b) as G_a / (G_a + G_b) with independent gammas; a, b > 0.
double beta_variate(Rng& rng, double a, double b);

}  // namespace maxinfo::core
