// The UsageError message a call throws, for tests of the refusal wording of core's readers.
#pragma once

#include <functional>
#include <string>

#include "maxinfo/core/error.hpp"

namespace maxinfo::core::testing {

/// What f throws as a UsageError, or "(no error)".
inline std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const UsageError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace maxinfo::core::testing
