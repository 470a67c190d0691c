// `maxinfo list`: print what the registries hold, with parameters and defaults.
#include <iostream>

#include "experiments/commands.hpp"
#include "maxinfo/bandits/policy.hpp"
#include "maxinfo/bandits/problem.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/schedule.hpp"
#include "maxinfo/gp/kernel.hpp"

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

int list_policies() {
  for (const bandits::PolicyInfo& p : bandits::policy_registry()) {
    std::string where = p.kernel_problems && p.independent_problems ? "all problems"
                        : p.kernel_problems                         ? "kernel problems"
                                                                    : "independent arms";
    if (p.kernel_problems && !p.continuous) where += ", not the continuous mode";
    std::cout << p.name << "    [" << where << "]" << (p.citation.empty() ? "" : "  " + p.citation)
              << "\n    " << p.rule << "\n";
    for (const bandits::PolicyParam& q : p.params) {
      std::string def = q.default_yaml;
      if (def.rfind("!open ", 0) == 0) def = def.substr(6);
      std::cout << "    " << q.name << " (default " << def << ")\n        " << q.description
                << "\n";
    }
  }
  std::cout << "Set a parameter with --set policy.NAME.PARAM=VALUE; schedules are listed by "
               "'maxinfo list schedules'.\n";
  return 0;
}

int list_problems() {
  for (const auto& [name, description] : bandits::list_problems())
    std::cout << name << "\n    " << description << "\n";
  return 0;
}

}  // namespace

void add_list_command(CLI::App& app, CommandRunner& runner, DeepTopicLister list_deep) {
  auto* cmd = app.add_subcommand(
      "list",
      "List what the registries hold: kernels, schedules, policies, problems, envs, agents");
  auto what = std::make_shared<std::string>();
  cmd->add_option("what", *what, "kernels, schedules, policies, problems, envs or agents")
      ->required()
      ->check(CLI::IsMember({"kernels", "schedules", "policies", "problems", "envs", "agents"}));
  cmd->callback([what, list_deep, &runner] {
    runner = [what, list_deep] {
      if (*what == "kernels") return list_kernels();
      if (*what == "policies") return list_policies();
      if (*what == "problems") return list_problems();
      if (*what == "envs" || *what == "agents") return list_deep(*what);
      return list_schedules();
    };
  });
}

}  // namespace maxinfo::experiments
