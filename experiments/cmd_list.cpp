// `maxinfo list`: print what the registries hold, with parameters and defaults.
#include <iostream>

#include "core/error.hpp"
#include "core/schedule.hpp"
#include "experiments/commands.hpp"
#include "gp/kernel.hpp"

namespace maxinfo::experiments {
namespace {

int list_schedules() {
  for (const core::ScheduleInfo& s : core::list_schedules()) {
    std::cout << s.name << "\n    " << s.description << "\n";
    for (const auto& [param, def] : s.params) {
      std::cout << "    " << param << (def.empty() ? " (required)" : " (default " + def + ")")
                << "\n";
    }
  }
  return 0;
}

int list_kernels() {
  std::cout << "rbf        k = s² exp(−r²/2)\n"
               "matern12   k = s² exp(−r)\n"
               "matern32   k = s² (1 + √3 r) exp(−√3 r)\n"
               "matern52   k = s² (1 + √5 r + 5r²/3) exp(−√5 r)\n"
               "  r = ‖(x − x')/ℓ‖ with one lengthscale ℓ per input dimension (ARD)\n";
  return 0;
}

}  // namespace

void add_list_command(CLI::App& app, CommandRunner& runner) {
  auto* cmd = app.add_subcommand("list", "List what the registries hold: kernels, schedules");
  auto what = std::make_shared<std::string>();
  cmd->add_option("what", *what, "kernels or schedules")
      ->required()
      ->check(CLI::IsMember({"kernels", "schedules"}));
  cmd->callback([what, &runner] {
    runner = [what] { return *what == "kernels" ? list_kernels() : list_schedules(); };
  });
}

}  // namespace maxinfo::experiments
