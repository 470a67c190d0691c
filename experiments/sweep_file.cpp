// The sweep file's reader: each top-level key of the YAML checked and read into a SweepSpec, and
// the checks its values share with compare's flags and sweep.yaml (seeds, cpus, Slurm memory/time).
#include "experiments/sweep_file.hpp"

#include <algorithm>
#include <iterator>
#include <regex>
#include <set>
#include <sstream>

#include "maxinfo/core/config.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"
#include "maxinfo/core/options.hpp"

namespace maxinfo::experiments {
namespace fs = std::filesystem;
namespace {

// Splits "a,b,{c: 1, d: 2},[1,2]" at top-level commas (not inside brackets, braces or quotes).
std::vector<std::string> split_values(const std::string& text) {
  std::vector<std::string> out;
  std::string cur;
  int depth = 0;
  char quote = 0;
  for (char c : text) {
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if (c == ']' || c == '}') {
      --depth;
    } else if (c == ',' && depth == 0) {
      out.push_back(cur);
      cur.clear();
      continue;
    }
    cur += c;
  }
  out.push_back(cur);
  return out;
}

std::uint64_t parse_seed(const YAML::Node& n, const std::string& where) {
  return parse_seed_text(n.IsScalar() ? n.Scalar() : sweep_yaml_text(n), where);
}

std::vector<std::string> axis_points(const YAML::Node& list, const std::string& where) {
  if (!list.IsSequence())
    usage_fail(where + ": expected a list of values, e.g. [0.25, 0.5], got " +
               sweep_yaml_text(list));
  if (list.size() == 0) usage_fail(where + ": an empty list (an empty grid)");
  std::vector<std::string> out;
  for (const YAML::Node& v : list) out.push_back(sweep_yaml_text(v));
  return out;
}

}  // namespace

// A YAML value as the text --set parses back into the same value (flow style, quoted if needed).
std::string sweep_yaml_text(const YAML::Node& node) {
  YAML::Emitter e;
  e << YAML::Flow << node;
  return e.c_str();
}

void check_sweep_axes(const std::vector<SweepAxis>& axes, const std::string& origin) {
  if (axes.empty())
    usage_fail(origin +
               ": an empty grid: give vary: {KEY: [V1, V2, ...]} (or zip: for paired lists)");
  std::set<std::string> seen;
  for (const SweepAxis& a : axes) {
    if (a.points.empty()) usage_fail(origin + ": key '" + a.keys.front() + "' has no values");
    for (const std::string& k : a.keys) {
      if (k == "seed")
        usage_fail(origin +
                   ": key 'seed' cannot be varied; list the seeds with seeds: [..] or "
                   "replicates: N (compare: --seeds)");
      if (!seen.insert(k).second)
        usage_fail(origin + ": key '" + k + "' is varied twice; give each key one list");
    }
  }
  // A key varied inside another varied key ('arms' and 'arms.count') would make a cell's value
  // depend on the order of the sets; it also lets expand_sweep check each value once.
  for (auto it = seen.begin(); it != seen.end(); ++it)
    for (auto jt = std::next(it); jt != seen.end() && jt->rfind(*it, 0) == 0; ++jt)
      if ((*jt)[it->size()] == '.')
        usage_fail(origin + ": key '" + *jt + "' lies inside the varied key '" + *it +
                   "'; vary one or the other");
}

std::uint64_t parse_seed_text(const std::string& s, const std::string& where) {
  // plain decimal digits only: no sign (so "-1" is never 2^64 - 1), no 0x, no exponent
  const bool digits =
      !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (digits && core::is_non_decimal_integer(s))  // 010: C and YAML would read eight
    usage_fail(where + ": '" + s + "' is not a seed (an integer in [0, 18446744073709551615]" +
               core::kPlainDecimalNote + ")");
  if (digits)
    if (const auto v = core::parse_uint64(s)) return *v;
  usage_fail(where + ": '" + s + "' is not a seed (an integer in [0, 18446744073709551615])");
}

std::string experiment_of_command(const std::string& command, const std::string& origin) {
  if (command == "bandit") return "bandit";
  if (command == "tabular run" || command == "tabular") return "tabular";
  if (command == "deep train" || command == "deep") return "deep";
  usage_fail(origin + ": key 'command' = '" + command +
             "': expected one of bandit, tabular run, deep train");
}

SweepAxis parse_vary_option(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    usage_fail("--vary '" + text +
               "': expected KEY=V1,V2,... (for example "
               "policy.eps-maxinfo.epsilon.alpha=0.25,0.333,0.5)");
  }
  SweepAxis a{{text.substr(0, eq)}, {}};
  for (const std::string& v : split_values(text.substr(eq + 1))) {
    if (v.empty()) usage_fail("--vary '" + text + "': an empty value in the list");
    a.points.push_back({v});
  }
  return a;
}

