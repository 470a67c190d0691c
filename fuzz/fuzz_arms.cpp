// The bandit arm file reader: `arms.type: file` with `arms.file` naming a CSV of coordinates, read
// and validated by bandits::parse_problem as `maxinfo bandit` does. The input is the CSV's bytes;
// it is read once for a kernel problem (gp-sample) and once for a test function (branin).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz/fuzz_common.hpp"
#include "maxinfo/bandits/problem.hpp"
#include "maxinfo/bandits/runner.hpp"
#include "maxinfo/core/config.hpp"
#include "maxinfo/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fz = maxinfo::fuzz;
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::string path = fz::write_scratch("arms.csv", input).string();
  // The configs name the same path on every input, so they are resolved once: parse_problem only
  // reads them, and it reads the file afresh each time.
  static const auto configs = [&] {
    std::vector<maxinfo::core::Config> c;
    for (const char* problem : {"gp-sample", "branin"}) {
      c.emplace_back(maxinfo::bandits::bandit_defaults());
      c.back().set("arms.type=file");
      c.back().set("arms.file=" + path);
      c.back().set(std::string("problem.name=") + problem);
    }
    return c;
  }();
  for (const maxinfo::core::Config& cfg : configs) {
    try {
      (void)maxinfo::bandits::parse_problem(cfg);
    } catch (const maxinfo::Error&) {
      // UsageError and Error are the documented outcomes of bad input.
    }
  }
  return 0;
}
