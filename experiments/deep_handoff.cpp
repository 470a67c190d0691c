// The `maxinfo` binary without libtorch: what needs the deep module runs in maxinfo-deep instead.
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "experiments/commands.hpp"
#include "maxinfo/core/error.hpp"

namespace maxinfo::experiments {

void run_in_deep_binary(const std::vector<std::string>& command_line) {
  namespace fs = std::filesystem;
  if (!MAXINFO_DEEP_BUILT) {
    throw Error(
        "this command needs the deep module, and this maxinfo was built without it "
        "(-DMAXINFO_WITH_DEEP=OFF): deep commands are not built; reconfigure with "
        "-DMAXINFO_WITH_DEEP=ON (needs libtorch and MuJoCo)");
  }
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error("cannot locate the maxinfo binary (/proc/self/exe): " + ec.message());
  const fs::path full = self.parent_path() / "maxinfo-deep";
  if (!fs::exists(full)) {
    throw Error(
        "this command needs the deep module, which lives in the maxinfo-deep binary; "
        "expected it at " +
        full.string() + " (build the maxinfo-deep target)");
  }
  // argv[0] stays what the user typed, so usage and help text read "maxinfo".
  std::vector<char*> argv;
  for (const std::string& a : command_line) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  ::execv(full.c_str(), argv.data());
  throw Error("cannot start " + full.string() + ": " + std::strerror(errno));
}

void add_deep_handoff_command(CLI::App& app, CommandRunner& runner,
                              const std::vector<std::string>& command_line) {
  auto* cmd = app.add_subcommand("deep", kDeepCommandDescription);
  // Everything after `deep`, --help included, is maxinfo-deep's to parse.
  cmd->prefix_command();
  cmd->set_help_flag();
  cmd->allow_extras();
  cmd->callback([&runner, command_line] {
    runner = [command_line]() -> int { run_in_deep_binary(command_line); };
  });
}

Experiment deep_handoff_experiment(const std::vector<std::string>& command_line) {
  Experiment e;
  e.name = "deep";
  e.description = kDeepExperimentDescription;
  e.handoff = [command_line] { run_in_deep_binary(command_line); };
  return e;
}

}  // namespace maxinfo::experiments
