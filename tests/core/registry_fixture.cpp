#include "registry_fixture.hpp"

namespace maxinfo::testing {

core::Registry<SampleEntry>& sample_registry() {
  static core::Registry<SampleEntry> r(
      "sample", [](const SampleEntry& e) -> const std::string& { return e.name; },
      {{.name = "alpha", .value = 1}, {.name = "beta", .value = 2}});
  return r;
}

bool register_sample(SampleEntry entry) {
  sample_registry().add(std::move(entry));
  return true;
}

}  // namespace maxinfo::testing
