// `maxinfo list envs|agents --markdown`: the deep registries as the tables of docs/deep.md
// (scripts/docs_tables.py writes and checks them).
#include <algorithm>
#include <iostream>
#include <string>
#include <vector>

#include "experiments/commands.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/option_schema.hpp"
#include "maxinfo/deep/agents/registry.hpp"
#include "maxinfo/deep/envs/registry.hpp"

namespace maxinfo::experiments {
namespace {

using core::markdown_cell;

int envs_markdown() {
  std::cout
      << "| name | source | obs | act | action repeat | reward |\n|---|---|---|---|---|---|\n";
  for (const std::string& name : deep::environment_names()) {
    const deep::EnvironmentInfo& info = deep::environment_info(name);
    const auto env = deep::make_environment(name);
    std::cout << "| `" << name << "` | " << markdown_cell(info.source) << " | "
              << env->observation_spec().size() << " | " << env->action_spec().size() << " | "
              << info.default_action_repeat << " | " << markdown_cell(info.reward) << " |\n";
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
  for (const core::OptionDoc& o : deep::agent_options()) {
    const std::string by = o.key == "name" ? "—" : readers(o.key, agents);
    // A schedule's `!open ` tag (editable field by field) is not part of what a reader sets.
    const std::string shown =
        o.default_yaml.rfind("!open ", 0) == 0 ? o.default_yaml.substr(6) : o.default_yaml;
    std::cout << "| `agent." << o.key << "` | " << markdown_cell(shown) << " | "
              << markdown_cell(o.accepts) << " | " << markdown_cell(o.doc) << " | " << by << " |\n";
  }
  return 0;
}

}  // namespace

int list_deep_markdown(const std::string& what) {
  if (what == "envs") return envs_markdown();
  if (what == "agents") return agents_markdown();
  fail("list_deep_markdown: '" + what + "' is not a deep topic");
}

}  // namespace maxinfo::experiments
