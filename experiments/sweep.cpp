// Sweep expansion, cell execution and collection (experiments/sweep.hpp).
#include "experiments/sweep.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <limits>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <tuple>

#include <nlohmann/json.hpp>

#include "experiments/plot.hpp"
#include "experiments/sweep_report.hpp"
#include "maxinfo/core/csv.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"
#include "maxinfo/core/statistics.hpp"

namespace maxinfo::experiments {
namespace fs = std::filesystem;
namespace {

// A YAML value as the text --set parses back into the same value (flow style, quoted if needed).
std::string yaml_text(const YAML::Node& node) {
  YAML::Emitter e;
  e << YAML::Flow << node;
  return e.c_str();
}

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
  return parse_seed_text(n.IsScalar() ? n.Scalar() : yaml_text(n), where);
}

std::vector<std::string> axis_points(const YAML::Node& list, const std::string& where) {
  if (!list.IsSequence())
    usage_fail(where + ": expected a list of values, e.g. [0.25, 0.5], got " + yaml_text(list));
  if (list.size() == 0) usage_fail(where + ": an empty list (an empty grid)");
  std::vector<std::string> out;
  for (const YAML::Node& v : list) out.push_back(yaml_text(v));
  return out;
}

void check_axes(const std::vector<SweepAxis>& axes, const std::string& origin) {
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

std::string cell_folder_name(std::size_t id, std::size_t n) {
  std::size_t width = 3;
  for (std::size_t m = n > 0 ? n - 1 : 0; m >= 1000; m /= 10) ++width;
  std::ostringstream s;
  s << "cells/" << std::setw(static_cast<int>(width)) << std::setfill('0') << id;
  return s.str();
}

void apply_base(core::Config& cfg, const SweepSpec& spec) {
  for (const auto& layer : spec.base) cfg.merge_node(layer.config, layer.origin);
  for (const std::string& s : spec.sets) cfg.set(s);
}

// Every dotted key of a resolved config with its value as YAML text (maps walked, lists and
// scalars whole).
void flatten(const YAML::Node& node, const std::string& prefix,
             std::map<std::string, std::string>& out) {
  if (node.IsMap() && node.size() > 0) {
    for (const auto& kv : node)
      flatten(kv.second, prefix.empty() ? kv.first.Scalar() : prefix + "." + kv.first.Scalar(),
              out);
    return;
  }
  out[prefix] = yaml_text(node);
}

// How the config in file (read over defaults, as a resumed run reads it) differs from planned:
// the first key whose value differs, or why the file cannot be read; "" when they agree.
std::string config_difference(const fs::path& file, const core::Config& planned,
                              const YAML::Node& defaults) {
  core::Config found{YAML::Clone(defaults)};
  try {
    found.merge_file(file.string());
  } catch (const Error& e) {
    return std::string("it cannot be read: ") + e.what();
  }
  std::map<std::string, std::string> a, b;
  flatten(found.root(), "", a);
  flatten(planned.root(), "", b);
  for (const auto& [key, value] : b) {
    const auto it = a.find(key);
    if (it == a.end()) return "key '" + key + "' is missing; the plan has " + value;
    if (it->second != value)
      return "key '" + key + "' = " + it->second + " there, " + value + " in the plan";
  }
  for (const auto& [key, value] : a)
    if (!b.count(key)) return "key '" + key + "' = " + value + " is not in the plan";
  return "";
}

// A count or index written by plan: plain decimal digits, at most 9 of them.
std::size_t plain_index(const std::string& text, const std::string& where) {
  const bool digits =
      !text.empty() && text.size() <= 9 &&
      std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (!digits || core::is_non_decimal_integer(text))
    usage_fail(where + " = '" + text + "': expected a non-negative integer" +
               (digits ? core::kPlainDecimalNote : ""));
  return static_cast<std::size_t>(*core::parse_uint64(text));
}

// Why j is not a cell result as write_cell_result writes it ("" when it is one): every field
// collect reads is present with its type, each score's mean is a finite number, and a curve's
// lists have one entry per x. NaN is written as null, so null stands for it where allowed.
std::string result_problem(const nlohmann::json& j) {
  // A value as a message shows it: scalars as written, a list or map by its type only (dump()
  // recurses, and a crafted file nests deep enough to overflow the stack).
  const auto shown = [](const nlohmann::json& v) {
    return v.is_structured() ? std::string("a ") + v.type_name() : v.dump();
  };
  if (!j.is_object()) return "not a JSON object";
  for (const char* k : {"x_label", "y_label", "metric"})
    if (j.contains(k) && !j.at(k).is_string()) return std::string("'") + k + "' is not a string";
  if (j.contains("higher_is_better") && !j.at("higher_is_better").is_boolean())
    return "'higher_is_better' is not true or false";
  auto number_or_null = [](const nlohmann::json& v) { return v.is_number() || v.is_null(); };
  auto count = [](const nlohmann::json& v) {
    return v.is_number_integer() && v.get<std::int64_t>() >= 1;
  };
  if (!j.contains("scores") || !j.at("scores").is_array() || j.at("scores").empty())
    return "no list 'scores'";
  std::size_t i = 0;
  for (const auto& sc : j.at("scores")) {
    const std::string at = "scores[" + std::to_string(i++) + "]";
    if (!sc.is_object() || !sc.contains("method") || !sc.at("method").is_string())
      return at + " has no method";
    if (!sc.contains("n") || !count(sc.at("n"))) return at + ".n is not a positive integer";
    if (!sc.contains("mean") || !sc.at("mean").is_number() ||
        !std::isfinite(sc.at("mean").get<double>()))
      return at + ".mean = " + (sc.contains("mean") ? shown(sc.at("mean")) : "(none)") +
             ": expected a finite number";
    if (!sc.contains("se") || !number_or_null(sc.at("se"))) return at + ".se is not a number";
    if (sc.contains("per_replicate")) {
      const auto& per = sc.at("per_replicate");
      if (!per.is_object()) return at + ".per_replicate is not a map";
      for (const auto& [name, values] : per.items()) {
        if (!values.is_array()) return at + ".per_replicate." + name + " is not a list";
        for (const auto& v : values)
          if (!number_or_null(v)) return at + ".per_replicate." + name + " holds " + shown(v);
      }
    }
  }
  if (!j.contains("curves") || !j.at("curves").is_array()) return "no list 'curves'";
  i = 0;
  for (const auto& c : j.at("curves")) {
    const std::string at = "curves[" + std::to_string(i++) + "]";
    if (!c.is_object() || !c.contains("method") || !c.at("method").is_string())
      return at + " has no method";
    if (!c.contains("n") || !count(c.at("n"))) return at + ".n is not a positive integer";
    for (const char* k : {"x", "mean", "se"})
      if (!c.contains(k) || !c.at(k).is_array() || c.at(k).size() != c.at("x").size())
        return at + "." + k + " is not a list as long as x";
    for (const auto& x : c.at("x"))
      if (!x.is_number() || !std::isfinite(x.get<double>()))
        return at + ".x holds " + shown(x) + ": expected finite numbers";
    for (const char* k : {"mean", "se"})
      for (const auto& v : c.at(k))
        if (!number_or_null(v)) return at + "." + k + " holds " + shown(v);
  }
  return "";
}

}  // namespace

nlohmann::json read_cell_result(const fs::path& file, std::string& problem) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    problem = fs::exists(file, ec) ? "not a regular file" : "missing";
    return nullptr;
  }
  // A cell writes a few hundred KiB at most (kCellCurvePoints per curve).
  constexpr std::uintmax_t kMaxResultBytes = 16u << 20;
  if (const std::uintmax_t bytes = fs::file_size(file, ec); !ec && bytes > kMaxResultBytes) {
    problem = std::to_string(bytes) + " bytes, more than a cell writes (at most " +
              std::to_string(kMaxResultBytes) + ")";
    return nullptr;
  }
  std::ifstream in(file);
  if (!in) {
    problem = std::string("cannot be read: ") + std::strerror(errno);
    return nullptr;
  }
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    problem = std::string("not valid JSON (") + e.what() + ")";
    return nullptr;
  }
  problem = result_problem(j);
  return problem.empty() ? j : nlohmann::json(nullptr);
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
      "command", "config", "base",       "vary",      "zip",
      "seeds",   "labels", "replicates", "resources", "description"};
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
    usage_fail(spec.origin + ": key 'command' = " + yaml_text(doc["command"]) +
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
  check_axes(spec.axes, spec.origin);
}