namespace {

// The sweep file's top-level keys are known ones; its command names an experiment.
void read_sweep_command(const YAML::Node& doc, SweepSpec& spec) {
  if (!doc.IsMap()) usage_fail(spec.origin + ": expected a map (command, vary, seeds, ...)");
  static const std::vector<std::string> allowed = {
      "command", "config",     "base",      "vary",        "zip",      "seeds",
      "labels",  "replicates", "resources", "description", "normalize"};
  for (const auto& kv : doc) {
    const std::string key = kv.first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      usage_fail(spec.origin + ": unknown key '" + key + "'; allowed: " + list);
    }
  }
  if (!doc["command"])
    usage_fail(spec.origin + ": key 'command' is missing (bandit, tabular run or deep train)");
  if (!doc["command"].IsScalar())
    usage_fail(spec.origin + ": key 'command' = " + sweep_yaml_text(doc["command"]) +
               ": expected one of bandit, tabular run, deep train, got " +
               core::describe_yaml(doc["command"]));
  spec.command = doc["command"].Scalar();
  spec.experiment = experiment_of_command(spec.command, spec.origin);
  if (spec.command == "tabular") spec.command = "tabular run";
  if (spec.command == "deep") spec.command = "deep train";
}

// The base layers: the file named by 'config' (relative to the sweep file), then 'base'.
void read_sweep_base(const YAML::Node& doc, const fs::path& file, SweepSpec& spec) {
  auto add_layer = [&](YAML::Node node, const std::string& origin) {
    if (node.IsNull()) return;
    if (!node.IsMap()) usage_fail(origin + ": expected a map of config keys");
    YAML::Node copy = YAML::Clone(node);
    if (copy["experiment"]) {
      const std::string e = copy["experiment"].Scalar();
      if (e != spec.experiment)
        usage_fail(origin + ": 'experiment: " + e + "' contradicts command '" + spec.command + "'");
      if (spec.experiment != "tabular") copy.remove("experiment");
    }
    spec.base.push_back({copy, origin});
  };
  if (const YAML::Node c = doc["config"]) {
    if (!c.IsScalar()) usage_fail(spec.origin + ": key 'config': expected a file path");
    fs::path p = c.Scalar();
    if (p.is_relative()) p = file.parent_path() / p;
    add_layer(core::load_yaml_file(p.string(), "config file"), "file '" + p.string() + "'");
  }
  if (const YAML::Node b = doc["base"]) add_layer(b, spec.origin + " key 'base'");
}

