// The cell stage: one cell run in this process (a deep cell resumes from its checkpoints when
// its config.yaml is the plan's), and its sweep_result.json written and validated.
#include "experiments/sweep_cell.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>

#include <nlohmann/json.hpp>

#include "experiments/sweep_report.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/run_folder.hpp"

namespace maxinfo::experiments {
namespace fs = std::filesystem;
namespace {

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
  out[prefix] = sweep_yaml_text(node);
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
