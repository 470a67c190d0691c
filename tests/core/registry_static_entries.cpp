// One registration and nothing else, compiled into a static library twice (tests/core/
// CMakeLists.txt): with REGISTRY_ENTRY_NAME "linked-whole" into a library test_core links whole
// (WHOLE_ARCHIVE), and with "linked-plainly" into one it links as usual, where the linker drops
// this object file and its registration with it, since nothing references it.
#include "registry_fixture.hpp"

namespace {
const bool registered =
    maxinfo::testing::register_sample({.name = REGISTRY_ENTRY_NAME, .value = 7});
}  // namespace
