#include "maxinfo/core/error.hpp"

namespace maxinfo {

void fail(const std::string& msg) {
  throw Error(msg);
}

void usage_fail(const std::string& msg) {
  throw UsageError(msg);
}

}  // namespace maxinfo
