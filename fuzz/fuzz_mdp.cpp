// The tabular MDP file reader (tabular::load_mdp_file, as `maxinfo tabular ... --mdp FILE` reads
// it). The input is the YAML file; the lines after a line `#--csv` are written beside it as t.csv,
// the file a `transitions_csv: t.csv` key names. An accepted MDP must pass validate() and survive
// the round trip through mdp_to_yaml.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "fuzz/fuzz_common.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/tabular/mdp.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fz = maxinfo::fuzz;
  namespace tb = maxinfo::tabular;
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const auto [yaml_text, csv_text] = fz::split_at_line(input, "#--csv");
  try {
    // An MDP the reader accepts by design but whose tables outgrow the fuzzer's 2 GiB budget is
    // skipped; above the reader's own limit it must be refused, so those inputs go through.
    try {
      const YAML::Node n = YAML::Load(std::string(yaml_text));
      if (n.IsMap() && n["states"] && n["actions"] && n["states"].IsScalar() &&
          n["actions"].IsScalar()) {
        const double bytes =
            tb::mdp_table_bytes(n["states"].as<double>(), n["actions"].as<double>());
        if (bytes > 256.0 * 1024 * 1024 && bytes <= tb::kMaxMdpTableBytes) return 0;
      }
    } catch (const YAML::Exception&) {
    }
    fz::write_scratch("t.csv", csv_text);
    const tb::SparseMdp m = tb::load_mdp_file(fz::write_scratch("mdp.yaml", yaml_text));
    fz::require_no_duplicate_key(yaml_text, "load_mdp_file");
    tb::validate(m, "fuzz");
    if (m.num_transitions() <= 4096 &&
        static_cast<std::int64_t>(m.num_states) * m.num_actions <= 4096) {
      const tb::SparseMdp back =
          tb::load_mdp_file(fz::write_scratch("back.yaml", tb::mdp_to_yaml(m)));
      if (back.num_states != m.num_states || back.num_actions != m.num_actions ||
          back.gamma != m.gamma || back.row_start != m.row_start ||
          back.next_state != m.next_state || back.probability != m.probability ||
          back.reward != m.reward || back.initial != m.initial) {
        std::fprintf(stderr, "fuzz: mdp_to_yaml -> load_mdp_file changed the MDP\n");
        std::abort();
      }
    }
  } catch (const maxinfo::Error&) {
    // UsageError and Error are the documented outcomes of bad input.
  }
  return 0;
}