// The grid: one axis per 'vary' key, and one zipped axis of the 'zip' keys.
void read_sweep_axes(const YAML::Node& doc, SweepSpec& spec) {
  if (const YAML::Node v = doc["vary"]) {
    if (!v.IsMap()) usage_fail(spec.origin + ": key 'vary': expected a map KEY: [V1, V2, ...]");
    for (const auto& kv : v) {
      const std::string key = kv.first.Scalar();
      SweepAxis a{{key}, {}};
      for (const std::string& p : axis_points(kv.second, spec.origin + " vary key '" + key + "'"))
        a.points.push_back({p});
      spec.axes.push_back(std::move(a));
    }
  }
  if (const YAML::Node z = doc["zip"]) {
    if (!z.IsMap() || z.size() == 0)
      usage_fail(spec.origin + ": key 'zip': expected a map KEY: [V1, V2, ...] of equal lengths");
    SweepAxis a;
    std::vector<std::vector<std::string>> lists;
    for (const auto& kv : z) {
      const std::string key = kv.first.Scalar();
      lists.push_back(axis_points(kv.second, spec.origin + " zip key '" + key + "'"));
      if (lists.back().size() != lists.front().size()) {
        usage_fail(spec.origin + ": zip key '" + key + "' has " +
                   std::to_string(lists.back().size()) + " values, key '" + a.keys.front() +
                   "' has " + std::to_string(lists.front().size()) + "; zip lists pair up");
      }
      a.keys.push_back(key);
    }
    for (std::size_t i = 0; i < lists.front().size(); ++i) {
      std::vector<std::string> point;
      for (const auto& l : lists) point.push_back(l[i]);
      a.points.push_back(std::move(point));
    }
    spec.axes.push_back(std::move(a));
  }
  check_sweep_axes(spec.axes, spec.origin);
}

// A count the sweep file gives (replicates, resources.cpus): an integer in [1, hi] read by
// core::OptionsReader::integer, as every config key is (2.5, 0x10, 010 and 1e3 are refused), and
// written as plain digits (its "+3" and " 3" too). Refusals name the file in front of the
// standard "config key 'KEY': expected WHAT, got 'VALUE'".
std::int64_t sweep_count(const YAML::Node& map, const std::string& where, const std::string& key,
                         std::int64_t hi, const std::string& origin) {
  const core::OptionsReader r(map, where);
  try {
    const YAML::Node v = r.node(key);
    if (v.IsScalar() && v.Scalar().find_first_of("+ \t") != std::string::npos)
      r.refuse(key, "an integer in [1, " + std::to_string(hi) + "]");
    return r.integer(key, 1, hi);
  } catch (const UsageError& e) {
    usage_fail(origin + ": " + e.what());
  }
}

// The variants' labels, the seeds (listed, or a count from the base's seed), the resources.
void read_sweep_labels_and_seeds(const YAML::Node& doc, SweepSpec& spec) {
  if (const YAML::Node l = doc["labels"]) {
    if (!l.IsSequence() || l.size() == 0)
      usage_fail(spec.origin + ": key 'labels': expected a list of names, one per variant");
    std::set<std::string> seen;
    for (const YAML::Node& v : l) {
      const std::string name = v.IsScalar() ? v.Scalar() : sweep_yaml_text(v);
      if (name.empty() || !seen.insert(name).second)
        usage_fail(spec.origin + ": key 'labels': '" + name + "' is empty or listed twice");
      spec.labels.push_back(name);
    }
  }
  if (doc["seeds"] && doc["replicates"])
    usage_fail(spec.origin + ": give seeds: [..] or replicates: N, not both");
  if (const YAML::Node s = doc["seeds"]) {
    if (!s.IsSequence() || s.size() == 0)
      usage_fail(spec.origin + ": key 'seeds': expected a non-empty list of integers");
    std::set<std::uint64_t> seen;
    for (const YAML::Node& v : s) {
      const std::uint64_t seed = parse_seed(v, spec.origin + " key 'seeds'");
      if (!seen.insert(seed).second)
        usage_fail(spec.origin + ": key 'seeds': seed " + std::to_string(seed) +
                   " is listed twice");
      spec.seeds.push_back(seed);
    }
  }
  if (doc["replicates"]) spec.replicates = sweep_count(doc, "", "replicates", 100000, spec.origin);
}

