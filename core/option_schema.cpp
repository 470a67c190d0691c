#include "maxinfo/core/option_schema.hpp"

#include <algorithm>

#include "maxinfo/core/config.hpp"
#include "maxinfo/core/error.hpp"

namespace maxinfo::core {

namespace {

// key split at its dots ("alpha.initial" -> alpha, initial).
std::vector<std::string> parts_of(const std::string& key) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t dot = key.find('.'); dot != std::string::npos; dot = key.find('.', start)) {
    parts.push_back(key.substr(start, dot - start));
    start = dot + 1;
  }
  parts.push_back(key.substr(start));
  return parts;
}

}  // namespace

YAML::Node defaults_of(const std::vector<OptionDoc>& docs, NestedStyle nested_style) {
  YAML::Node root(YAML::NodeType::Map);
  for (const OptionDoc& d : docs) {
    const std::vector<std::string> parts = parts_of(d.key);
    YAML::Node map = root;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
      if (!map[parts[i]]) {
        YAML::Node nested(YAML::NodeType::Map);
        if (nested_style == NestedStyle::flow) nested.SetStyle(YAML::EmitterStyle::Flow);
        map[parts[i]] = nested;
      }
      if (!map[parts[i]].IsMap())
        fail("option '" + d.key + "': '" + parts[i] + "' is declared as a value and a map");
      map.reset(map[parts[i]]);
    }
    if (!map[parts.back()]) map[parts.back()] = YAML::Load(d.default_yaml);
  }
  return root;
}

std::vector<OptionDoc> join_options(std::vector<OptionDoc> docs,
                                    const std::vector<OptionDoc>& more) {
  for (const OptionDoc& d : more) {
    const bool taken =
        std::any_of(docs.begin(), docs.end(), [&](const OptionDoc& e) { return e.key == d.key; });
    if (!taken) docs.push_back(d);
  }
  return docs;
}

std::vector<std::string> top_level_keys(const std::vector<OptionDoc>& docs) {
  std::vector<std::string> keys;
  for (const OptionDoc& d : docs) {
    const std::string top = d.key.substr(0, d.key.find('.'));
    if (std::find(keys.begin(), keys.end(), top) == keys.end()) keys.push_back(top);
  }
  return keys;
}

std::string integer_range_text(std::int64_t lo, std::int64_t hi) {
  constexpr std::int64_t max = std::numeric_limits<std::int64_t>::max();
  if (hi == max && lo == 1) return "a positive integer";
  if (hi == max && lo == 0) return "a non-negative integer";
  if (hi == max) return "an integer >= " + std::to_string(lo);
  return "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
}

std::string markdown_cell(const std::string& text) {
  std::string out;
  for (char c : text)
    out += c == '|' ? std::string("\\|") : c == '\n' ? std::string(" ") : std::string(1, c);
  return out;
}

std::pair<OptionsReader, std::string> reader_for(const YAML::Node& block, const std::string& where,
                                                 const std::string& key) {
  const std::vector<std::string> parts = parts_of(key);
  YAML::Node map = block;
  std::string name = where;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    const YAML::Node& here = map;  // const lookups: a missing key is never inserted
    YAML::Node next = here.IsMap() ? here[parts[i]] : YAML::Node();
    // A missing nested map reads as an empty one: each of its options is then refused as
    // missing, named in full (a missing key's node is not one to look into).
    if (next.IsDefined() && !next.IsMap())
      usage_fail("config key '" + (name.empty() ? parts[i] : name + "." + parts[i]) +
                 "': expected a map of options, got " + describe_yaml(next));
    map.reset(next.IsDefined() ? next : YAML::Node(YAML::NodeType::Map));
    name = name.empty() ? parts[i] : name + "." + parts[i];
  }
  return {OptionsReader(map, name), parts.back()};
}

}  // namespace maxinfo::core
