// The data CSV reader (core::read_csv, as `maxinfo gp --data` reads its points) and its numeric
// fields (core::parse_double_field). The input is the file's bytes.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "fuzz/fuzz_common.hpp"
#include "maxinfo/core/csv.hpp"
#include "maxinfo/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fz = maxinfo::fuzz;
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  try {
    const auto path = fz::write_scratch("data.csv", input);
    const maxinfo::core::CsvTable t = maxinfo::core::read_csv(path);
    if (t.rows.size() != t.lines.size()) {
      std::fprintf(stderr, "fuzz: read_csv gave %zu rows but %zu line numbers\n", t.rows.size(),
                   t.lines.size());
      std::abort();
    }
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      if (t.rows[r].size() != t.header.size()) {
        std::fprintf(stderr, "fuzz: read_csv row %zu has %zu fields, header %zu\n", r,
                     t.rows[r].size(), t.header.size());
        std::abort();
      }
    }
    if (!t.header.empty()) (void)t.column(t.header.front());
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      for (std::size_t c = 0; c < t.header.size(); ++c) {
        try {
          (void)maxinfo::core::parse_double_field(t, r, c, t.source);
        } catch (const maxinfo::UsageError&) {
        }
      }
    }
  } catch (const maxinfo::Error&) {
    // UsageError and Error are the documented outcomes of bad input.
  }
  return 0;
}
