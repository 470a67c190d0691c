#pragma once

// dm_control's quadruped tasks on our own MJCF (deep/assets/quadruped.xml); see docs/theory.md §5.8.

#include <vector>

#include "maxinfo/deep/envs/registry.hpp"

namespace maxinfo::deep {

// The registry entries of the quadruped tasks (registry.cpp adds them to the built-in tasks).
std::vector<EnvironmentEntry> quadruped_entries();

}  // namespace maxinfo::deep
