// `maxinfo list`: print what the registries hold, with parameters and defaults.
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "experiments/commands.hpp"
#include "experiments/key_tables.hpp"
#include "maxinfo/bandits/policy.hpp"
#include "maxinfo/bandits/problem.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/option_schema.hpp"
#include "maxinfo/core/schedule.hpp"
#include "maxinfo/gp/kernel.hpp"
#include "maxinfo/tabular/agents.hpp"

namespace maxinfo::experiments {
namespace {

// A markdown table cell: '|' escaped, newlines as spaces.
std::string cell(const std::string& text) {
  return core::markdown_cell(text);
}

// A schedule's or policy's parameters as "`name` (default), ..."; "—" when it has none.
template <class Params, class Describe>
std::string parameter_cell(const Params& params, Describe describe) {
  std::string out;
  for (const auto& p : params) out += (out.empty() ? "" : ", ") + describe(p);
  return out.empty() ? "—" : out;
}

int list_schedules(bool markdown) {
  if (markdown) {
    std::cout << "| type | value at t | parameters (default) |\n|---|---|---|\n";
    for (const core::ScheduleInfo& s : core::list_schedules())
      std::cout << "| `" << s.name << "` | " << cell(s.description) << " | "
                << parameter_cell(s.params,
                                  [](const auto& p) {
                                    return "`" + p.first + "` (" +
                                           (p.second.empty() ? "required" : p.second) + ")";
                                  })
                << " |\n";
    return 0;
  }
  for (const core::ScheduleInfo& s : core::list_schedules()) {
    std::cout << s.name << "\n    " << s.description << "\n";
    for (const auto& [param, def] : s.params) {
      std::cout << "    " << param << (def.empty() ? " (required)" : " (default " + def + ")")
                << "\n";
    }
  }
  return 0;
}

// The kernels: name and g(r), k = s² g(r).
const std::vector<std::pair<std::string, std::string>>& kernel_shapes() {
  static const std::vector<std::pair<std::string, std::string>> shapes = {
      {"rbf", "exp(−r²/2)"},
      {"matern12", "exp(−r)"},
      {"matern32", "(1 + √3 r) exp(−√3 r)"},
      {"matern52", "(1 + √5 r + 5r²/3) exp(−√5 r)"}};
  return shapes;
}

int list_kernels(bool markdown) {
  if (markdown) {
    std::cout << "| name | g(r) |\n|---|---|\n";
    for (const auto& [name, g] : kernel_shapes())
      std::cout << "| `" << name << "` | " << g << " |\n";
    return 0;
  }
  for (const auto& [name, g] : kernel_shapes()) {
    std::string padded = name;
    padded.resize(11, ' ');
    std::cout << padded << "k = s² " << g << "\n";
  }
  std::cout << "  r = ‖(x − x')/ℓ‖ with one lengthscale ℓ per input dimension (ARD)\n";
  return 0;
}

// Where a policy runs, in words.
std::string policy_scope(const bandits::PolicyInfo& p) {
  std::string where = p.kernel_problems && p.independent_problems ? "all problems"
                      : p.kernel_problems                         ? "kernel problems"
                                                                  : "independent arms";
  if (p.kernel_problems && !p.continuous) where += ", not the continuous mode";
  return where;
}

// A parameter's default as printed: a schedule's `!open ` tag dropped.
std::string shown_default(const core::OptionDoc& q) {
  return q.default_yaml.rfind("!open ", 0) == 0 ? q.default_yaml.substr(6) : q.default_yaml;
}

int list_policies(bool markdown) {
  if (markdown) {
    std::cout << "| name | rule | runs on | parameters (default) | citation |\n"
                 "|---|---|---|---|---|\n";
    for (const bandits::PolicyInfo& p : bandits::policy_registry())
      std::cout << "| `" << p.name << "` | " << cell(p.rule) << " | " << policy_scope(p) << " | "
                << parameter_cell(p.params,
                                  [](const core::OptionDoc& q) {
                                    return "`" + q.key + "` (" + cell(shown_default(q)) + ")";
                                  })
                << " | " << (p.citation.empty() ? "—" : cell(p.citation)) << " |\n";
    return 0;
  }
  for (const bandits::PolicyInfo& p : bandits::policy_registry()) {
    std::cout << p.name << "    [" << policy_scope(p) << "]"
              << (p.citation.empty() ? "" : "  " + p.citation) << "\n    " << p.rule << "\n";
    for (const core::OptionDoc& q : p.params)
      std::cout << "    " << q.key << " (default " << shown_default(q) << ")\n        " << q.doc
                << "\n";
  }
  std::cout << "Set a parameter with --set policy.NAME.PARAM=VALUE; schedules are listed by "
               "'maxinfo list schedules'.\n";
  return 0;
}

int list_problems(bool markdown) {
  if (markdown) {
    std::cout << "| name | what it is |\n|---|---|\n";
    for (const auto& [name, description] : bandits::list_problems())
      std::cout << "| `" << name << "` | " << cell(description) << " |\n";
    return 0;
  }
  for (const auto& [name, description] : bandits::list_problems())
    std::cout << name << "\n    " << description << "\n";
  return 0;
}

// The tabular agents (tabular::agent_registry), each with its options (their schema's rows).
int list_tabular_agents(bool markdown) {
  if (markdown) {
    std::cout << "| agent | how it acts | parameters (default) |\n|---|---|---|\n";
    for (const tabular::AgentInfo& a : tabular::list_agents())
      std::cout << "| `" << a.name << "` | " << cell(a.description) << " | "
                << parameter_cell(a.options,
                                  [](const core::OptionDoc& d) {
                                    return "`" + d.key + "` (" + cell(d.default_yaml) + ")";
                                  })
                << " |\n";
    return 0;
  }
  for (const tabular::AgentInfo& a : tabular::list_agents()) {
    std::cout << a.name << "\n    " << a.description << "\n";
    for (const core::OptionDoc& d : a.options)
      std::cout << "    " << d.key << " (default " << d.default_yaml << "; " << d.accepts
                << ")\n        " << d.doc << "\n";
  }
  std::cout << "Set a parameter with --set agent.NAME.PARAM=VALUE (maxinfo tabular run); "
               "schedules are listed by 'maxinfo list schedules'.\n";
  return 0;
}

}  // namespace

void add_list_command(CLI::App& app, CommandRunner& runner, DeepTopicLister list_deep,
                      bool has_deep) {
  // Whether the deep module's tables live in maxinfo-deep beside this binary (maxinfo built
  // without libtorch): a deep table is then printed by that binary.
  const bool deep_elsewhere = MAXINFO_DEEP_BUILT && !has_deep;
  auto* cmd = app.add_subcommand(
      "list",
      "List what the registries hold: kernels, schedules, policies, problems, envs, agents, "
      "bonuses, tabular-agents, and each command's config keys (keys NAME)");
  auto what = std::make_shared<std::string>();
  auto table = std::make_shared<std::string>();
  auto markdown = std::make_shared<bool>(false);
  cmd->add_option("what", *what,
                  "kernels, schedules, policies, problems, envs, agents, bonuses, tabular-agents "
                  "or keys")
      ->required()
      ->check(CLI::IsMember({"kernels", "schedules", "policies", "problems", "envs", "agents",
                             "bonuses", "tabular-agents", "keys"}));
  cmd->add_option("name", *table,
                  "with keys: whose config keys (bandit, tabular-run, deep, ...; none: the list)");
  cmd->add_flag("--markdown", *markdown,
                "Markdown tables: the tables of docs/ are this output (scripts/docs_tables.py)");
  cmd->callback([what, table, markdown, list_deep, deep_elsewhere, &runner] {
    if (!table->empty() && *what != "keys")
      usage_fail("list " + *what + ": only 'list keys' takes a name, got '" + *table + "'");
    runner = [what, table, markdown, list_deep, deep_elsewhere] {
      if (*what == "keys") {
        if (table->empty()) {
          print_key_table_names();
          // Not handed off: the list must print where maxinfo-deep is not built (sanitizers).
          if (deep_elsewhere)
            std::cout << "The deep module's tables (maxinfo list keys deep) are printed by "
                         "maxinfo-deep.\n";
          return 0;
        }
        // A table this binary lacks may be the deep module's: maxinfo hands it to maxinfo-deep,
        // whose lister prints it or refuses the name.
        if (find_key_table(*table) == nullptr) return list_deep("keys " + *table, *markdown);
        return print_key_table(*table, *markdown);
      }
      if (*what == "kernels") return list_kernels(*markdown);
      if (*what == "policies") return list_policies(*markdown);
      if (*what == "problems") return list_problems(*markdown);
      if (*what == "tabular-agents") return list_tabular_agents(*markdown);
      if (*what == "envs" || *what == "agents" || *what == "bonuses")
        return list_deep(*what, *markdown);
      return list_schedules(*markdown);
    };
  });
}

}  // namespace maxinfo::experiments