// Slurm's resources per cell: cpus, mem, time.
void read_sweep_resources(const YAML::Node& doc, SweepSpec& spec) {
  if (const YAML::Node res = doc["resources"]) {
    if (!res.IsMap()) usage_fail(spec.origin + ": key 'resources': expected {cpus, mem, time}");
    for (const auto& kv : res) {
      const std::string key = kv.first.Scalar();
      const std::string val =
          kv.second.IsScalar() ? kv.second.Scalar() : sweep_yaml_text(kv.second);
      if (key == "cpus") {
        spec.resources.cpus = sweep_count(res, "resources", "cpus", 4096, spec.origin);
      } else if (key == "mem") {
        spec.resources.mem = check_slurm_memory(val, spec.origin + " key 'resources.mem'");
      } else if (key == "time") {
        spec.resources.time = check_slurm_time(val, spec.origin + " key 'resources.time'");
      } else {
        usage_fail(spec.origin + ": unknown key 'resources." + key + "'; allowed: cpus, mem, time");
      }
    }
  }
}

}  // namespace

SweepSpec read_sweep_file(const fs::path& file) {
  SweepSpec spec;
  spec.origin = "sweep file '" + file.string() + "'";
  const YAML::Node doc = core::load_yaml_file(file.string(), "sweep file");
  read_sweep_command(doc, spec);
  read_sweep_base(doc, file, spec);
  read_sweep_axes(doc, spec);
  read_sweep_labels_and_seeds(doc, spec);
  read_sweep_resources(doc, spec);
  if (const YAML::Node n = doc["normalize"]) spec.normalize = parse_normalize(n, spec.origin);
  return spec;
}

std::int64_t parse_cpus(const std::string& text, const std::string& where) {
  const bool digits =
      !text.empty() && text.size() <= 5 &&
      std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
  const std::int64_t v = digits ? core::parse_int64(text).value_or(0) : 0;
  if (v < 1 || v > 4096) usage_fail(where + " = '" + text + "': expected an integer in [1, 4096]");
  return v;
}

std::string check_slurm_memory(const std::string& text, const std::string& where) {
  static const std::regex re("^[0-9]+[KMGT]?$");
  if (!std::regex_match(text, re) || text.front() == '0')
    usage_fail(where + " = '" + text + "': expected Slurm memory such as 500M, 4G or 16000");
  return text;
}

std::string check_slurm_time(const std::string& text, const std::string& where) {
  // minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS
  static const std::regex re("^([0-9]+-[0-9]+(:[0-9]+){0,2}|[0-9]+(:[0-9]+){0,2})$");
  const std::string expected =
      "': expected a Slurm time such as 30, 01:30:00 or 1-12:00:00 (D-HH:MM:SS) of at most " +
      std::to_string(kMaxSlurmDays) + " days";
  if (!std::regex_match(text, re)) usage_fail(where + " = '" + text + expected);
  // The fields as Slurm reads them; each is bounded before it is added, so 20 digits cannot wrap.
  std::vector<std::int64_t> parts;
  std::int64_t days = 0;
  std::string rest = text;
  if (const auto dash = text.find('-'); dash != std::string::npos) {
    rest = text.substr(dash + 1);
    const std::string d = text.substr(0, dash);
    days = d.size() <= 9 ? core::parse_int64(d).value_or(-1) : -1;
    if (days < 0 || days > kMaxSlurmDays) usage_fail(where + " = '" + text + expected);
  }
  std::stringstream fields(rest);
  for (std::string f; std::getline(fields, f, ':');) {
    const std::int64_t v = f.size() <= 9 ? core::parse_int64(f).value_or(-1) : -1;
    if (v < 0) usage_fail(where + " = '" + text + expected);
    parts.push_back(v);
  }
  // without days: M, M:S, H:M:S; with days: D-H, D-H:M, D-H:M:S
  std::int64_t seconds = days * 86400;
  const bool with_days = text.find('-') != std::string::npos;
  const std::vector<std::int64_t> scale = with_days ? std::vector<std::int64_t>{3600, 60, 1}
                                          : parts.size() == 1 ? std::vector<std::int64_t>{60}
                                          : parts.size() == 2
                                              ? std::vector<std::int64_t>{60, 1}
                                              : std::vector<std::int64_t>{3600, 60, 1};
  for (std::size_t i = 0; i < parts.size(); ++i) seconds += parts[i] * scale[i];
  if (seconds > kMaxSlurmDays * 86400) usage_fail(where + " = '" + text + expected);
  return text;
}

}  // namespace maxinfo::experiments
