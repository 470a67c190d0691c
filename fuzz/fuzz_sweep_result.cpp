// A cell's sweep_result.json as status, run and collect read it (cell_result_problem): whatever
// the file holds, the answer is "" (usable) or a reason, never a crash or an exception.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "experiments/sweep.hpp"
#include "fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fz = maxinfo::fuzz;
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  (void)maxinfo::experiments::cell_result_problem(
      fz::write_scratch(maxinfo::experiments::kCellResultFile, input));
  return 0;
}
