// The bandit arm file reader: `arms.type: file` with `arms.file` naming a CSV of coordinates, read
// and validated by bandits::parse_problem as `maxinfo bandit` does. The input is the CSV's bytes;
// it is read once for a kernel problem (gp-sample) and once for a test function (branin).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "bandits/problem.hpp"
#include "bandits/runner.hpp"
#include "core/config.hpp"
#include "core/error.hpp"
#include "fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fz = maxinfo::fuzz;
  static const YAML::Node defaults = maxinfo::bandits::bandit_defaults();
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::string path = fz::write_scratch("arms.csv", input).string();
  for (const char* problem : {"gp-sample", "branin"}) {
    try {
      maxinfo::core::Config cfg(defaults);
      cfg.set("arms.type=file");
      cfg.set("arms.file=" + path);
      cfg.set(std::string("problem.name=") + problem);
      (void)maxinfo::bandits::parse_problem(cfg);
    } catch (const maxinfo::Error&) {
      // UsageError and Error are the documented outcomes of bad input.
    }
  }
  return 0;
}
