#include "experiments/sweep_aggregate.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <set>
#include <sstream>

#include "experiments/plot.hpp"
#include "experiments/sweep_file.hpp"
#include "maxinfo/core/csv.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"
#include "maxinfo/core/rng.hpp"
#include "maxinfo/core/score_aggregates.hpp"

namespace maxinfo::experiments {
namespace {

constexpr const char* kTaskKey = "env.name";
constexpr std::size_t kMinRuns = 5;          // rliable's advice: fewer runs per task, a note
constexpr std::size_t kCurvePoints = 40;     // x values of the IQM-over-steps figure, at most
constexpr std::size_t kProfilePoints = 101;  // taus of the performance profile

// The method a variant stands for across tasks: its label without the task. A default label
// (the variant's KEY=VALUE sets) becomes the values of its sets other than env.name, joined by
// ", " ("maxinfosac, rnd"); a given label loses a '/'-separated part equal to the task.
std::string method_of_variant(const SweepVariant& v, const std::string& task) {
  const std::string prefix = std::string(kTaskKey) + "=";
  auto join = [](const std::vector<std::string>& parts, const std::string& sep) {
    std::string out;
    for (const std::string& p : parts) out += (out.empty() ? "" : sep) + p;
    return out;
  };
  // sweep.yaml keeps the labels, not whether they were given: a default one is the sets joined
  if (v.label == join(v.sets, ", ")) {
    std::vector<std::string> values;
    for (const std::string& s : v.sets)
      if (s.rfind(prefix, 0) != 0) values.push_back(s.substr(s.find('=') + 1));
    return values.empty() ? "default" : join(values, ", ");
  }
  std::vector<std::string> parts;
  std::stringstream in(v.label);
  bool dropped = false;
  for (std::string p; std::getline(in, p, '/');)
    if (!dropped && p == task)
      dropped = true;
    else
      parts.push_back(p);
  return dropped && !parts.empty() ? join(parts, "/") : v.label;
}

// A fixed-point number for markdown; "–" for NaN.
std::string fixed(double v, int digits) {
  if (std::isnan(v)) return "–";
  std::ostringstream o;
  o << std::fixed << std::setprecision(digits) << v;
  return o.str();
}

std::string interval(const core::Estimate& e) {
  return fixed(e.value, 3) + " [" + fixed(e.lower, 3) + ", " + fixed(e.upper, 3) + "]";
}

// One method's normalised runs: scores[t] per task (the method's tasks, in the aggregate's task
// order), the tasks' names, and the curve runs grouped the same way.
struct MethodRuns {
  std::string method;
  std::vector<std::string> tasks;
  core::TaskScores scores;
  std::vector<std::vector<const AggregateRun*>> runs;  // per task, as scores
  std::size_t count = 0;
};

std::vector<MethodRuns> group_runs(const std::vector<AggregateRun>& runs,
                                   const std::vector<std::string>& tasks,
                                   const std::vector<std::string>& methods,
                                   const std::map<std::string, ScoreRange>& ranges) {
  std::vector<MethodRuns> out;
  for (const std::string& m : methods) {
    MethodRuns g;
    g.method = m;
    for (const std::string& t : tasks) {
      std::vector<double> s;
      std::vector<const AggregateRun*> rs;
      for (const AggregateRun& r : runs)
        if (r.method == m && r.task == t) {
          s.push_back(normalised_score(r.final_return, ranges.at(t)));
          rs.push_back(&r);
        }
      if (s.empty()) continue;
      g.count += s.size();
      g.tasks.push_back(t);
      g.scores.push_back(std::move(s));
      g.runs.push_back(std::move(rs));
    }
    out.push_back(std::move(g));
  }
  return out;
}

// The scores of a and b restricted to the tasks both hold.
std::pair<core::TaskScores, core::TaskScores> shared_tasks(const MethodRuns& a,
                                                           const MethodRuns& b) {
  std::pair<core::TaskScores, core::TaskScores> out;
  for (std::size_t i = 0; i < a.tasks.size(); ++i)
    for (std::size_t j = 0; j < b.tasks.size(); ++j)
      if (a.tasks[i] == b.tasks[j]) {
        out.first.push_back(a.scores[i]);
        out.second.push_back(b.scores[j]);
      }
  return out;
}

// The IQM over training steps of one method: at each x that every run with a curve reached
// (at most kCurvePoints of them, evenly spaced, always the last), the IQM of the normalised
// returns with its interval. Tasks without curve runs are left out.
struct CurvePoint {
  double x;
  core::Estimate iqm;
  std::size_t runs;
};
std::vector<CurvePoint> iqm_curve(const MethodRuns& g, const std::map<std::string, ScoreRange>& r,
                                  const core::BootstrapOptions& base, std::size_t method_index) {
  std::set<double> common;
  bool first = true;
  for (const auto& task_runs : g.runs)
    for (const AggregateRun* run : task_runs) {
      if (run->curve.empty()) continue;
      std::set<double> xs;
      for (const auto& [x, y] : run->curve) xs.insert(x);
      if (first) {
        common = std::move(xs);
        first = false;
      } else {
        std::set<double> both;
        std::set_intersection(common.begin(), common.end(), xs.begin(), xs.end(),
                              std::inserter(both, both.begin()));
        common = std::move(both);
      }
    }
  std::vector<double> xs(common.begin(), common.end());
  std::vector<double> picks;
  const std::size_t stride =
      std::max<std::size_t>(1, (xs.size() + kCurvePoints - 1) / kCurvePoints);
  for (std::size_t k = 0; k < xs.size(); ++k)
    if ((xs.size() - 1 - k) % stride == 0) picks.push_back(xs[k]);
  std::vector<CurvePoint> out;
  for (std::size_t k = 0; k < picks.size(); ++k) {
    core::TaskScores s;
    std::size_t n = 0;
    for (std::size_t t = 0; t < g.runs.size(); ++t) {
      std::vector<double> v;
      for (const AggregateRun* run : g.runs[t])
        for (const auto& [x, y] : run->curve)
          if (x == picks[k]) v.push_back(normalised_score(y, r.at(g.tasks[t])));
      n += v.size();
      if (!v.empty()) s.push_back(std::move(v));
    }
    core::BootstrapOptions o = base;
    o.seed = core::derive_seed(base.seed, {4, method_index, k});
    out.push_back({picks[k], core::aggregates_with_intervals(s, o)[2], n});
  }
  return out;
}

// One plot of lines with their interval bands (block i of the data: x, value, lower, upper).
struct BandPlot {
  std::string stem, x_label, y_label, title, extra;  // extra: gnuplot lines before the plot
};
void draw_interval_bands(const core::RunFolder& report, const BandPlot& p,
                         const std::vector<std::string>& titles, const std::string& dat) {
  report.write_text(p.stem + ".dat", dat);
  std::ostringstream body;
  body << "set key outside right top box noenhanced\nset grid\nset xlabel "
       << gnuplot_quote(p.x_label) << "\nset ylabel " << gnuplot_quote(p.y_label) << "\n"
       << p.extra << "set title " << gnuplot_quote(p.title) << " noenhanced\n";
  BandStyle style;
  style.data = p.stem + ".dat";
  style.lower_col = 3;
  style.upper_col = 4;
  style.opacity = 0.15;
  body << mean_se_bands(style, titles);
  render_plot(report, p.stem, body.str(), 1100, 650);
}

// The notes of aggregate.md: few runs on a task, missing tasks, mean curves.
std::vector<std::string> aggregate_notes(const std::vector<MethodRuns>& groups, std::size_t tasks) {
  std::vector<std::string> notes;
  for (const MethodRuns& g : groups) {
    std::string few;
    for (std::size_t t = 0; t < g.tasks.size(); ++t)
      if (g.scores[t].size() < kMinRuns)
        few += (few.empty() ? "" : ", ") + g.tasks[t] + " (" + std::to_string(g.scores[t].size()) +
               ")";
    if (!few.empty())
      notes.push_back(g.method + " has fewer than " + std::to_string(kMinRuns) + " runs on " + few +
                      ": the intervals are wide and unreliable");
    if (g.tasks.size() < tasks)
      notes.push_back(g.method + " has runs on " + std::to_string(g.tasks.size()) + " of " +
                      std::to_string(tasks) +
                      " tasks: its aggregates cover those only, its probabilities of "
                      "improvement the tasks it shares");
    bool mean_curves = false;
    for (const auto& task_runs : g.runs)
      for (const AggregateRun* r : task_runs) mean_curves = mean_curves || r->mean_curve;
    if (mean_curves)
      notes.push_back(g.method +
                      ": a cell of several replicates contributes its mean learning curve as "
                      "one run to the IQM over steps");
  }
  return notes;
}

// aggregate.csv and aggregate.md's tables of the four aggregates and the probabilities of
// improvement.
void write_aggregate_table(const core::RunFolder& report, const std::vector<MethodRuns>& groups,
                           const AggregateSettings& settings, const core::BootstrapOptions& base,
                           std::size_t tasks, std::ostringstream& md) {
  core::AtomicFile file(report.path() / "aggregate.csv");
  core::CsvWriter csv(file.stream(), {"statistic", "method", "versus", "value", "ci_lower",
                                      "ci_upper", "tasks", "runs", "resamples"});
  md << "Aggregates of the normalised final evaluation return across " << tasks << " task"
     << (tasks == 1 ? "" : "s") << ", with 95% stratified bootstrap intervals ("
     << settings.resamples << " resamples of the runs within each task, seed " << settings.seed
     << "). Higher is better, except the optimality gap:\n\n"
        "| method | tasks | runs | mean | median | IQM | optimality gap |\n"
        "|---|---|---|---|---|---|---|\n";
  for (std::size_t m = 0; m < groups.size(); ++m) {
    const MethodRuns& g = groups[m];
    core::BootstrapOptions o = base;
    o.seed = core::derive_seed(base.seed, {1, m});
    const auto est = core::aggregates_with_intervals(g.scores, o);
    md << "| " << g.method << " | " << g.tasks.size() << " | " << g.count;
    for (std::size_t k = 0; k < core::kAggregates; ++k) {
      csv.write(std::string(core::aggregate_name(static_cast<core::Aggregate>(k))), g.method, "",
                est[k].value, est[k].lower, est[k].upper, g.tasks.size(), g.count,
                settings.resamples);
      md << " | " << interval(est[k]);
    }
    md << " |\n";
  }
  if (groups.size() > 1) {
    md << "\nProbability of improvement P(row > column): the chance that a run of the row's "
          "method on a task scores higher than one of the column's, averaged over the tasks both "
          "hold, with its 95% interval:\n\n| P(row > column) |";
    for (const MethodRuns& g : groups) md << " " << g.method << " |";
    md << "\n|---|";
    for (std::size_t j = 0; j < groups.size(); ++j) md << "---|";
    md << "\n";
    for (std::size_t i = 0; i < groups.size(); ++i) {
      md << "| " << groups[i].method << " |";
      for (std::size_t j = 0; j < groups.size(); ++j) {
        const auto [x, y] = shared_tasks(groups[i], groups[j]);
        if (i == j || x.empty()) {
          md << " – |";
          continue;
        }
        core::BootstrapOptions o = base;
        o.seed = core::derive_seed(base.seed, {2, i, j});
        const core::Estimate e = core::probability_of_improvement_interval(x, y, o);
        std::size_t n = 0;
        for (const auto& t : x) n += t.size();
        csv.write("probability_of_improvement", groups[i].method, groups[j].method, e.value,
                  e.lower, e.upper, x.size(), n, settings.resamples);
        md << " " << interval(e) << " |";
      }
      md << "\n";
    }
  }
  file.commit();
}

// aggregate_profiles.csv and its plot, over a tau grid spanning [0, 1] and every score.
void write_profiles(const core::RunFolder& report, const std::vector<MethodRuns>& groups,
                    const core::BootstrapOptions& base) {
  double lo = 0.0, hi = 1.0;
  for (const MethodRuns& g : groups)
    for (const auto& t : g.scores)
      for (double v : t) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
  std::vector<double> taus;
  for (std::size_t k = 0; k < kProfilePoints; ++k)
    taus.push_back(lo + (hi - lo) * static_cast<double>(k) / (kProfilePoints - 1));
  {
    core::AtomicFile pf(report.path() / "aggregate_profiles.csv");
    core::CsvWriter pcsv(pf.stream(), {"method", "tau", "fraction", "ci_lower", "ci_upper"});
    std::ostringstream dat;
    std::vector<std::string> titles;
    for (std::size_t m = 0; m < groups.size(); ++m) {
      core::BootstrapOptions o = base;
      o.seed = core::derive_seed(base.seed, {3, m});
      const auto p = core::performance_profile(groups[m].scores, taus, o);
      dat << "# " << gnuplot_line(groups[m].method) << "\n";
      for (std::size_t k = 0; k < taus.size(); ++k) {
        pcsv.write(groups[m].method, taus[k], p[k].value, p[k].lower, p[k].upper);
        dat << core::format_double(taus[k]) << " " << core::format_double(p[k].value) << " "
            << core::format_double(p[k].lower) << " " << core::format_double(p[k].upper) << "\n";
      }
      dat << "\n\n";
      titles.push_back(groups[m].method);
    }
    pf.commit();
    draw_interval_bands(
        report,
        {"aggregate_profiles", "normalised score τ", "fraction of runs with score > τ",
         "performance profiles (95% stratified bootstrap bands)", "set yrange [0:1.02]\n"},
        titles, dat.str());
  }
}

// aggregate_curves.csv, its plot, and aggregate.md's table of the IQM at up to 6 steps.
void write_iqm_curves(const core::RunFolder& report, const std::vector<MethodRuns>& groups,
                      const std::map<std::string, ScoreRange>& ranges,
                      const core::BootstrapOptions& base, std::ostringstream& md) {
  {
    core::AtomicFile cf(report.path() / "aggregate_curves.csv");
    core::CsvWriter ccsv(cf.stream(), {"method", "x", "iqm", "ci_lower", "ci_upper", "runs"});
    std::ostringstream dat;
    std::vector<std::string> titles;
    std::vector<std::vector<CurvePoint>> curves;
    for (std::size_t m = 0; m < groups.size(); ++m) {
      curves.push_back(iqm_curve(groups[m], ranges, base, m));
      if (curves.back().empty()) continue;
      dat << "# " << gnuplot_line(groups[m].method) << "\n";
      for (const CurvePoint& c : curves.back()) {
        ccsv.write(groups[m].method, c.x, c.iqm.value, c.iqm.lower, c.iqm.upper, c.runs);
        dat << core::format_double(c.x) << " " << core::format_double(c.iqm.value) << " "
            << core::format_double(c.iqm.lower) << " " << core::format_double(c.iqm.upper) << "\n";
      }
      dat << "\n\n";
      titles.push_back(groups[m].method);
    }
    cf.commit();
    if (!titles.empty())
      draw_interval_bands(
          report,
          {"aggregate_iqm", "agent steps", "IQM of normalised return",
           "interquartile mean over runs and tasks (95% stratified bootstrap band)", ""},
          titles, dat.str());
    // the IQM at up to 6 x of the longest curve, for aggregate.md
    std::size_t longest = 0;
    for (std::size_t m = 0; m < curves.size(); ++m)
      if (curves[m].size() > curves[longest].size()) longest = m;
    if (!curves.empty() && !curves[longest].empty()) {
      std::vector<double> xs;
      const auto& c = curves[longest];
      const std::size_t stride = std::max<std::size_t>(1, (c.size() + 5) / 6);
      for (std::size_t k = 0; k < c.size(); ++k)
        if ((c.size() - 1 - k) % stride == 0) xs.push_back(c[k].x);
      md << "\nIQM of the normalised evaluation return at agent steps (95% interval):\n\n"
            "| method |";
      for (double x : xs) md << " " << core::format_double(x) << " |";
      md << "\n|---|";
      for (std::size_t k = 0; k < xs.size(); ++k) md << "---|";
      md << "\n";
      for (std::size_t m = 0; m < groups.size(); ++m) {
        md << "| " << groups[m].method << " |";
        for (double x : xs) {
          const auto it = std::find_if(curves[m].begin(), curves[m].end(),
                                       [&](const CurvePoint& p) { return p.x == x; });
          md << " " << (it == curves[m].end() ? "–" : interval(it->iqm)) << " |";
        }
        md << "\n";
      }
    }
  }
}

// A cell's task: env.name of the config.yaml its run wrote, else of the variant's sets, else of
// the sweep's sets and base layers (the last one that names it); "" when none does.
std::string task_of_cell(const std::filesystem::path& sweep_dir, const SweepPlan& plan,
                         const SweepCell& cell) {
  const std::filesystem::path config = sweep_dir / cell.folder / "config.yaml";
  std::error_code ec;
  if (std::filesystem::exists(config, ec)) {
    try {
      const YAML::Node c = YAML::LoadFile(config.string());
      if (c["env"] && c["env"]["name"] && c["env"]["name"].IsScalar())
        return c["env"]["name"].Scalar();
    } catch (const YAML::Exception&) {
    }
  }
  const std::string prefix = std::string(kTaskKey) + "=";
  auto from_sets = [&](const std::vector<std::string>& sets) {
    std::string found;
    for (const std::string& s : sets)
      if (s.rfind(prefix, 0) == 0) found = s.substr(prefix.size());
    return found;
  };
  if (std::string t = from_sets(plan.variants[cell.variant].sets); !t.empty()) return t;
  if (std::string t = from_sets(plan.spec.sets); !t.empty()) return t;
  for (auto l = plan.spec.base.rbegin(); l != plan.spec.base.rend(); ++l)
    if (l->config["env"] && l->config["env"]["name"] && l->config["env"]["name"].IsScalar())
      return l->config["env"]["name"].Scalar();
  return "";
}

}  // namespace

std::vector<AggregateRun> aggregate_runs(const SweepPlan& plan,
                                         const std::vector<std::optional<nlohmann::json>>& results,
                                         const std::filesystem::path& sweep_dir) {
  std::vector<AggregateRun> out;
  for (std::size_t i = 0; i < plan.cells.size() && i < results.size(); ++i) {
    if (!results[i]) continue;
    const SweepCell& cell = plan.cells[i];
    const std::string task = task_of_cell(sweep_dir, plan, cell);
    if (task.empty()) {
      std::cerr << "note: cell " << cell.id << " of " << sweep_dir.string()
                << " is left out of the aggregate: its task is unknown (no config.yaml naming "
                   "env.name in its folder)\n";
      continue;
    }
    const std::string method = method_of_variant(plan.variants[cell.variant], task);
    const nlohmann::json& j = *results[i];
    for (const auto& s : j.at("scores")) {
      std::vector<double> finals;
      if (s.contains("per_replicate") && s.at("per_replicate").contains("final_return")) {
        for (const auto& v : s.at("per_replicate").at("final_return"))
          if (v.is_number()) finals.push_back(v.get<double>());
      } else {
        finals.push_back(s.at("mean").get<double>());
      }
      std::vector<std::pair<double, double>> curve;
      bool mean_curve = false;
      for (const auto& c : j.at("curves")) {
        if (c.at("method") != s.at("method")) continue;
        mean_curve = c.at("n").get<double>() > 1.0;
        for (std::size_t k = 0; k < c.at("x").size(); ++k)
          if (c.at("x")[k].is_number() && c.at("mean")[k].is_number())
            curve.emplace_back(c.at("x")[k].get<double>(), c.at("mean")[k].get<double>());
      }
      for (std::size_t r = 0; r < finals.size(); ++r)
        // a mean curve of several replicates counts once, with the cell's first replicate
        out.push_back({task, method, finals[r],
                       r == 0 ? curve : std::vector<std::pair<double, double>>{}, mean_curve});
    }
  }
  return out;
}

AggregateSummary write_aggregate(const core::RunFolder& report,
                                 const std::vector<AggregateRun>& runs,
                                 const AggregateSettings& settings) {
  AggregateSummary sum;
  for (const AggregateRun& r : runs) {
    if (std::find(sum.tasks.begin(), sum.tasks.end(), r.task) == sum.tasks.end())
      sum.tasks.push_back(r.task);
    if (std::find(sum.methods.begin(), sum.methods.end(), r.method) == sum.methods.end())
      sum.methods.push_back(r.method);
  }
  if (runs.empty()) return sum;
  std::map<std::string, ScoreRange> ranges;
  for (const std::string& t : sum.tasks) {
    if (const auto it = settings.normalize.find(t); it != settings.normalize.end())
      ranges[t] = it->second;
    else if (const auto r = find_score_range(t))
      ranges[t] = *r;
    else
      sum.unnormalised.push_back(t);
  }
  if (!sum.unnormalised.empty()) return sum;

  const std::vector<MethodRuns> groups = group_runs(runs, sum.tasks, sum.methods, ranges);
  sum.notes = aggregate_notes(groups, sum.tasks.size());
  const core::BootstrapOptions base{
      .resamples = settings.resamples, .seed = settings.seed, .confidence = 0.95};
  std::ostringstream md;
  write_aggregate_table(report, groups, settings, base, sum.tasks.size(), md);
  write_profiles(report, groups, base);
  write_iqm_curves(report, groups, ranges, base, md);
  md << "\nScores are normalised per task as (return − low) / (high − low):\n\n"
        "| task | low | high | source |\n|---|---|---|---|\n";
  for (const std::string& t : sum.tasks)
    md << "| " << t << " | " << core::format_double(ranges.at(t).low) << " | "
       << core::format_double(ranges.at(t).high) << " | " << ranges.at(t).source << " |\n";
  if (!sum.notes.empty()) {
    md << "\nNotes:\n\n";
    for (const std::string& n : sum.notes) md << "- " << n << "\n";
  }
  report.write_text("aggregate.md", md.str());
  sum.written = true;
  return sum;
}

}  // namespace maxinfo::experiments
