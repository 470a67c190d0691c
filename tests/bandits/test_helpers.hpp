// Building bandit settings from config overrides, for the bandit tests.
#pragma once

#include <string>
#include <vector>

#include "maxinfo/bandits/runner.hpp"
#include "maxinfo/core/config.hpp"
#include "maxinfo/core/error.hpp"

namespace maxinfo::bandits::testing {

/// The default bandit config with each "key=value" override applied.
inline core::Config bandit_config(const std::vector<std::string>& sets) {
  core::Config cfg(bandit_defaults());
  for (const auto& s : sets) cfg.set(s);
  return cfg;
}

/// Validated settings from overrides of the default config.
inline BanditSettings settings_with(const std::vector<std::string>& sets) {
  return parse_bandit_settings(bandit_config(sets));
}

/// The UsageError message that parsing these overrides raises, or "(no error)".
inline std::string usage_message(const std::vector<std::string>& sets) {
  try {
    settings_with(sets);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace maxinfo::bandits::testing
