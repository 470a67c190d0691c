#include "maxinfo/core/config.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <type_traits>
#include <unordered_map>

#include <yaml-cpp/anchor.h>
#include <yaml-cpp/eventhandler.h>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/files.hpp"
#include "maxinfo/core/numeric_text.hpp"
#include "maxinfo/core/options.hpp"

namespace maxinfo::core {

namespace {

// The largest config file or --set value read (bytes): configs are small, and YAML of tens of
// MB takes seconds and GBs to parse before its keys can be checked.
constexpr std::uintmax_t kMaxConfigBytes = 1 << 20;

// The most nodes a YAML document may hold with its aliases expanded, when its text is shorter
// (a longer text may hold as many nodes as it has bytes): nested aliases multiply, so 500
// bytes can stand for 10^18 nodes, and every walk of the tree (the duplicate-key check, the
// merge, a clone) visits each of them. A document without aliases never comes near it.
constexpr std::uint64_t kMaxExpandedNodes = 1 << 20;

// An alias refused by ExpandedSize, with where it was.
struct AliasRefusal {
  std::string reason;
  YAML::Mark mark;
};

// Counts the nodes of the first document of a YAML text as they would be with every alias
// expanded, without expanding any (an alias adds the count of the node its anchor names), and
// throws AliasRefusal once the count passes `limit` or an alias names a node that contains it
// (a cycle, which no walk of the tree would leave).
class ExpandedSize final : public YAML::EventHandler {
 public:
  explicit ExpandedSize(std::uint64_t limit) : limit_(limit) {}
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { leaf(mark, anchor); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string&) override {
    leaf(mark, anchor);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    for (const Open& o : open_) {
      if (o.anchor == anchor) {
        throw AliasRefusal{"an alias names a node that contains it (a cycle)", mark};
      }
    }
    const auto it = sizes_.find(anchor);
    add(it == sizes_.end() ? 1 : it->second, mark);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    start(mark, anchor);
  }
  void OnSequenceEnd() override { end(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    start(mark, anchor);
  }
  void OnMapEnd() override { end(); }

 private:
  struct Open {
    YAML::anchor_t anchor;
    std::uint64_t before;  // the count before this node
  };
  void add(std::uint64_t n, const YAML::Mark& mark) {
    total_ += n;  // n <= limit_ and total_ <= limit_ before, so this cannot overflow
    if (total_ > limit_) {
      throw AliasRefusal{"with its aliases expanded it holds more than " + std::to_string(limit_) +
                             " nodes (the limit)",
                         mark};
    }
  }
  void leaf(const YAML::Mark& mark, YAML::anchor_t anchor) {
    add(1, mark);
    if (anchor != YAML::NullAnchor) sizes_[anchor] = 1;
  }
  void start(const YAML::Mark& mark, YAML::anchor_t anchor) {
    open_.push_back({anchor, total_});
    add(1, mark);
  }
  void end() {
    if (open_.empty()) return;
    const Open o = open_.back();
    open_.pop_back();
    if (o.anchor != YAML::NullAnchor) sizes_[o.anchor] = total_ - o.before;
  }

  std::uint64_t limit_;
  std::uint64_t total_ = 0;
  std::vector<Open> open_;
  std::unordered_map<YAML::anchor_t, std::uint64_t> sizes_;
};

// YAML::Load(text), refusing before the tree is built (and walked) a document whose aliases
// expand it past kMaxExpandedNodes (or its length in bytes, if larger) or form a cycle; the
// UsageError starts with `origin` and names the line as `where` + ":" + line (or "line N").
// yaml-cpp's own errors are left to the caller.
YAML::Node load_bounded(const std::string& text, const std::string& origin,
                        const std::string& where);

std::vector<std::string> split_key(const std::string& dotted) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : dotted) {
    if (c == '.') {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  for (const auto& p : parts) {
    if (p.empty()) throw UsageError("config key '" + dotted + "' is malformed (empty part)");
  }
  return parts;
}

std::string allowed_keys(const YAML::Node& def, const std::string& prefix) {
  std::string keys;
  for (const auto& kv : def) keys += (keys.empty() ? "" : ", ") + kv.first.Scalar();
  const std::string where = prefix.empty() ? "at the top level" : "under '" + prefix + "'";
  return "allowed keys " + where + ": " + (keys.empty() ? "(none)" : keys);
}

std::string join_key(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

[[noreturn]] void type_error(const std::string& key, const std::string& expected,
                             const YAML::Node& got) {
  throw UsageError("config key '" + key + "': expected " + expected + ", got " +
                   describe_yaml(got));
}

template <class T>
T convert(const YAML::Node& n, const std::string& key) {
  if constexpr (std::is_same_v<T, bool>) {
    if (n.IsScalar()) {
      try {
        return n.as<bool>();
      } catch (const YAML::Exception&) {
      }
    }
    type_error(key, "true or false", n);
  } else if constexpr (std::is_same_v<T, double>) {
    const auto v = n.IsScalar() ? parse_double(n.Scalar()) : std::nullopt;
    if (!v) type_error(key, "a number", n);
    return *v;
  } else if constexpr (std::is_integral_v<T> && std::is_signed_v<T>) {
    // Not a number at all: say so, not the C++ type's range (keys with a range of their own are
    // read with get_integer, which names it).
    if (n.IsScalar() && is_non_decimal_integer(n.Scalar()))
      type_error(key, std::string("an integer") + kPlainDecimalNote, n);
    const auto v = n.IsScalar() ? parse_int64(n.Scalar()) : std::nullopt;
    if (!v) type_error(key, "an integer", n);
    if (*v < std::numeric_limits<T>::min() || *v > std::numeric_limits<T>::max()) {
      type_error(key,
                 "an integer in [" + std::to_string(std::numeric_limits<T>::min()) + ", " +
                     std::to_string(std::numeric_limits<T>::max()) + "]",
                 n);
    }
    return static_cast<T>(*v);
  } else if constexpr (std::is_integral_v<T> && std::is_unsigned_v<T>) {
    if (n.IsScalar() && is_non_decimal_integer(n.Scalar())) {
      type_error(key,
                 "an integer in [0, " + std::to_string(std::numeric_limits<T>::max()) + "]" +
                     kPlainDecimalNote,
                 n);
    }
    const auto v = n.IsScalar() ? parse_uint64(n.Scalar()) : std::nullopt;
    if (!v || *v > std::numeric_limits<T>::max()) {
      type_error(key, "an integer in [0, " + std::to_string(std::numeric_limits<T>::max()) + "]",
                 n);
    }
    return static_cast<T>(*v);
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (!n.IsScalar()) type_error(key, "a string", n);
    return n.Scalar();
  } else if constexpr (std::is_same_v<T, std::vector<double>>) {
    if (!n.IsSequence()) type_error(key, "a list of numbers", n);
    std::vector<double> out;
    for (std::size_t i = 0; i < n.size(); ++i) {
      out.push_back(convert<double>(n[i], key + "[" + std::to_string(i) + "]"));
    }
    return out;
  } else {
    static_assert(std::is_same_v<T, std::vector<std::string>>, "unsupported config type");
    if (!n.IsSequence()) type_error(key, "a list of strings", n);
    std::vector<std::string> out;
    for (std::size_t i = 0; i < n.size(); ++i) {
      out.push_back(convert<std::string>(n[i], key + "[" + std::to_string(i) + "]"));
    }
    return out;
  }
}

std::string at_line(const std::string& where, const YAML::Mark& mark) {
  const std::string line = std::to_string(mark.line + 1);
  return where.empty() ? "line " + line : where + ":" + line;
}

YAML::Node load_bounded(const std::string& text, const std::string& origin,
                        const std::string& where) {
  {
    std::istringstream in(text);
    YAML::Parser parser(in);
    ExpandedSize counter(std::max<std::uint64_t>(kMaxExpandedNodes, text.size()));
    try {
      parser.HandleNextDocument(counter);
    } catch (const AliasRefusal& r) {
      throw UsageError(origin + ": the alias at " + at_line(where, r.mark) + " is refused: " +
                       r.reason + "; write the values out instead of nesting aliases");
    }
  }
  return YAML::Load(text);
}

void check_unique(const YAML::Node& n, const std::string& prefix, const std::string& origin,
                  const std::string& where) {
  if (n.IsMap()) {
    std::unordered_map<std::string, YAML::Mark> seen;  // a map may have 10^5 keys
    for (const auto& kv : n) {
      const bool scalar = kv.first.IsScalar();
      const std::string key = scalar ? kv.first.Scalar() : describe_yaml(kv.first);
      const std::string dotted = join_key(prefix, key);
      if (scalar) {
        const auto [it, fresh] = seen.emplace(key, kv.first.Mark());
        if (!fresh) {
          throw UsageError(origin + ": duplicate key '" + dotted + "' at " +
                           at_line(where, kv.first.Mark()) + " (first given at " +
                           at_line(where, it->second) + "); give each key once");
        }
      }
      check_unique(kv.second, dotted, origin, where);
    }
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i)
      check_unique(n[i], prefix + "[" + std::to_string(i) + "]", origin, where);
  }
}

// Block style for maps, flow for lists of scalars, whatever style the input used, so that the
// resolved config.yaml reads the same however the overrides were spelled.
void restyle(YAML::Node n) {
  if (n.IsMap()) {
    n.SetStyle(YAML::EmitterStyle::Block);
    for (auto kv : n) restyle(kv.second);
  } else if (n.IsSequence()) {
    bool scalars = true;
    for (auto e : n) {
      restyle(e);
      scalars = scalars && (e.IsScalar() || e.IsNull());
    }
    n.SetStyle(scalars ? YAML::EmitterStyle::Flow : YAML::EmitterStyle::Block);
  }
}

}  // namespace

namespace {

// Replaces every "!open"-tagged default by null (an open node) in `defaults`, after `root`
// (a clone) has kept its value with the tag removed.
void open_tagged(YAML::Node defaults, YAML::Node root) {
  if (!defaults.IsMap()) return;
  for (auto kv : defaults) {
    const std::string key = kv.first.Scalar();
    YAML::Node d = kv.second;
    if (d.Tag() == "!open") {
      YAML::Node value = YAML::Clone(d);
      value.SetTag("");
      root[key] = value;
      defaults[key] = YAML::Node(YAML::NodeType::Null);
    } else if (d.IsMap()) {
      open_tagged(d, root[key]);
    }
  }
}

}  // namespace

Config::Config(YAML::Node defaults) : defaults_(YAML::Clone(defaults)) {
  if (!defaults_.IsDefined() || defaults_.IsNull()) defaults_ = YAML::Node(YAML::NodeType::Map);
  if (!defaults_.IsMap())
    fail("Config: the defaults must be a map, got " + describe_yaml(defaults_));
  root_ = YAML::Clone(defaults_);
  open_tagged(defaults_, root_);
}

Config::Config(const Config& other)
    : defaults_(YAML::Clone(other.defaults_)), root_(YAML::Clone(other.root_)) {}

Config& Config::operator=(const Config& other) {
  if (this != &other) {
    // reset() repoints the handles; plain Node assignment would write into the shared tree
    defaults_.reset(YAML::Clone(other.defaults_));
    root_.reset(YAML::Clone(other.root_));
  }
  return *this;
}

Config::Config(Config&& other) noexcept {
  defaults_.reset(other.defaults_);
  root_.reset(other.root_);
}

Config& Config::operator=(Config&& other) noexcept {
  if (this != &other) {
    defaults_.reset(other.defaults_);
    root_.reset(other.root_);
  }
  return *this;
}

void Config::merge_file(const std::string& path) {
  // A config is a few kB; parsing a 20 MB one takes seconds and GBs before a key is checked.
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > kMaxConfigBytes) {
    throw UsageError("config file '" + path + "' is " + std::to_string(bytes) +
                     " bytes; the limit is " + std::to_string(kMaxConfigBytes) +
                     " (large data belongs in a CSV or MDP file that a key names)");
  }
  merge_node(load_yaml_file(path, "config file"), "file '" + path + "'");
}

void Config::merge_node(const YAML::Node& node, const std::string& origin) {
  if (!node.IsDefined() || node.IsNull()) return;  // an empty file changes nothing
  if (!node.IsMap()) {
    throw UsageError("config from " + origin + ": expected a map of keys at the top level, got " +
                     describe_yaml(node));
  }
  merge_map(defaults_, root_, node, "", origin);
}

void Config::merge_map(const YAML::Node& def, YAML::Node cur, const YAML::Node& over,
                       const std::string& prefix, const std::string& origin) {
  for (const auto& kv : over) {
    const std::string key = kv.first.Scalar();
    const std::string dotted = join_key(prefix, key);
    const YAML::Node d = def[key];
    if (!d.IsDefined()) {
      throw UsageError("unknown config key '" + dotted + "' (from " + origin + "); " +
                       allowed_keys(def, prefix));
    }
    merge_value(d, cur, key, kv.second, dotted, origin);
  }
}

void Config::merge_value(const YAML::Node& def, YAML::Node parent, const std::string& key,
                         const YAML::Node& over, const std::string& dotted,
                         const std::string& origin) {
  const std::string where = "config key '" + dotted + "' (from " + origin + "): ";
  if (def.IsNull()) {
    parent[key] = YAML::Clone(over);  // an open node: any shape is accepted
  } else if (def.IsMap()) {
    if (!over.IsDefined() || over.IsNull()) return;  // "key:" with everything commented out
    if (!over.IsMap()) {
      throw UsageError(where + "expected a map, got " + describe_yaml(over) + "; " +
                       allowed_keys(def, dotted));
    }
    merge_map(def, parent[key], over, dotted, origin);
  } else if (def.IsSequence()) {
    if (!over.IsSequence()) throw UsageError(where + "expected a list, got " + describe_yaml(over));
    parent[key] = YAML::Clone(over);
  } else {
    if (!over.IsScalar()) {
      throw UsageError(where + "expected a single value, got " + describe_yaml(over));
    }
    parent[key] = YAML::Clone(over);
  }
}

void Config::set(const std::string& assignment, const std::string& flag) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos) {
    throw UsageError(flag + " '" + assignment + "': expected KEY=VALUE (for example gp.noise=0.1)");
  }
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  const std::string origin = flag + " " + assignment;
  if (key.empty()) throw UsageError(flag + " '" + assignment + "': the key is empty");
  if (text.size() > kMaxConfigBytes) {
    throw UsageError(flag + " " + key + "=...: the value is " + std::to_string(text.size()) +
                     " bytes; the limit is " + std::to_string(kMaxConfigBytes));
  }
  YAML::Node value;
  try {
    value = load_bounded(text, origin, "");
  } catch (const YAML::Exception& e) {
    throw UsageError(flag + " '" + assignment + "': invalid YAML value: " + e.msg);
  }
  check_unique_keys(value, origin, "");
  const std::vector<std::string> parts = split_key(key);

  YAML::Node def;
  def.reset(defaults_);
  YAML::Node cur;
  cur.reset(root_);
  std::string prefix;
  std::size_t i = 0;
  // Walk the defaults while they are maps, so every key on the way must be a known one.
  for (; i < parts.size(); ++i) {
    const YAML::Node& cdef = def;
    const std::string dotted = join_key(prefix, parts[i]);
    if (!cdef.IsMap()) break;
    const YAML::Node d = cdef[parts[i]];
    if (!d.IsDefined()) {
      throw UsageError("unknown config key '" + dotted + "' (from " + origin + "); " +
                       allowed_keys(cdef, prefix));
    }
    if (i + 1 == parts.size()) {
      merge_value(d, cur, parts[i], value, dotted, origin);
      return;
    }
    def.reset(d);
    cur.reset(cur[parts[i]]);
    prefix = dotted;
  }
  if (!def.IsNull()) {
    throw UsageError("config key '" + prefix + "' is " + describe_yaml(def) + ", not a map, so '" +
                     key + "' does not exist (from " + origin + ")");
  }
  // Inside an open node: edit the current value in place, creating maps on the way.
  for (; i < parts.size(); ++i) {
    if (cur.IsNull()) cur = YAML::Node(YAML::NodeType::Map);
    if (!cur.IsMap()) {
      throw UsageError("config key '" + prefix + "' holds " + describe_yaml(cur) +
                       ", not a map, so '" + key + "' cannot be set (from " + origin + ")");
    }
    if (i + 1 == parts.size()) {
      cur[parts[i]] = YAML::Clone(value);
      return;
    }
    const YAML::Node& ccur = cur;
    if (!ccur[parts[i]].IsDefined()) cur[parts[i]] = YAML::Node(YAML::NodeType::Map);
    cur.reset(cur[parts[i]]);
    prefix = join_key(prefix, parts[i]);
  }
}

