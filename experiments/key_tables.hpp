// `maxinfo list keys NAME`: the config keys of one command, each declared once as a
// core::OptionDoc (usually a core::OptionSchema's docs()), printed as text or as the markdown
// tables of docs/. Each command registers its table from its own file (register_key_table).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "maxinfo/core/option_schema.hpp"

namespace maxinfo::experiments {

/// One command's config keys.
struct KeyTable {
  std::string name{};         // `maxinfo list keys NAME`, e.g. "bandit"
  std::string description{};  // one line: whose keys these are
  // The keys, dotted from the config's root ("problem.noise_sd"), in the order of its defaults.
  std::function<std::vector<core::OptionDoc>()> keys{};
};

/// Adds a table (from a static initialiser of the command's file:
/// `const bool registered = register_key_table({.name = ..., .description = ..., .keys = ...});`);
/// Error when the name is empty or taken or keys is empty. Returns true.
bool register_key_table(KeyTable table);

/// The table called name, or nullptr.
const KeyTable* find_key_table(const std::string& name);

/// Every registered table, in registration order.
std::vector<KeyTable> key_tables();

/// Prints the named table (markdown: "| key | default | accepts | meaning |"); UsageError in the
/// registries' wording when no table has that name. Returns 0.
int print_key_table(const std::string& name, bool markdown);

/// Prints the tables' names and descriptions. Returns 0.
int print_key_table_names();

}  // namespace maxinfo::experiments
