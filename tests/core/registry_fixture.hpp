#pragma once
// A registry of a test-only kind, shared by test_registry.cpp and the two static libraries of
// registry_static_entries.cpp (one linked whole, one plainly), to show how registration survives
// static linking.
#include <string>

#include "maxinfo/core/registry.hpp"

namespace maxinfo::testing {

// A test-only entry: a name and a number.
struct SampleEntry {
  std::string name;
  int value = 0;
};

// The registry of SampleEntry, built-ins "alpha" and "beta".
core::Registry<SampleEntry>& sample_registry();

// Adds entry to sample_registry(); true, so that a namespace-scope bool can hold the result.
bool register_sample(SampleEntry entry);

}  // namespace maxinfo::testing