YAML::Node Config::lookup(const std::string& dotted_key) const {
  const std::vector<std::string> parts = split_key(dotted_key);
  YAML::Node cur;
  cur.reset(root_);
  std::string prefix;
  for (const auto& part : parts) {
    const YAML::Node& ccur = cur;
    const std::string dotted = join_key(prefix, part);
    if (!ccur.IsMap() || !ccur[part].IsDefined()) {
      throw UsageError("config key '" + dotted_key + "' does not exist" +
                       (ccur.IsMap() ? " (" + allowed_keys(ccur, prefix) + ")" : ""));
    }
    cur.reset(ccur[part]);
    prefix = dotted;
  }
  return cur;
}

bool Config::has(const std::string& dotted_key) const {
  try {
    lookup(dotted_key);
    return true;
  } catch (const UsageError&) {
    return false;
  }
}

YAML::Node Config::node(const std::string& dotted_key) const {
  return YAML::Clone(lookup(dotted_key));
}

template <class T>
T Config::get(const std::string& dotted_key) const {
  return convert<T>(lookup(dotted_key), dotted_key);
}

std::int64_t Config::get_integer(const std::string& dotted_key, std::int64_t lo,
                                 std::int64_t hi) const {
  lookup(dotted_key);  // an unknown key is refused as such
  const auto dot = dotted_key.rfind('.');
  if (dot == std::string::npos) return OptionsReader(root_, "").integer(dotted_key, lo, hi);
  const std::string parent = dotted_key.substr(0, dot);
  return OptionsReader(lookup(parent), parent).integer(dotted_key.substr(dot + 1), lo, hi);
}

