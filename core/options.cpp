#include "maxinfo/core/options.hpp"

#include <cmath>
#include <utility>

#include "maxinfo/core/config.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"

namespace maxinfo::core {

OptionsReader::OptionsReader(YAML::Node node, std::string where)
    : node_(std::move(node)), where_(std::move(where)) {}

std::string OptionsReader::dotted(const std::string& key) const {
  return where_.empty() ? key : where_ + "." + key;
}

bool OptionsReader::has(const std::string& key) const {
  const YAML::Node n = node_[key];
  return n.IsDefined() && !n.IsNull();
}

bool OptionsReader::is(const std::string& key, const std::string& word) const {
  const YAML::Node n = node_[key];
  return n.IsDefined() && n.IsScalar() && n.Scalar() == word;
}

void OptionsReader::refuse(const std::string& key, const std::string& what) const {
  usage_fail("config key '" + dotted(key) + "': expected " + what + ", got " +
             describe_yaml(node_[key]));
}

double OptionsReader::number(const std::string& key, const std::function<bool(double)>& ok,
                             const std::string& what) const {
  const YAML::Node v = node_[key];
  double x = NAN;
  try {
    if (!v.IsDefined() || !v.IsScalar()) refuse(key, what);
    x = v.as<double>();
  } catch (const YAML::Exception&) {
    refuse(key, what);
  }
  if (!std::isfinite(x) || (ok && !ok(x))) refuse(key, what);
  return x;
}

double OptionsReader::positive(const std::string& key) const {
  return number(
      key, [](double x) { return x > 0; }, "a number > 0");
}

std::int64_t OptionsReader::integer(const std::string& key, std::int64_t lo,
                                    std::int64_t hi) const {
  constexpr std::int64_t max = std::numeric_limits<std::int64_t>::max();
  const std::string what =
      hi == max && lo == 1   ? "a positive integer"
      : hi == max && lo == 0 ? "a non-negative integer"
      : hi == max            ? "an integer >= " + std::to_string(lo)
                  : "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  const YAML::Node v = node_[key];
  const bool scalar = v.IsDefined() && v.IsScalar();
  // Not yaml-cpp's as<>: the text must be a plain decimal integer (no 0x, no 010, no 1e3).
  if (scalar && is_non_decimal_integer(v.Scalar())) refuse(key, what + kPlainDecimalNote);
  const auto x = scalar ? parse_int64(v.Scalar()) : std::nullopt;
  if (!x || *x < lo || *x > hi) refuse(key, what);
  return *x;
}

std::uint64_t OptionsReader::unsigned_integer(const std::string& key) const {
  const std::string what =
      "an integer in [0, " + std::to_string(std::numeric_limits<std::uint64_t>::max()) + "]";
  const YAML::Node v = node_[key];
  const bool scalar = v.IsDefined() && v.IsScalar();
  if (scalar && is_non_decimal_integer(v.Scalar())) refuse(key, what + kPlainDecimalNote);
  const auto x = scalar ? parse_uint64(v.Scalar()) : std::nullopt;
  if (!x) refuse(key, what);
  return *x;
}

std::string OptionsReader::text(const std::string& key) const {
  const YAML::Node v = node_[key];
  if (!v.IsDefined() || !v.IsScalar()) refuse(key, "a string");
  return v.Scalar();
}

bool OptionsReader::flag(const std::string& key) const {
  try {
    const YAML::Node v = node_[key];
    if (!v.IsDefined() || !v.IsScalar()) refuse(key, "true or false");
    return v.as<bool>();
  } catch (const YAML::Exception&) {
    refuse(key, "true or false");
  }
}

std::vector<std::int64_t> OptionsReader::positive_integers(const std::string& key,
                                                           const std::string& what) const {
  const YAML::Node v = node_[key];
  if (!v.IsDefined() || !v.IsSequence() || v.size() == 0) refuse(key, what);
  std::vector<std::int64_t> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const YAML::Node w = v[i];
    // Not yaml-cpp's as<>, which reads [010] as 8 and [0x10] as 16.
    if (w.IsScalar() && is_non_decimal_integer(w.Scalar())) {
      usage_fail("config key '" + dotted(key) + "[" + std::to_string(i) +
                 "]': expected a positive integer" + kPlainDecimalNote + ", got " +
                 describe_yaml(w));
    }
    const auto x = w.IsScalar() ? parse_int64(w.Scalar()) : std::nullopt;
    if (!x || *x <= 0) refuse(key, what);
    out.push_back(*x);
  }
  return out;
}

YAML::Node OptionsReader::with_fallback(const std::string& key, const char* fallback) const {
  const YAML::Node n = node_[key];
  if (fallback != nullptr && (!n.IsDefined() || n.IsNull())) return YAML::Load(fallback);
  return n;
}

std::shared_ptr<const Schedule> OptionsReader::schedule(const std::string& key,
                                                        const char* fallback) const {
  return make_schedule(with_fallback(key, fallback), dotted(key));
}

std::shared_ptr<const Schedule> OptionsReader::probability_schedule(const std::string& key,
                                                                    const char* fallback) const {
  return make_probability_schedule(with_fallback(key, fallback), dotted(key));
}

DualTemperatureOptions OptionsReader::tuner(const std::string& key) const {
  return dual_temperature_options(node_[key], dotted(key));
}

}  // namespace maxinfo::core