// The variants' labels, the seeds (listed, or a count from the base's seed), the resources.
void read_sweep_labels_and_seeds(const YAML::Node& doc, SweepSpec& spec) {
  if (const YAML::Node l = doc["labels"]) {
    if (!l.IsSequence() || l.size() == 0)
      usage_fail(spec.origin + ": key 'labels': expected a list of names, one per variant");
    std::set<std::string> seen;
    for (const YAML::Node& v : l) {
      const std::string name = v.IsScalar() ? v.Scalar() : yaml_text(v);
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
  if (const YAML::Node r = doc["replicates"]) {
    const std::string t = r.IsScalar() ? r.Scalar() : yaml_text(r);
    const bool digits = !t.empty() && t.size() <= 6 && std::all_of(t.begin(), t.end(), [](char c) {
      return c >= '0' && c <= '9';
    });
    const bool octal_looking = digits && core::is_non_decimal_integer(t);
    const std::int64_t n = digits && !octal_looking ? core::parse_int64(t).value_or(0) : 0;
    if (n < 1 || n > 100000)
      usage_fail(spec.origin + ": key 'replicates' = '" + t +
                 "': expected an integer in [1, 100000] (the number of seeds)" +
                 (octal_looking ? core::kPlainDecimalNote : ""));
    spec.replicates = n;
  }
}

// Slurm's resources per cell: cpus, mem, time.
void read_sweep_resources(const YAML::Node& doc, SweepSpec& spec) {
  if (const YAML::Node res = doc["resources"]) {
    if (!res.IsMap()) usage_fail(spec.origin + ": key 'resources': expected {cpus, mem, time}");
    for (const auto& kv : res) {
      const std::string key = kv.first.Scalar();
      const std::string val = kv.second.IsScalar() ? kv.second.Scalar() : yaml_text(kv.second);
      if (key == "cpus") {
        spec.resources.cpus = parse_cpus(val, spec.origin + " key 'resources.cpus'");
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
  return spec;
}

std::int64_t parse_cpus(const std::string& text, const std::string& where) {
  const bool digits =
      !text.empty() && text.size() <= 5 &&
      std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
  const std::int64_t v = digits ? std::stoll(text) : 0;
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

namespace {

// The number of grid points, refused (naming each axis) when the grid times the seeds is over
// kMaxSweepCells: each factor is checked against the limit before any product, so the count can
// neither allocate a huge plan nor wrap round to a small one.
std::size_t grid_size(const SweepSpec& spec) {
  const std::size_t n_seeds =
      spec.seeds.empty() ? static_cast<std::size_t>(std::max<std::int64_t>(1, spec.replicates))
                         : spec.seeds.size();
  std::size_t n = 1;
  bool too_many = n_seeds > kMaxSweepCells;
  for (const SweepAxis& a : spec.axes) {
    if (a.points.size() > kMaxSweepCells || n > kMaxSweepCells / a.points.size())
      too_many = true;
    else
      n *= a.points.size();
  }
  if (!too_many && n <= kMaxSweepCells / n_seeds) return n;
  std::string grid;
  for (std::size_t k = 0; k < spec.axes.size(); ++k) {
    if (k == 6) {
      grid += " x ... (" + std::to_string(spec.axes.size() - 6) + " more keys)";
      break;
    }
    const SweepAxis& a = spec.axes[k];
    grid += (k ? " x " : "") + a.keys.front() + (a.keys.size() > 1 ? " (zip)" : "") + " (" +
            std::to_string(a.points.size()) + " values)";
  }
  usage_fail(spec.origin + ": the grid " + grid + " x " + std::to_string(n_seeds) +
             " seeds is more than " + std::to_string(kMaxSweepCells) + " cells; at most " +
             std::to_string(kMaxSweepCells) + " cells (Slurm's default MaxArraySize is 1001)");
}

// The grid's variants in order (the last axis fastest), labelled KEY=VALUE, ... or by 'labels'.
std::vector<SweepVariant> grid_variants(const SweepSpec& spec, std::size_t n) {
  std::vector<SweepVariant> variants;
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t rest = i;
    SweepVariant v;
    for (std::size_t k = spec.axes.size(); k-- > 0;) {
      const SweepAxis& a = spec.axes[k];
      const std::vector<std::string>& point = a.points[rest % a.points.size()];
      rest /= a.points.size();
      for (std::size_t j = a.keys.size(); j-- > 0;)
        v.sets.insert(v.sets.begin(), a.keys[j] + "=" + point[j]);
    }
    for (const auto& s : v.sets) v.label += (v.label.empty() ? "" : ", ") + s;
    variants.push_back(std::move(v));
  }
  if (!spec.labels.empty()) {
    if (spec.labels.size() != variants.size())
      usage_fail(spec.origin + ": key 'labels' has " + std::to_string(spec.labels.size()) +
                 " names for " + std::to_string(variants.size()) + " variants");
    for (std::size_t i = 0; i < variants.size(); ++i) variants[i].label = spec.labels[i];
  }
  return variants;
}

// The cells' seeds: the listed ones, or `replicates` seeds from the base's seed on.
std::vector<std::uint64_t> sweep_seeds(const SweepSpec& spec, const YAML::Node& defaults) {
  std::vector<std::uint64_t> seeds = spec.seeds;
  if (seeds.empty()) {
    core::Config cfg{YAML::Clone(defaults)};
    apply_base(cfg, spec);
    const auto base_seed = cfg.get<std::uint64_t>("seed");
    const std::int64_t r = std::max<std::int64_t>(1, spec.replicates);
    if (base_seed > std::numeric_limits<std::uint64_t>::max() - static_cast<std::uint64_t>(r - 1))
      usage_fail(spec.origin + ": key 'replicates' = '" + std::to_string(r) + "' from seed " +
                 std::to_string(base_seed) +
                 ": expected seed + replicates - 1 at most 18446744073709551615 (the seeds "
                 "would wrap round to 0); give a smaller seed or list the seeds with seeds: [..]");
    for (std::int64_t k = 0; k < r; ++k) seeds.push_back(base_seed + static_cast<std::uint64_t>(k));
  }
  return seeds;
}

// Every value of every axis is checked once, set in turn on one resolved base: no varied key
// lies inside another (check_axes), so whether a cell's sets apply depends on each set alone,
// and a grid of 1000 cells costs its 2 x 32 values, not 1000 resolved configs.
void check_axis_values(const SweepSpec& spec, const YAML::Node& defaults) {
  core::Config cfg{YAML::Clone(defaults)};
  apply_base(cfg, spec);
  for (const SweepAxis& a : spec.axes)
    for (const std::vector<std::string>& point : a.points)
      for (std::size_t j = 0; j < a.keys.size(); ++j)
        cfg.set(a.keys[j] + "=" + point[j],
                spec.vary_flag.empty() ? spec.origin + " vary" : spec.vary_flag);
}

}  // namespace

SweepPlan expand_sweep(SweepSpec spec, const YAML::Node& defaults) {
  check_axes(spec.axes, spec.origin);
  SweepPlan plan;
  plan.variants = grid_variants(spec, grid_size(spec));
  // Every variant resolves (unknown keys, wrong types) before anything runs; its seed is the
  // base's unless the spec lists seeds.
  const std::vector<std::uint64_t> seeds = sweep_seeds(spec, defaults);
  check_axis_values(spec, defaults);
  const std::size_t n_cells = plan.variants.size() * seeds.size();
  if (n_cells > kMaxSweepCells)
    usage_fail(spec.origin + ": " + std::to_string(plan.variants.size()) + " variants x " +
               std::to_string(seeds.size()) + " seeds = " + std::to_string(n_cells) +
               " cells; at most " + std::to_string(kMaxSweepCells));
  for (std::size_t v = 0; v < plan.variants.size(); ++v)
    for (std::uint64_t s : seeds) {
      const std::size_t id = plan.cells.size();
      plan.cells.push_back({id, v, s, cell_folder_name(id, n_cells)});
    }
  spec.seeds = seeds;
  spec.replicates = 0;
  plan.spec = std::move(spec);
  return plan;
}

core::Config cell_config(const SweepPlan& plan, const SweepCell& cell, YAML::Node defaults) {
  core::Config cfg{std::move(defaults)};
  apply_base(cfg, plan.spec);
  for (const std::string& s : plan.variants.at(cell.variant).sets)
    cfg.set(s, plan.spec.vary_flag.empty() ? plan.spec.origin + " vary" : plan.spec.vary_flag);
  cfg.set("seed=" + std::to_string(cell.seed));
  return cfg;
}

YAML::Node plan_to_yaml(const SweepPlan& plan) {
  YAML::Node y(YAML::NodeType::Map);
  y["format"] = "maxinfo sweep 1";
  y["command"] = plan.spec.command;
  y["experiment"] = plan.spec.experiment;
  y["origin"] = plan.spec.origin;
  YAML::Node base(YAML::NodeType::Sequence);
  for (const auto& layer : plan.spec.base) {
    YAML::Node l(YAML::NodeType::Map);
    l["origin"] = layer.origin;
    l["config"] = YAML::Clone(layer.config);
    base.push_back(l);
  }
  y["base"] = base;
  YAML::Node sets(YAML::NodeType::Sequence);
  for (const auto& s : plan.spec.sets) sets.push_back(s);
  y["sets"] = sets;
  YAML::Node axes(YAML::NodeType::Sequence);
  for (const SweepAxis& a : plan.spec.axes) {
    YAML::Node an(YAML::NodeType::Map);
    for (const auto& k : a.keys) an["keys"].push_back(k);
    for (const auto& p : a.points) {
      YAML::Node pn(YAML::NodeType::Sequence);
      for (const auto& v : p) pn.push_back(v);
      an["points"].push_back(pn);
    }
    axes.push_back(an);
  }
  y["axes"] = axes;
  YAML::Node seeds(YAML::NodeType::Sequence);
  for (std::uint64_t s : plan.spec.seeds) seeds.push_back(std::to_string(s));
  y["seeds"] = seeds;
  y["resources"]["cpus"] = plan.spec.resources.cpus;
  y["resources"]["mem"] = plan.spec.resources.mem;
  y["resources"]["time"] = plan.spec.resources.time;
  YAML::Node variants(YAML::NodeType::Sequence);
  for (const SweepVariant& v : plan.variants) {
    YAML::Node vn(YAML::NodeType::Map);
    vn["label"] = v.label;
    for (const auto& s : v.sets) vn["sets"].push_back(s);
    variants.push_back(vn);
  }
  y["variants"] = variants;
  YAML::Node cells(YAML::NodeType::Sequence);
  for (const SweepCell& c : plan.cells) {
    YAML::Node cn(YAML::NodeType::Map);
    cn["id"] = c.id;
    cn["variant"] = c.variant;
    cn["seed"] = std::to_string(c.seed);
    cn["folder"] = c.folder;
    cells.push_back(cn);
  }
  y["cells"] = cells;
  return y;
}

namespace {

// sweep.yaml's spec: command, base layers, sets, axes, seeds and resources (checked again).
SweepSpec spec_from_plan_yaml(const YAML::Node& y, const fs::path& file) {
  SweepSpec spec;
  spec.command = y["command"].Scalar();
  spec.experiment = y["experiment"].Scalar();
  spec.origin = y["origin"].Scalar();
  for (const YAML::Node& l : y["base"])
    spec.base.push_back({YAML::Clone(l["config"]), l["origin"].Scalar()});
  for (const YAML::Node& s : y["sets"]) spec.sets.push_back(s.Scalar());
  for (const YAML::Node& a : y["axes"]) {
    SweepAxis axis;
    for (const YAML::Node& k : a["keys"]) axis.keys.push_back(k.Scalar());
    for (const YAML::Node& p : a["points"]) {
      std::vector<std::string> point;
      for (const YAML::Node& v : p) point.push_back(v.Scalar());
      axis.points.push_back(std::move(point));
    }
    spec.axes.push_back(std::move(axis));
  }
  for (const YAML::Node& s : y["seeds"])
    spec.seeds.push_back(parse_seed_text(s.Scalar(), file.string() + " key 'seeds'"));
  spec.resources.cpus =
      parse_cpus(y["resources"]["cpus"].Scalar(), file.string() + " key 'resources.cpus'");
  if (!y["resources"]["time"].Scalar().empty())
    check_slurm_time(y["resources"]["time"].Scalar(), file.string() + " key 'resources.time'");
  if (!y["resources"]["mem"].Scalar().empty())
    check_slurm_memory(y["resources"]["mem"].Scalar(), file.string() + " key 'resources.mem'");
  spec.resources.mem = y["resources"]["mem"].Scalar();
  spec.resources.time = y["resources"]["time"].Scalar();
  return spec;
}

// sweep.yaml's variants and cells; a cell whose id, variant or folder is not the plan's is
// refused, so a damaged file never points a cell (which a rerun clears) anywhere else.
void grid_from_plan_yaml(const YAML::Node& y, const fs::path& file, SweepPlan& plan) {
  for (const YAML::Node& v : y["variants"]) {
    SweepVariant variant{v["label"].Scalar(), {}};
    for (const YAML::Node& s : v["sets"]) variant.sets.push_back(s.Scalar());
    plan.variants.push_back(std::move(variant));
  }
  const std::size_t n_cells = y["cells"].size();
  if (n_cells == 0 || n_cells > kMaxSweepCells || plan.variants.empty())
    usage_fail(file.string() + ": damaged sweep.yaml: it lists " + std::to_string(n_cells) +
               " cells and " + std::to_string(plan.variants.size()) +
               " variants (a plan has 1 to " + std::to_string(kMaxSweepCells) +
               " cells); plan it again with maxinfo sweep plan FILE --out DIR --force");
  for (const YAML::Node& c : y["cells"]) {
    const std::string where = file.string() + " cell " + std::to_string(plan.cells.size());
    const std::size_t id = plain_index(c["id"].Scalar(), where + " key 'id'");
    const std::size_t variant = plain_index(c["variant"].Scalar(), where + " key 'variant'");
    plan.cells.push_back({id, variant, parse_seed_text(c["seed"].Scalar(), where + " key 'seed'"),
                          c["folder"].Scalar()});
    if (id != plan.cells.size() - 1 || variant >= plan.variants.size() ||
        plan.cells.back().folder != cell_folder_name(id, n_cells))
      usage_fail(file.string() + ": cell " + std::to_string(plan.cells.size() - 1) +
                 " is inconsistent (id, variant or folder)");
  }
}

}  // namespace

SweepPlan read_plan(const fs::path& dir) {
  const fs::path file = dir / "sweep.yaml";
  if (!fs::exists(file))
    usage_fail("'" + dir.string() +
               "' is not a sweep folder (no sweep.yaml; make one with "
               "maxinfo sweep plan FILE --out DIR)");
  const YAML::Node y = core::load_yaml_file(file.string(), "sweep.yaml");
  SweepPlan plan;
  try {
    if (!y["format"] || y["format"].Scalar() != "maxinfo sweep 1")
      usage_fail(file.string() + ": not a sweep.yaml this maxinfo wrote (format)");
    plan.spec = spec_from_plan_yaml(y, file);
    grid_from_plan_yaml(y, file, plan);
  } catch (const YAML::Exception& e) {
    usage_fail(file.string() + ": damaged sweep.yaml (" + e.msg + ")");
  } catch (const std::logic_error& e) {
    usage_fail(file.string() + ": damaged sweep.yaml (" + e.what() + ")");
  }
  return plan;
}

std::string cell_result_problem(const fs::path& file) {
  std::string problem;
  read_cell_result(file, problem);
  return problem;
}

CellFolderState cell_folder_state(const fs::path& sweep_dir, const SweepCell& cell) {
  const fs::path dir = sweep_dir / cell.folder;
  std::error_code ec;
  if (cell_result_problem(dir / kCellResultFile).empty()) return CellFolderState::done;
  if (fs::is_directory(dir, ec) && !fs::is_empty(dir, ec)) return CellFolderState::started;
  return CellFolderState::empty;
}

void write_cell_result(const fs::path& cell_dir, const ExperimentOutput& out) {
  nlohmann::json j = {{"x_label", out.x_label},
                      {"y_label", out.y_label},
                      {"metric", out.metric_name},
                      {"higher_is_better", out.higher_is_better}};
  nlohmann::json scores = nlohmann::json::array();
  for (const MethodScore& s : out.scores)
    scores.push_back({{"method", s.method},
                      {"mean", s.mean},
                      {"se", s.se},
                      {"n", s.replicates},
                      {"per_replicate", s.per_replicate}});
  j["scores"] = scores;
  nlohmann::json curves = nlohmann::json::array();
  for (const MethodCurve& c : out.curves) {
    // A curve belongs to the score of its method; a deep run labels a single seed's curve
    // "sac (1 seed, s.e. over eval episodes)", which is still the method "sac".
    std::size_t n = 1;
    std::string method = c.method;
    for (const MethodScore& s : out.scores)
      if (c.method == s.method || c.method.rfind(s.method + " (", 0) == 0) {
        n = s.replicates;
        method = s.method;
      }
    // Thinned to at most kCellCurvePoints evenly spaced points and the last: the stride depends
    // only on the curve's length, so every seed of a variant keeps the same x.
    const std::size_t size = c.x.size();
    const std::size_t stride =
        std::max<std::size_t>(1, (size + kCellCurvePoints - 1) / kCellCurvePoints);
    nlohmann::json xs = nlohmann::json::array(), ms = nlohmann::json::array(),
                   ses = nlohmann::json::array();
    for (std::size_t k = 0; k < size; ++k) {
      if (k % stride != 0 && k + 1 != size) continue;
      xs.push_back(c.x[k]);
      ms.push_back(c.mean[k]);
      ses.push_back(c.se[k]);
    }
    curves.push_back({{"method", method}, {"n", n}, {"x", xs}, {"mean", ms}, {"se", ses}});
  }
  j["curves"] = curves;
  core::AtomicFile f(cell_dir / kCellResultFile);
  f.stream() << j.dump() << "\n";
  f.commit();
}

bool run_cell_here(const fs::path& sweep_dir, const SweepPlan& plan, const SweepCell& cell,
                   const Experiment& experiment, const RunContext& ctx) {
  const fs::path dir = sweep_dir / cell.folder;
  if (cell_result_problem(dir / kCellResultFile).empty()) return false;
  core::Config cfg = cell_config(plan, cell, experiment.defaults());
  fs::create_directories(dir);
  ExperimentOutput out;
  // A deep cell whose config.yaml is in place resumes: its seeds continue from their
  // checkpoints (a seed without one starts again), and finished seeds are kept. Resuming runs
  // what that config.yaml says, so it must be the plan's config for this cell; one that is not
  // (edited, emptied, damaged) is not this cell's run, and the cell starts again.
  std::string differs;
  if (experiment.resume && fs::exists(dir / "config.yaml"))
    differs = config_difference(dir / "config.yaml", cfg, experiment.defaults());
  const std::string name = ctx.label.empty() ? "cell " + std::to_string(cell.id) : ctx.label;
  if (!differs.empty()) {
    // Checkpoints are hours of training: neither resumed under another config nor discarded
    // without the user saying so.
    for (const auto& entry : fs::recursive_directory_iterator(dir))
      if (entry.path().filename() == "checkpoint.pt")
        usage_fail(name + ": its config.yaml is not the plan's (" + differs + "), and " +
                   entry.path().string() +
                   " holds training of that config; resuming would continue another run and "
                   "restarting would discard it, so nothing was changed: delete " +
                   dir.string() + " to run the cell again from the start");
    std::cerr << name << ": its config.yaml is not the plan's (" << differs
              << "); its files are cleared and it starts again\n";
  }
  if (experiment.resume && fs::exists(dir / "config.yaml") && differs.empty()) {
    if (!ctx.quiet) std::cerr << ctx.label << ": resuming (each seed from its checkpoint)\n";
    out = experiment.resume(dir, ctx);
  } else {
    // Only this cell writes here: what an interrupted attempt left is cleared, and it reruns
    // (its result is the same: the seed is the cell's, not the attempt's).
    for (const auto& entry : fs::directory_iterator(dir)) fs::remove_all(entry.path());
    core::RunFolder folder = core::RunFolder::create(dir, false);
    out = experiment.run(cfg, folder, ctx);
    folder.commit();
  }
  write_cell_result(dir, out);
  return true;
}

}  // namespace maxinfo::experiments