std::string Config::to_yaml_string() const {
  YAML::Node copy = YAML::Clone(root_);
  restyle(copy);
  YAML::Emitter out;
  out << copy;
  return std::string(out.c_str()) + "\n";
}

template double Config::get<double>(const std::string&) const;
template int Config::get<int>(const std::string&) const;
template long Config::get<long>(const std::string&) const;
template long long Config::get<long long>(const std::string&) const;
template unsigned long Config::get<unsigned long>(const std::string&) const;
template unsigned long long Config::get<unsigned long long>(const std::string&) const;
template bool Config::get<bool>(const std::string&) const;
template std::string Config::get<std::string>(const std::string&) const;
template std::vector<double> Config::get<std::vector<double>>(const std::string&) const;
template std::vector<std::string> Config::get<std::vector<std::string>>(const std::string&) const;

YAML::Node load_yaml_file(const std::string& path, const std::string& what) {
  require_regular_file(path, what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError("cannot read " + what + " '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  YAML::Node node;
  try {
    node = load_bounded(text.str(), what + " '" + path + "'", path);
  } catch (const YAML::Exception& e) {
    throw UsageError(what + " '" + path + "' line " + std::to_string(e.mark.line + 1) +
                     ", column " + std::to_string(e.mark.column + 1) + ": invalid YAML: " + e.msg);
  }
  check_unique_keys(node, what + " '" + path + "'", path);
  return node;
}

YAML::Node load_yaml_text(const std::string& text, const std::string& origin) {
  YAML::Node node;
  try {
    node = load_bounded(text, origin, "");
  } catch (const YAML::Exception& e) {
    throw UsageError(origin + ": invalid YAML at line " + std::to_string(e.mark.line + 1) +
                     ", column " + std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  check_unique_keys(node, origin, "");
  return node;
}

void check_unique_keys(const YAML::Node& node, const std::string& origin,
                       const std::string& where) {
  check_unique(node, "", origin, where);
}

std::string describe_yaml(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "null";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  return "a map";
}

}  // namespace maxinfo::core
