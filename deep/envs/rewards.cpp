#include "maxinfo/deep/envs/rewards.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/registry.hpp"

namespace maxinfo::deep {
namespace {

constexpr std::array<std::pair<Sigmoid, const char*>, 8> kSigmoids{{
    {Sigmoid::gaussian, "gaussian"},
    {Sigmoid::hyperbolic, "hyperbolic"},
    {Sigmoid::long_tail, "long_tail"},
    {Sigmoid::reciprocal, "reciprocal"},
    {Sigmoid::cosine, "cosine"},
    {Sigmoid::linear, "linear"},
    {Sigmoid::quadratic, "quadratic"},
    {Sigmoid::tanh_squared, "tanh_squared"},
}};

}  // namespace

Sigmoid sigmoid_from_name(std::string_view text) {
  std::vector<std::string> names;
  for (const auto& [s, n] : kSigmoids) {
    if (text == n) return s;
    names.emplace_back(n);
  }
  usage_fail(core::unknown_name_message("sigmoid", text, names));
}

std::string sigmoid_name(Sigmoid s) {
  for (const auto& [t, n] : kSigmoids) {
    if (t == s) return n;
  }
  fail("sigmoid_name: invalid Sigmoid value");
}

namespace {

// UsageError unless value_at_1 suits sigmoid s (checked even inside the bounds, as dm_control).
void check_value_at_1(double value_at_1, Sigmoid s) {
  // cosine, linear and quadratic reach 0 at finite distance, so they accept value_at_1 = 0
  const bool zero_ok = s == Sigmoid::cosine || s == Sigmoid::linear || s == Sigmoid::quadratic;
  const bool ok =
      zero_ok ? (value_at_1 >= 0.0 && value_at_1 < 1.0) : (value_at_1 > 0.0 && value_at_1 < 1.0);
  if (!ok) {
    usage_fail("value_at_margin = " + std::to_string(value_at_1) + " for sigmoid '" +
               sigmoid_name(s) + "': must be in " + (zero_ok ? "[0, 1)" : "(0, 1)"));
  }
}

}  // namespace

double sigmoid_value(double d, double value_at_1, Sigmoid s) {
  check_value_at_1(value_at_1, s);
  const double v = value_at_1;
  switch (s) {
    case Sigmoid::gaussian: {
      const double scale = std::sqrt(-2.0 * std::log(v));
      return std::exp(-0.5 * (d * scale) * (d * scale));
    }
    case Sigmoid::hyperbolic:
      return 1.0 / std::cosh(d * std::acosh(1.0 / v));
    case Sigmoid::long_tail: {
      const double scale = std::sqrt(1.0 / v - 1.0);
      return 1.0 / ((d * scale) * (d * scale) + 1.0);
    }
    case Sigmoid::reciprocal:
      return 1.0 / (std::abs(d) * (1.0 / v - 1.0) + 1.0);
    case Sigmoid::cosine: {
      const double x = d * std::acos(2.0 * v - 1.0) / std::numbers::pi;
      return std::abs(x) < 1.0 ? (1.0 + std::cos(std::numbers::pi * x)) / 2.0 : 0.0;
    }
    case Sigmoid::linear: {
      const double x = d * (1.0 - v);
      return std::abs(x) < 1.0 ? 1.0 - x : 0.0;
    }
    case Sigmoid::quadratic: {
      const double x = d * std::sqrt(1.0 - v);
      return std::abs(x) < 1.0 ? 1.0 - x * x : 0.0;
    }
    case Sigmoid::tanh_squared: {
      const double t = std::tanh(d * std::atanh(std::sqrt(1.0 - v)));
      return 1.0 - t * t;
    }
  }
  fail("sigmoid_value: invalid Sigmoid value");
}

double tolerance(double x, double lower, double upper, double margin, Sigmoid sigmoid,
                 double value_at_margin) {
  if (!(lower <= upper)) {
    usage_fail("tolerance: lower bound " + std::to_string(lower) + " exceeds upper bound " +
               std::to_string(upper));
  }
  if (!(margin >= 0.0)) {
    usage_fail("tolerance: margin = " + std::to_string(margin) + " must be >= 0");
  }
  if (margin == 0.0) return lower <= x && x <= upper ? 1.0 : 0.0;
  check_value_at_1(value_at_margin, sigmoid);
  if (lower <= x && x <= upper) return 1.0;
  const double distance = x < lower ? lower - x : x - upper;
  return sigmoid_value(distance / margin, value_at_margin, sigmoid);
}

}  // namespace maxinfo::deep
