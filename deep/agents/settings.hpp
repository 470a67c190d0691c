#pragma once

// Readers for the agent block of a deep config: each names the full key, the value and the
// allowed range when it refuses one (the Config layer has already rejected unknown keys).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace maxinfo::deep {

// node[key] as a finite number satisfying ok (UsageError "KEY = 'V': expected WHAT" otherwise);
// dotted is the key's full name for the message.
double read_number(const YAML::Node& node, const std::string& key, const std::string& dotted,
                   const std::function<bool(double)>& ok, const std::string& what);
// node[key] as a finite number > 0.
double read_positive(const YAML::Node& node, const std::string& key, const std::string& dotted);
// node[key] as an integer >= min.
std::int64_t read_integer(const YAML::Node& node, const std::string& key, const std::string& dotted,
                          std::int64_t min);
// node[key] as true or false.
bool read_bool(const YAML::Node& node, const std::string& key, const std::string& dotted);
// node (a list) as positive layer widths, at least one; dotted names it in messages.
std::vector<std::int64_t> read_widths(const YAML::Node& node, const std::string& dotted);

}  // namespace maxinfo::deep
