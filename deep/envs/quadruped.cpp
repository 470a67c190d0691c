#include "maxinfo/deep/envs/quadruped.hpp"

namespace maxinfo::deep {

std::vector<EnvironmentEntry> quadruped_entries() {
  return {};
}

}  // namespace maxinfo::deep
