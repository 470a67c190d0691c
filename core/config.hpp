#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace maxinfo::core {

// A YAML config whose allowed keys and defaults live in code. Overrides (files, --set) may only
// name keys the defaults have, so a typo is an error rather than a silently ignored setting.
// A default that is a map is merged key by key; a default that is null accepts any value and
// is replaced wholesale (for nodes whose shape depends on a type, such as schedules). A default
// tagged `!open` (e.g. `epsilon: !open {type: power, alpha: 0.33}`) is an open node that starts
// with that value, so `--set epsilon.alpha=0.5` edits it and a file may replace it wholesale.
class Config {
 public:
  // `defaults` is the full tree of allowed keys with their default values (deep-copied).
  // Null defaults mean an empty map; any other non-map throws Error.
  explicit Config(YAML::Node defaults);
  // YAML::Node copies share their tree, so a copy deep-clones it: setting a key on a copy
  // never changes the original, nor the other way round. Moves only hand the tree over.
  Config(const Config& other);
  // Deep-clones other's tree over this one's (as the copy constructor does).
  Config& operator=(const Config& other);
  // Takes other's tree without cloning; other still refers to it, so only destroy or reassign it.
  Config(Config&& other) noexcept;
  // Takes other's tree without cloning (other still refers to it, as for the move constructor).
  Config& operator=(Config&& other) noexcept;
  ~Config() = default;

  // Merges a YAML file (read with load_yaml_file); unknown keys, unreadable files, invalid YAML
  // and duplicate keys throw UsageError.
  void merge_file(const std::string& path);
  // Merges a parsed node; `origin` names its source in error messages.
  void merge_node(const YAML::Node& node, const std::string& origin);
  // Applies one --set "a.b.c=value"; value is parsed as YAML (scalar or flow: [1,2], {k: v});
  // a flow map with a key twice is refused.
  // `flag` names the option the assignment came from in messages ("--set", "--vary").
  void set(const std::string& assignment, const std::string& flag = "--set");

  // The value at a dotted key as T; a missing key or a wrong type throws UsageError.
  // Instantiated for double, int, std::int64_t, std::uint64_t, bool, std::string,
  // std::vector<double> and std::vector<std::string>.
  template <class T>
  T get(const std::string& dotted_key) const;
  // The integer at a dotted key, which must lie in [lo, hi]: core::OptionsReader::integer on
  // the key's map, so UsageError names the key, the range ("a positive integer" for [1, max], "a
  // non-negative integer" for [0, max], else "an integer in [lo, hi]") and the value.
  std::int64_t get_integer(const std::string& dotted_key, std::int64_t lo, std::int64_t hi) const;

  // A deep copy of the node at a dotted key; missing throws UsageError.
  YAML::Node node(const std::string& dotted_key) const;
  // Whether a dotted key exists in the resolved config.
  bool has(const std::string& dotted_key) const;
  // The resolved tree.
  const YAML::Node& root() const { return root_; }
  // The resolved config as YAML text, for the run folder's config.yaml.
  std::string to_yaml_string() const;

 private:
  void merge_map(const YAML::Node& def, YAML::Node cur, const YAML::Node& over,
                 const std::string& prefix, const std::string& origin);
  void merge_value(const YAML::Node& def, YAML::Node parent, const std::string& key,
                   const YAML::Node& over, const std::string& dotted, const std::string& origin);
  YAML::Node lookup(const std::string& dotted_key) const;

  YAML::Node defaults_;
  YAML::Node root_;
};

extern template double Config::get<double>(const std::string&) const;
extern template int Config::get<int>(const std::string&) const;
extern template long Config::get<long>(const std::string&) const;
extern template long long Config::get<long long>(const std::string&) const;
extern template unsigned long Config::get<unsigned long>(const std::string&) const;
extern template unsigned long long Config::get<unsigned long long>(const std::string&) const;
extern template bool Config::get<bool>(const std::string&) const;
extern template std::string Config::get<std::string>(const std::string&) const;
extern template std::vector<double> Config::get<std::vector<double>>(const std::string&) const;
extern template std::vector<std::string> Config::get<std::vector<std::string>>(
    const std::string&) const;

// Parses a YAML file: a path that is missing, a directory, not a regular file or a symlink loop,
// invalid YAML and a map key given twice at any depth throw UsageError naming `what` (e.g.
// "config file", "MDP file"), the path and the line ("path:line").
YAML::Node load_yaml_file(const std::string& path, const std::string& what = "config file");
// Parses YAML text; invalid YAML and duplicate keys throw UsageError naming `origin`.
YAML::Node load_yaml_text(const std::string& text, const std::string& origin);
// Throws UsageError if a map anywhere in `node` has a key twice: the message names the dotted
// key and both lines, each as `where` + ":" + line (or "line N" when `where` is empty), after
// `origin`.
void check_unique_keys(const YAML::Node& node, const std::string& origin, const std::string& where);

// A YAML value for error messages: 'text' for a scalar, "a list", "a map" or "null".
std::string describe_yaml(const YAML::Node& n);

}  // namespace maxinfo::core
