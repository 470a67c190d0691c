// The sweep-file reader as `maxinfo sweep plan` uses it: the file (read_sweep_file), then, for a
// bandit sweep, its expansion against the bandit defaults (expand_sweep: every cell's config
// resolved, the cell count and seeds checked before anything is built). The input is the file.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "experiments/sweep.hpp"
#include "fuzz/fuzz_common.hpp"
#include "maxinfo/bandits/runner.hpp"
#include "maxinfo/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fz = maxinfo::fuzz;
  namespace ex = maxinfo::experiments;
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  try {
    ex::SweepSpec spec = ex::read_sweep_file(fz::write_scratch("sweep.yaml", input));
    if (spec.command == "bandit") {
      const ex::SweepPlan plan = ex::expand_sweep(spec, maxinfo::bandits::bandit_defaults());
      if (plan.cells.size() > ex::kMaxSweepCells) std::abort();  // the limit was not kept
    }
  } catch (const maxinfo::Error&) {
    // UsageError and Error are the documented outcomes of bad input.
  }
  return 0;
}
