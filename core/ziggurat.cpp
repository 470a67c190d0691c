#include "maxinfo/core/ziggurat.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>

#include "maxinfo/core/error.hpp"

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

namespace {

// uniform01 and open_uniform01 (core/rng.cpp), inlined into the loops below.
inline double unit_draw(Rng& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}
inline double open_unit_draw(Rng& rng) {
  return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
}

// What ziggurat_normal does after a draw (layer i, u in [−1, 1)) that fell outside the layer's
// inner rectangle: the tail or the wedge test, then fresh draws until one is accepted. Rare
// (about 1% of draws), so kept out of line.
[[gnu::noinline]] double ziggurat_rest(Rng& rng, const ZigguratTables& t, std::size_t i, double u) {
  for (;;) {
    if (i == 0) {
      // the base layer beyond r: Marsaglia's exponential rejection sampler for the normal tail
      double a, b;
      do {
        a = -std::log(open_unit_draw(rng)) / kTail;
        b = -std::log(open_unit_draw(rng));
      } while (2.0 * b < a * a);
      return u < 0.0 ? -(kTail + a) : kTail + a;
    }
    // the wedge between x[i+1] and x[i]: accept under the curve
    const double x = u * t.x[i];
    const double y = t.f[i] + unit_draw(rng) * (t.f[i + 1] - t.f[i]);
    if (y < std::exp(-0.5 * x * x)) return x;
    const std::uint64_t bits = rng();
    i = static_cast<std::size_t>(bits & 0xFF);
    u = 2.0 * (static_cast<double>(bits >> 11) * 0x1.0p-53) - 1.0;
    if (std::abs(u) < t.inner_ratio[i]) return u * t.x[i];
  }
}

// ziggurat_normal with the tables at hand: one draw, a lookup and a comparison on the fast path.
[[gnu::always_inline]] inline double ziggurat_draw(Rng& rng, const ZigguratTables& t) {
  const std::uint64_t bits = rng();
  const auto i = static_cast<std::size_t>(bits & 0xFF);  // the layer, from bits u does not use
  const double u = 2.0 * (static_cast<double>(bits >> 11) * 0x1.0p-53) - 1.0;  // [−1, 1)
  if (std::abs(u) < t.inner_ratio[i]) return u * t.x[i];
  return ziggurat_rest(rng, t, i, u);
}

// Marsaglia and Tsang's method for shape s = d + 1/3 >= 1 with c = 1/sqrt(9d), one 64-bit word
// per candidate: bits 0–7 the ziggurat layer, 16–63 its u in [−1, 1) (48 bits), and 8–15 the
// leading byte of the squeeze uniform u₂, whose other 45 bits are drawn only when the byte cannot
// decide. With e = c x, the exact test log u₂ < x²/2 + d(1 − v + log v) reads log u₂ < d h(e)
// with h(e) = 3 (log(1 + e) − e + e²/2 − e³/3) = −(3/4) e⁴ + (3/5) e⁵ − …, and h(e) ≥ −(3/4) e⁴
// for e ≥ 0, ≥ −(3/4) e⁴ (1 + 2|e|) for −1/2 ≤ e < 0 (the series' tail). As log u₂ ≤ u₂ − 1,
// u₂ < 1 + d h(e)'s lower bound accepts only what the exact test accepts; the bound, about
// x⁴ / (108 d), is tighter than the classic squeeze 1 − 0.0331 x⁴ (kept for e < −1/2), so the logs
// are needed for about 0.03/d of the candidates instead of 10%.

// The squeeze bound at x (e = c x), branch-free: e's sign is a coin flip for the branch
// predictor; 1 + |e| − e is 1 − 2e for e < 0 and 1 otherwise, and the mask drops the tight bound
// below e = −1/2, where it does not hold.
[[gnu::always_inline]] inline double squeeze_bound(double d, double x, double e) {
  const double e2 = e * e;
  const double tight = 1.0 - 0.75 * d * e2 * e2 * (1.0 + std::abs(e) - e);
  const double classic = 1.0 - 0.0331 * x * x * x * x;
  const double masked = e >= -0.5 ? tight : 0.0;
  return classic > masked ? classic : masked;
}

// One candidate's fast path, without branches on the data so that the one branch on its result
// is predictable (integers become doubles through the exponent bits): g = d v³, and whether the
// word alone accepts it (the ziggurat's inner rectangle, v > 0, and the squeeze's whole byte-cell
// [lead, lead + 1)/256 under the bound).
[[gnu::always_inline]] inline bool fast_candidate(std::uint64_t bits, const ZigguratTables& t,
                                                  double d, double c, double& g) {
  constexpr std::uint64_t kOne = 0x3FF0000000000000ULL;  // 1.0; OR-ing in mantissa bits: [1, 2)
  const std::size_t i = bits & 0xFF;
  const double cell_end = std::bit_cast<double>(kOne | ((bits & 0xFF00ULL) << 36)) - 0x1.fep-1;
  const double uz = 2.0 * std::bit_cast<double>(kOne | ((bits >> 16) << 4)) - 3.0;
  const double x = uz * t.x[i];
  const double v = 1.0 + c * x;
  const double e = v - 1.0;
  g = d * (v * v * v);
  return (std::abs(uz) < t.inner_ratio[i]) & (v > 0.0) & (cell_end <= squeeze_bound(d, x, e));
}

// Gamma(s) from the stream, its first word already drawn: the boost uniform (shape < 1) first,
// then candidates, each finished exactly when its fast path fails.
[[gnu::always_inline]] inline double gamma_from(Rng& rng, std::uint64_t first,
                                                const ZigguratTables& t, const GammaShape& s) {
  const double d = s.d, c = s.c;
  double boost = 1.0;
  std::uint64_t bits = first;
  if (s.boost > 0.0) {
    boost = (static_cast<double>(first >> 11) + 0.5) * 0x1.0p-53;
    bits = rng();
  }
  const auto boosted = [&](double g) { return s.boost > 0.0 ? g * std::pow(boost, s.boost) : g; };
  for (;; bits = rng()) {
    double g;
    if (fast_candidate(bits, t, d, c, g)) [[likely]]
      return boosted(g);
    const auto i = static_cast<std::size_t>(bits & 0xFF);
    const double lead = static_cast<double>((bits >> 8) & 0xFF);
    const double uz = static_cast<double>(bits >> 16) * 0x1.0p-47 - 1.0;  // = fast_candidate's
    const double x = std::abs(uz) < t.inner_ratio[i] ? uz * t.x[i] : ziggurat_rest(rng, t, i, uz);
    double v = 1.0 + c * x;
    if (v <= 0.0) continue;
    const double e = v - 1.0;
    const double squeeze = squeeze_bound(d, x, e);
    v = v * v * v;
    if ((lead + 1.0) * 0x1.0p-8 <= squeeze) return boosted(d * v);
    // the remaining 45 bits: lead + r is exact in a double, so u₂ is uniform on a 2⁻⁵³ grid
    const double u = (lead + static_cast<double>(rng() >> 19) * 0x1.0p-45) * 0x1.0p-8;
    if (u < squeeze || (u > 0.0 && std::log(u) < 0.5 * x * x + d * (1.0 - v + std::log(v)))) {
      return boosted(d * v);
    }
  }
}

}  // namespace

