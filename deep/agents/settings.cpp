#include "maxinfo/deep/agents/settings.hpp"

#include <cmath>

#include "maxinfo/core/config.hpp"
#include "maxinfo/core/error.hpp"

namespace maxinfo::deep {
namespace {

[[noreturn]] void refuse(const std::string& dotted, const YAML::Node& v, const std::string& what) {
  usage_fail(dotted + " = " + core::describe_yaml(v) + ": expected " + what);
}

}  // namespace

double read_number(const YAML::Node& node, const std::string& key, const std::string& dotted,
                   const std::function<bool(double)>& ok, const std::string& what) {
  const YAML::Node v = node[key];
  double x = NAN;
  try {
    x = v.as<double>();
  } catch (const YAML::Exception&) {
    refuse(dotted, v, what);
  }
  if (!std::isfinite(x) || !ok(x)) refuse(dotted, v, what);
  return x;
}

double read_positive(const YAML::Node& node, const std::string& key, const std::string& dotted) {
  return read_number(
      node, key, dotted, [](double x) { return x > 0; }, "a number > 0");
}

std::int64_t read_integer(const YAML::Node& node, const std::string& key, const std::string& dotted,
                          std::int64_t min) {
  const YAML::Node v = node[key];
  const std::string what = "an integer >= " + std::to_string(min);
  std::int64_t x = 0;
  try {
    x = v.as<std::int64_t>();
  } catch (const YAML::Exception&) {
    refuse(dotted, v, what);
  }
  if (x < min) refuse(dotted, v, what);
  return x;
}

bool read_bool(const YAML::Node& node, const std::string& key, const std::string& dotted) {
  const YAML::Node v = node[key];
  try {
    return v.as<bool>();
  } catch (const YAML::Exception&) {
    refuse(dotted, v, "true or false");
  }
}

std::vector<std::int64_t> read_widths(const YAML::Node& node, const std::string& dotted) {
  const std::string key = dotted.substr(dotted.rfind('.') + 1);
  const YAML::Node v = node[key];
  const std::string what = "a list of positive layer widths, e.g. [256, 256]";
  if (!v.IsSequence() || v.size() == 0) refuse(dotted, v, what);
  std::vector<std::int64_t> widths;
  for (const YAML::Node& w : v) {
    std::int64_t x = 0;
    try {
      x = w.as<std::int64_t>();
    } catch (const YAML::Exception&) {
      refuse(dotted, v, what);
    }
    if (x <= 0) refuse(dotted, v, what);
    widths.push_back(x);
  }
  return widths;
}

}  // namespace maxinfo::deep
