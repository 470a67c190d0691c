#include "core/ziggurat.hpp"

#include <array>
#include <cmath>

#include "core/error.hpp"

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
        a = -std::log(open_uniform01(rng)) / kTail;
        b = -std::log(open_uniform01(rng));
      } while (2.0 * b < a * a);
      return u < 0.0 ? -(kTail + a) : kTail + a;
    }
    // the wedge between x[i+1] and x[i]: accept under the curve
    const double x = u * t.x[i];
    const double y = t.f[i] + uniform01(rng) * (t.f[i + 1] - t.f[i]);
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

// Marsaglia and Tsang's method for shape s = d + 1/3 >= 1 with c = 1/sqrt(9d), as
// core::standard_gamma draws it (the same draws in the same order, the same values). With
// e = c x, the exact test log u < x²/2 + d(1 − v + log v) reads log u < d h(e) with
// h(e) = 3 (log(1 + e) − e + e²/2 − e³/3) = −(3/4) e⁴ + (3/5) e⁵ − …, and h(e) ≥ −(3/4) e⁴ for
// e ≥ 0, ≥ −(3/4) e⁴ (1 + 2|e|) for −1/2 ≤ e < 0 (the series' tail). As log u ≤ u − 1,
// u < 1 + d h(e)'s lower bound accepts only what the exact test accepts; the bound, about
// x⁴ / (108 d), is tighter than the classic squeeze 1 − 0.0331 x⁴ (kept for e < −1/2), so the logs
// are needed for about 0.03/d of the candidates instead of 10%.
[[gnu::always_inline]] inline double gamma_draw(Rng& rng, const ZigguratTables& t,
                                                const GammaShape& s) {
  const double boost = s.boost > 0.0 ? open_unit_draw(rng) : 1.0;  // drawn first, as in rng.cpp
  const double d = s.d, c = s.c;
  for (;;) {
    double x, v;
    do {
      x = ziggurat_draw(rng, t);
      v = 1.0 + c * x;
    } while (v <= 0.0);
    // e = c x, read off v: a second c * x would stop the compiler fusing v = 1 + c x into one
    // fma as in rng.cpp, and the draws would differ from standard_gamma_ziggurat's in the last bit
    const double e = v - 1.0, e2 = e * e;
    v = v * v * v;
    const double u = unit_draw(rng);
    // Branch-free (e's sign is a coin flip for the branch predictor): 1 + |e| − e is 1 − 2e for
    // e < 0 and 1 otherwise; the mask drops the bound below e = −1/2, where it does not hold.
    const double tight = 1.0 - 0.75 * d * e2 * e2 * (1.0 + std::abs(e) - e);
    const double squeeze =
        std::max(1.0 - 0.0331 * x * x * x * x, static_cast<double>(e >= -0.5) * tight);
    if (u < squeeze || (u > 0.0 && std::log(u) < 0.5 * x * x + d * (1.0 - v + std::log(v)))) {
      return s.boost > 0.0 ? d * v * std::pow(boost, s.boost) : d * v;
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
  return gamma_draw(rng, tables(), shape);
}

BetaShape beta_shape(double a, double b) {
  return {gamma_shape(a), gamma_shape(b)};
}

void beta_variates_ziggurat(Rng& rng, std::span<const BetaShape> shapes, std::span<double> out) {
  if (shapes.size() != out.size()) fail("beta_variates_ziggurat: shapes and out differ in size");
  const ZigguratTables& t = tables();
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    double x = gamma_draw(rng, t, shapes[k].a);
    double y = gamma_draw(rng, t, shapes[k].b);
    // Each gamma rounded on its own, as returned by standard_gamma_ziggurat: without this the
    // compiler may fuse a gamma's last product into x + y (an fma), one bit off.
    asm("" : "+x"(x), "+x"(y));
    out[k] = x / (x + y);
  }
}

}  // namespace maxinfo::core