double ziggurat_normal(Rng& rng) {
  return ziggurat_draw(rng, tables());
}

void ziggurat_normals(Rng& rng, std::span<double> out) {
  const ZigguratTables& t = tables();
  for (double& z : out) z = ziggurat_draw(rng, t);
}

GammaShape gamma_shape(double shape) {
  if (!(shape > 0.0) || !std::isfinite(shape)) {
    throw Error("standard_gamma: shape must be positive and finite");
  }
  GammaShape s;
  if (shape < 1.0) {
    s.boost = 1.0 / shape;
    shape = shape + 1.0;
  }
  s.d = shape - 1.0 / 3.0;
  s.c = 1.0 / std::sqrt(9.0 * s.d);
  return s;
}

double standard_gamma_ziggurat(Rng& rng, const GammaShape& shape) {
  const std::uint64_t first = rng();
  return gamma_from(rng, first, tables(), shape);
}

double standard_gamma_ziggurat(Rng& rng, double shape) {
  return standard_gamma_ziggurat(rng, gamma_shape(shape));
}

double beta_variate_ziggurat(Rng& rng, double a, double b) {
  const BetaShape shape = beta_shape(a, b);
  double out = 0.0;
  beta_variates_ziggurat(rng, std::span<const BetaShape>(&shape, 1), std::span<double>(&out, 1));
  return out;
}

BetaShape beta_shape(double a, double b) {
  return {gamma_shape(a), gamma_shape(b)};
}

void beta_variates_ziggurat(Rng& rng, std::span<const BetaShape> shapes, std::span<double> out) {
  if (shapes.size() != out.size()) fail("beta_variates_ziggurat: shapes and out differ in size");
  const ZigguratTables& t = tables();
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    double x = gamma_from(rng, rng(), t, shapes[k].a);
    double y = gamma_from(rng, rng(), t, shapes[k].b);
    // Each gamma rounded on its own, as returned by standard_gamma_ziggurat: without this the
    // compiler may fuse a gamma's last product into x + y (an fma), one bit off.
    asm("" : "+x"(x), "+x"(y));
    out[k] = x / (x + y);
  }
}

}  // namespace maxinfo::core
