// One reader for typed, range-checked options (a registry entry's block, a command's keys, the
// config's own ranges through Config::get_integer): every refusal is a UsageError
// "config key 'KEY': expected WHAT, got 'VALUE'" naming the full dotted key, the message
// core::Config gives for a value of the wrong type, so every module reports bad values alike.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "maxinfo/core/schedule.hpp"
#include "maxinfo/core/temperature.hpp"

namespace maxinfo::core {

/// Reads the options of one map (e.g. the config's `policy.eps-maxinfo`); `where` is its dotted
/// key, which every message names in front of the option's key.
class OptionsReader {
 public:
  /// node: the options map (may be undefined: every option then reads as missing).
  OptionsReader(YAML::Node node, std::string where);
  /// where + "." + key, the option's full name in messages.
  std::string dotted(const std::string& key) const;
  /// The option's raw value (undefined when absent).
  YAML::Node node(const std::string& key) const { return node_[key]; }
  /// Whether the option is present and not null (~).
  bool has(const std::string& key) const;
  /// Whether the option is the scalar word (a keyword such as auto, same, srinivas).
  bool is(const std::string& key, const std::string& word) const;
  /// A finite number satisfying ok; otherwise "config key 'KEY': expected WHAT, got 'V'".
  double number(const std::string& key, const std::function<bool(double)>& ok = {},
                const std::string& what = "a number") const;
  /// A finite number > 0.
  double positive(const std::string& key) const;
  /// A decimal integer in [lo, hi] ("a positive integer", "a non-negative integer" or "an integer
  /// >= lo" when hi is the largest int64).
  std::int64_t integer(const std::string& key, std::int64_t lo,
                       std::int64_t hi = std::numeric_limits<std::int64_t>::max()) const;
  /// A plain decimal integer in [0, 2^64 - 1] (a seed), refused in core::Config's words.
  std::uint64_t unsigned_integer(const std::string& key) const;
  /// A scalar, as its text ("expected a string" otherwise).
  std::string text(const std::string& key) const;
  /// true or false.
  bool flag(const std::string& key) const;
  /// A non-empty list of positive integers (e.g. layer widths), refused as "expected WHAT".
  std::vector<std::int64_t> positive_integers(const std::string& key,
                                              const std::string& what) const;
  /// A schedule (core::make_schedule); a missing or null option uses the YAML `fallback` when
  /// one is given. Its errors are prefixed "config key 'KEY': ".
  std::shared_ptr<const Schedule> schedule(const std::string& key,
                                           const char* fallback = nullptr) const;
  /// A schedule of probabilities (core::make_probability_schedule), with the same fallback.
  std::shared_ptr<const Schedule> probability_schedule(const std::string& key,
                                                       const char* fallback = nullptr) const;
  /// Dual-descent settings (core::dual_temperature_options), refusals naming KEY.FIELD.
  DualTemperatureOptions tuner(const std::string& key) const;
  /// Throws "config key 'KEY': expected WHAT, got 'V'" for this option.
  [[noreturn]] void refuse(const std::string& key, const std::string& what) const;

 private:
  YAML::Node with_fallback(const std::string& key, const char* fallback) const;

  YAML::Node node_;
  std::string where_;
};

}  // namespace maxinfo::core
