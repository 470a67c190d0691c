// The YAML config layer as `maxinfo bandit` uses it: a config file (Config::merge_file), then
// --set assignments (Config::set), then the bandit settings' validation. The input is the file's
// text; each line after a line `#--set` (a YAML comment, so seeds stay valid files) is one --set.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz/fuzz_common.hpp"
#include "maxinfo/bandits/runner.hpp"
#include "maxinfo/core/config.hpp"
#include "maxinfo/core/error.hpp"

namespace {

const YAML::Node& defaults() {
  static const YAML::Node d = maxinfo::bandits::bandit_defaults();
  return d;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fz = maxinfo::fuzz;
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const auto [file_text, set_text] = fz::split_at_line(input, "#--set");
  try {
    maxinfo::core::Config cfg(defaults());
    cfg.merge_file(fz::write_scratch("config.yaml", file_text).string());
    fz::require_no_duplicate_key(file_text, "Config::merge_file");
    for (const std::string& assignment : fz::lines_of(set_text)) {
      cfg.set(assignment);
      if (const auto eq = assignment.find('='); eq != std::string::npos)
        fz::require_no_duplicate_key(std::string_view(assignment).substr(eq + 1), "Config::set");
    }
    (void)cfg.to_yaml_string();
    // arms.file names a file to read; the arm reader has its own target (fuzz_arms).
    if (cfg.get<std::string>("arms.type") != "file")
      (void)maxinfo::bandits::parse_bandit_settings(cfg);
  } catch (const maxinfo::Error&) {
    // UsageError and Error are the documented outcomes of bad input.
  }
  return 0;
}
