#include "maxinfo/deep/envs/humanoid.hpp"

namespace maxinfo::deep {

std::vector<EnvironmentEntry> humanoid_entries() {
  return {};
}

}  // namespace maxinfo::deep
