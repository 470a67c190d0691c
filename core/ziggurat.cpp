#include "core/ziggurat.hpp"

#include <array>
#include <cmath>

namespace maxinfo::core {
namespace {

constexpr int kLayers = 256;
// The tail start r and the common layer area v of the 256-layer ziggurat for exp(−x²/2): the
// recurrence below closes at the top (x₂₅₆ = 0) for exactly this r.
constexpr double kTail = 3.6541528853610088;
constexpr double kArea = 4.928673233974655e-3;

struct ZigguratTables {
  std::array<double, kLayers + 1> x{};        // layer edges, decreasing; x[0] = v / f(r), x[1] = r
  std::array<double, kLayers + 1> f{};        // f(x[i]) = exp(−x[i]²/2)
  std::array<double, kLayers> inner_ratio{};  // x[i+1] / x[i]: |u| below it is surely inside
};

ZigguratTables build_tables() {
  ZigguratTables t;
  const auto f = [](double x) { return std::exp(-0.5 * x * x); };
  t.x[0] = kArea / f(kTail);
  t.x[1] = kTail;
  for (int i = 1; i < kLayers - 1; ++i)
    t.x[i + 1] = std::sqrt(-2.0 * std::log(kArea / t.x[i] + f(t.x[i])));
  t.x[kLayers] = 0.0;
  for (int i = 0; i <= kLayers; ++i) t.f[i] = f(t.x[i]);
  for (int i = 0; i < kLayers; ++i) t.inner_ratio[i] = t.x[i + 1] / t.x[i];
  return t;
}

// Built once, read-only afterwards (thread-safe static initialisation).
const ZigguratTables& tables() {
  static const ZigguratTables t = build_tables();
  return t;
}

}  // namespace

double ziggurat_normal(Rng& rng) {
  const ZigguratTables& t = tables();
  for (;;) {
    const std::uint64_t bits = rng();
    const int i = static_cast<int>(bits & 0xFF);  // the layer, from bits the uniform does not use
    const double u = 2.0 * (static_cast<double>(bits >> 11) * 0x1.0p-53) - 1.0;  // [−1, 1)
    if (std::abs(u) < t.inner_ratio[static_cast<std::size_t>(i)])
      return u * t.x[static_cast<std::size_t>(i)];
    if (i == 0) {
      // the base layer beyond r: Marsaglia's exponential rejection sampler for the normal tail
      double a, b;
      do {
        a = -std::log(open_uniform01(rng)) / kTail;
        b = -std::log(open_uniform01(rng));
      } while (2.0 * b < a * a);
      return u < 0.0 ? -(kTail + a) : kTail + a;
    }
    // the wedge between x[i+1] and x[i]: accept under the curve
    const double x = u * t.x[static_cast<std::size_t>(i)];
    const double y =
        t.f[static_cast<std::size_t>(i)] +
        uniform01(rng) * (t.f[static_cast<std::size_t>(i + 1)] - t.f[static_cast<std::size_t>(i)]);
    if (y < std::exp(-0.5 * x * x)) return x;
  }
}

}  // namespace maxinfo::core
