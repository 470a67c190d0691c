#pragma once
// One registry for every named thing a config can pick: bandit policies and test functions,
// tabular agents and environments, deep agents and environments, schedules. Each module keeps
// one `Registry<ItsEntry>` (a function-local static filled with its built-ins on first use, so
// static initialisation order never matters) and adds to it from `register_...` functions.
//
// Registering from another file: a namespace-scope `const bool registered = register_x({...});`
// runs when the program starts. In an object file of the executable that is always so. In a
// static library the linker drops an object file nothing references, and its registration with
// it: link such a library whole (CMake: `$<LINK_LIBRARY:WHOLE_ARCHIVE,lib>`) or reference a
// symbol of the file from main (tests/core/test_registry.cpp shows both).
#include <cstddef>
#include <deque>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "maxinfo/core/error.hpp"

namespace maxinfo::core {

// The known name closest to name (optimal-string-alignment distance, case-insensitive) when it
// is near enough to be a typo (at most 2 edits, or a third of the name's length); "" otherwise.
std::string closest_name(std::string_view name, const std::vector<std::string>& known);

// "unknown KIND 'NAME'; did you mean 'CLOSE'? known: A, B, C" (without the suggestion when no
// name is close): the one wording of every registry's refusal.
std::string unknown_name_message(std::string_view kind, std::string_view name,
                                 const std::vector<std::string>& known);

// "an" before a vowel ("an agent", "an environment"), else "a".
std::string indefinite_article(std::string_view noun);

// Entries of one kind, by name, in registration order. Not thread-safe: register before threads
// start (at program start or in main).
template <class Entry>
class Registry {
 public:
  // kind: the noun of messages ("policy"); name_of: an entry's name; builtins: the first entries.
  Registry(std::string kind, std::function<const std::string&(const Entry&)> name_of,
           std::vector<Entry> builtins = {})
      : kind_(std::move(kind)), name_of_(std::move(name_of)) {
    for (Entry& e : builtins) add(std::move(e));
  }

  // Adds entry; Error (a program's mistake, exit 1) on an empty name or a name already taken.
  // The reference stays valid for the registry's life (entries are never moved).
  const Entry& add(Entry entry) {
    const std::string& name = name_of_(entry);
    const std::string a_kind = indefinite_article(kind_) + " " + kind_;
    if (name.empty()) fail("registering " + a_kind + ": the entry has no name");
    if (find(name) != nullptr)
      fail("registering " + a_kind + ": " + a_kind + " named '" + name + "' is already registered");
    entries_.push_back(std::move(entry));
    return entries_.back();
  }

  // The entry called name, or nullptr.
  const Entry* find(std::string_view name) const {
    for (const Entry& e : entries_)
      if (name_of_(e) == name) return &e;
    return nullptr;
  }

  // The entry called name; otherwise UsageError(where + unknown_name_message(...)).
  const Entry& get(std::string_view name, const std::string& where = "") const {
    if (const Entry* e = find(name)) return *e;
    usage_fail(where + unknown_name_message(kind_, name, names()));
  }

  // Every name, in registration order.
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    out.reserve(entries_.size());
    for (const Entry& e : entries_) out.push_back(name_of_(e));
    return out;
  }

  // Every entry, in registration order.
  const std::deque<Entry>& entries() const { return entries_; }

  // The noun of messages ("policy").
  const std::string& kind() const { return kind_; }

 private:
  std::string kind_;
  std::function<const std::string&(const Entry&)> name_of_;
  std::deque<Entry> entries_;  // a deque: references handed out survive later registrations
};

}  // namespace maxinfo::core
