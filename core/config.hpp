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
  explicit Config(YAML::Node defaults);

  // Merges a YAML file; unknown keys, unreadable files and invalid YAML throw UsageError.
  void merge_file(const std::string& path);
  // Merges a parsed node; `origin` names its source in error messages.
  void merge_node(const YAML::Node& node, const std::string& origin);
  // Applies one --set "a.b.c=value"; value is parsed as YAML (scalar or flow: [1,2], {k: v}).
  void set(const std::string& assignment);

  // The value at a dotted key as T; a missing key or a wrong type throws UsageError.
  // Instantiated for double, int, std::int64_t, std::uint64_t, bool, std::string,
  // std::vector<double> and std::vector<std::string>.
  template <class T>
  T get(const std::string& dotted_key) const;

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

// A YAML value for error messages: 'text' for a scalar, "a list", "a map" or "null".
std::string describe_yaml(const YAML::Node& n);

}  // namespace maxinfo::core
