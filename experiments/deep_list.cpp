// `maxinfo list envs|agents|bonuses --markdown`: the deep registries as the tables of docs/deep.md
// (scripts/docs_tables.py writes and checks them).
#include <algorithm>
#include <iostream>
#include <string>
#include <vector>

#include "experiments/commands.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/option_schema.hpp"
#include "maxinfo/deep/agents/bonus.hpp"
#include "maxinfo/deep/agents/registry.hpp"
#include "maxinfo/deep/envs/registry.hpp"

namespace maxinfo::experiments {
namespace {

using core::markdown_cell;

int envs_markdown() {
  std::cout << "| name | source | obs | act | physics steps per step | action repeat | reward |\n"
               "|---|---|---|---|---|---|---|\n";
  for (const std::string& name : deep::environment_names()) {
    const deep::EnvironmentInfo& info = deep::environment_info(name);
    const auto env = deep::make_environment(name);
    std::cout << "| `" << name << "` | " << markdown_cell(info.source) << " | "
              << env->observation_spec().size() << " | " << env->action_spec().size() << " | "
              << env->physics_steps_per_step() << " | " << info.default_action_repeat << " | "
              << markdown_cell(info.reward) << " |\n";
  }
  return 0;
}

// The agents that read key (the top-level part of a dotted key), as "`a`, `b`"; "all" when
// every agent does.
std::string readers(const std::string& key, const std::vector<deep::AgentInfo>& agents) {
  const std::string top = key.substr(0, key.find('.'));
  std::string out;
  std::size_t n = 0;
  for (const deep::AgentInfo& a : agents)
    if (std::find(a.keys.begin(), a.keys.end(), top) != a.keys.end()) {
      out += (out.empty() ? "`" : ", `") + a.name + "`";
      ++n;
    }
  return n == agents.size() ? "all" : out;
}

int agents_markdown() {
  const std::vector<deep::AgentInfo> agents = deep::agent_infos();
  std::cout << "| agent | what it is |\n|---|---|\n";
  for (const deep::AgentInfo& a : agents)
    std::cout << "| `" << a.name << "` | " << markdown_cell(a.description) << " |\n";
  std::cout << "\n| key | default | accepts | meaning | read by |\n|---|---|---|---|---|\n";
  // The bonuses' own keys are listed with the bonuses (bonuses_markdown).
  std::vector<std::string> bonus_keys;
  for (const core::OptionDoc& o : deep::bonus_options())
    if (o.key != "bonus") bonus_keys.push_back(o.key);
  for (const core::OptionDoc& o : deep::agent_options()) {
    if (std::find(bonus_keys.begin(), bonus_keys.end(), o.key) != bonus_keys.end()) continue;
    const std::string by = o.key == "name" ? "—" : readers(o.key, agents);
    // A schedule's `!open ` tag (editable field by field) is not part of what a reader sets.
    const std::string shown =
        o.default_yaml.rfind("!open ", 0) == 0 ? o.default_yaml.substr(6) : o.default_yaml;
    std::cout << "| `agent." << o.key << "` | " << markdown_cell(shown) << " | "
              << markdown_cell(o.accepts) << " | " << markdown_cell(o.doc) << " | " << by << " |\n";
  }
  return 0;
}

// The bonuses and, per key, the bonus that reads it.
int bonuses_markdown() {
  std::cout << "| bonus | what it is | on |\n|---|---|---|\n";
  for (const deep::BonusInfo& b : deep::bonus_infos())
    std::cout << "| `" << b.name << "` | " << markdown_cell(b.description) << " | "
              << (b.transition ? "stored transitions" : "any (s, a)") << " |\n";
  std::cout << "\n| key | default | accepts | meaning | read by |\n|---|---|---|---|---|\n";
  const std::vector<deep::BonusInfo> bonuses = deep::bonus_infos();
  for (const core::OptionDoc& o : deep::bonus_options()) {
    const std::string top = o.key.substr(0, o.key.find('.'));
    std::string by;
    for (const deep::BonusInfo& b : bonuses)
      if (std::find(b.keys.begin(), b.keys.end(), top) != b.keys.end())
        by += (by.empty() ? "`" : ", `") + b.name + "`";
    std::cout << "| `agent." << o.key << "` | " << markdown_cell(o.default_yaml) << " | "
              << markdown_cell(o.accepts) << " | " << markdown_cell(o.doc) << " | "
              << (o.key == "bonus" ? "the agents that take a bonus" : by) << " |\n";
  }
  return 0;
}

}  // namespace

int list_deep_markdown(const std::string& what) {
  if (what == "envs") return envs_markdown();
  if (what == "agents") return agents_markdown();
  if (what == "bonuses") return bonuses_markdown();
  fail("list_deep_markdown: '" + what + "' is not a deep topic");
}

}  // namespace maxinfo::experiments
