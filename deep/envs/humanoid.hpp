#pragma once

// dm_control's humanoid tasks on our own MJCF (deep/assets/humanoid.xml); see docs/theory.md §5.8.

#include <vector>

#include "maxinfo/deep/envs/registry.hpp"

namespace maxinfo::deep {

// The registry entries of the humanoid tasks (registry.cpp adds them to the built-in tasks).
std::vector<EnvironmentEntry> humanoid_entries();

}  // namespace maxinfo::deep
