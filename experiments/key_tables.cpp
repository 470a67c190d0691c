#include "experiments/key_tables.hpp"

#include <iostream>
#include <utility>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/registry.hpp"

namespace maxinfo::experiments {
namespace {

// Every table; a function-local static, so registrations from other files' static initialisers
// find it built whatever the initialisation order.
core::Registry<KeyTable>& registry() {
  static core::Registry<KeyTable> r("key table",
                                    [](const KeyTable& t) -> const std::string& { return t.name; });
  return r;
}

// A default as a reader sets it: a schedule's `!open ` tag (edit it field by field) dropped.
std::string shown_default(const std::string& yaml) {
  return yaml.rfind("!open ", 0) == 0 ? yaml.substr(6) : yaml;
}

}  // namespace

bool register_key_table(KeyTable table) {
  if (!table.keys) fail("registering a key table: '" + table.name + "' has no keys");
  registry().add(std::move(table));
  return true;
}

const KeyTable* find_key_table(const std::string& name) {
  return registry().find(name);
}

std::vector<KeyTable> key_tables() {
  const auto& all = registry().entries();
  return {all.begin(), all.end()};
}

int print_key_table(const std::string& name, bool markdown) {
  const KeyTable& table = registry().get(name, "maxinfo list keys: ");
  const std::vector<core::OptionDoc> keys = table.keys();
  if (markdown) {
    std::cout << "| key | default | accepts | meaning |\n|---|---|---|---|\n";
    for (const core::OptionDoc& k : keys)
      std::cout << "| `" << k.key << "` | " << core::markdown_cell(shown_default(k.default_yaml))
                << " | " << core::markdown_cell(k.accepts) << " | " << core::markdown_cell(k.doc)
                << " |\n";
    return 0;
  }
  for (const core::OptionDoc& k : keys)
    std::cout << k.key << " (default " << shown_default(k.default_yaml) << "): " << k.accepts
              << "\n    " << k.doc << "\n";
  return 0;
}

int print_key_table_names() {
  for (const KeyTable& t : registry().entries())
    std::cout << t.name << "\n    " << t.description << "\n";
  std::cout << "Print one with 'maxinfo list keys NAME' (--markdown: the table of docs/).\n";
  return 0;
}

}  // namespace maxinfo::experiments
