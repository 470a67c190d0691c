#include "experiments/sweep_report.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "experiments/plot.hpp"
#include "maxinfo/core/csv.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"
#include "maxinfo/core/statistics.hpp"

namespace maxinfo::experiments {
namespace fs = std::filesystem;

void Pool::add(double n_b, double mean_b, double se_b) {
  // a cell's sample variance is se² n, its sum of squares (n − 1) se² n
  const double ss_b = n_b > 1.0 && std::isfinite(se_b) ? (n_b - 1.0) * se_b * se_b * n_b : 0.0;
  ++cells;
  if (n == 0.0) {
    n = n_b;
    mean = mean_b;
    ss = ss_b;
    return;
  }
  const double total = n + n_b, d = mean_b - mean;
  mean += d * n_b / total;
  ss += ss_b + d * d * n * n_b / total;
  n = total;
}

double Pool::se() const {
  return n > 1.0 ? std::sqrt(ss / (n - 1.0) / n) : 0.0;
}

namespace {

double json_number(const nlohmann::json& v) {
  return v.is_number() ? v.get<double>() : std::nan("");
}

// The pools of method m in a variant's list, added in first-seen order.
MethodPools& method_pools(std::vector<MethodPools>& methods, const std::string& m) {
  for (MethodPools& p : methods)
    if (p.method == m) return p;
  methods.push_back({m, {}, {}, {}});
  return methods.back();
}

// Adds one done cell's result j to the pools of its variant v.
void pool_one_cell(const nlohmann::json& j, std::size_t v, SweepPools& out) {
  std::vector<MethodPools>& methods = out.methods[v];
  std::vector<std::pair<std::size_t, const nlohmann::json*>> replicate_values;
  for (const auto& s : j.at("scores")) {
    MethodPools& p = method_pools(methods, s.at("method").get<std::string>());
    p.score.add(s.at("n").get<double>(), json_number(s.at("mean")), json_number(s.at("se")));
    if (s.contains("per_replicate")) {
      replicate_values.push_back(
          {static_cast<std::size_t>(&p - methods.data()), &s.at("per_replicate")});
      for (const auto& [metric, values] : s.at("per_replicate").items())
        for (const auto& x : values)
          if (std::isfinite(json_number(x))) p.metrics[metric].add(1.0, json_number(x), 0.0);
    }
  }
  for (std::size_t a = 0; a < replicate_values.size(); ++a)
    for (std::size_t b = a + 1; b < replicate_values.size(); ++b)
      for (const auto& [metric, va] : replicate_values[a].second->items()) {
        if (!replicate_values[b].second->contains(metric)) continue;
        const auto& vb = replicate_values[b].second->at(metric);
        if (va.size() != vb.size()) continue;
        Pool& d = out.paired[v][{metric, replicate_values[a].first, replicate_values[b].first}];
        for (std::size_t r = 0; r < va.size(); ++r) {
          const double diff = json_number(va[r]) - json_number(vb[r]);
          if (std::isfinite(diff)) d.add(1.0, diff, 0.0);
        }
      }
  for (const auto& c : j.at("curves")) {
    MethodPools& p = method_pools(methods, c.at("method").get<std::string>());
    const double n = c.at("n").get<double>();
    const auto& xs = c.at("x");
    const auto& ms = c.at("mean");
    const auto& ses = c.at("se");
    for (std::size_t k = 0; k < xs.size(); ++k)
      p.curve[json_number(xs[k])].add(n, json_number(ms[k]), json_number(ses[k]));
  }
}

// Reads every cell's result, writing one row per cell (done or not) to cells_csv when given; a
// result that is not one write_cell_result wrote (empty, damaged, a non-finite mean) is an
// unfinished cell, left out with a note on stderr.
std::vector<std::optional<nlohmann::json>> read_cell_results(const fs::path& sweep_dir,
                                                             const SweepPlan& plan,
                                                             core::CsvWriter* cells_csv) {
  std::vector<std::optional<nlohmann::json>> results;
  for (const SweepCell& cell : plan.cells) {
    const fs::path file = sweep_dir / cell.folder / kCellResultFile;
    std::string problem;
    nlohmann::json j = read_cell_result(file, problem);
    const bool is_done = problem.empty();
    if (cells_csv != nullptr)
      cells_csv->write(cell.id, plan.variants[cell.variant].label, std::to_string(cell.seed),
                       cell.folder, is_done);
    if (!is_done && problem != "missing")
      std::cerr << "note: cell " << cell.id << " is left out: " << file.string() << ": " << problem
                << " (rerun the cell: maxinfo sweep cell " << sweep_dir.string() << " " << cell.id
                << ")\n";
    results.push_back(is_done ? std::optional<nlohmann::json>(std::move(j)) : std::nullopt);
  }
  return results;
}

// compare.csv: the ranking, one row per (variant, method).
void write_compare_csv(const core::RunFolder& report, const SweepPlan& plan, const SweepPools& p,
                       const SweepRanking& k) {
  core::AtomicFile file(report.path() / "compare.csv");
  core::CsvWriter csv(
      file.stream(), {"rank", "variant", "method", p.metric + "_mean", p.metric + "_se", "ci_lower",
                      "ci_upper", "replicates", "cells", "cells_planned"});
  for (std::size_t i = 0; i < k.order.size(); ++i) {
    const RankedRow& r = k.rows[k.order[i]];
    csv.write(i + 1, plan.variants[r.variant].label, r.pools->method, r.pools->score.mean,
              r.pools->score.se(), r.lower, r.upper, static_cast<std::int64_t>(r.pools->score.n),
              r.pools->score.cells, p.planned[r.variant]);
  }
  file.commit();
}

// curves.csv, and the same curves as gnuplot blocks (comparison.dat) with their titles.
std::pair<std::string, std::vector<std::string>> write_curves_csv(const core::RunFolder& report,
                                                                  const SweepPlan& plan,
                                                                  const SweepRanking& k) {
  std::ostringstream dat;
  std::vector<std::string> titles;
  core::AtomicFile file(report.path() / "curves.csv");
  core::CsvWriter csv(file.stream(), {"variant", "method", "x", "mean", "se", "n"});
  for (const RankedRow& r : k.rows) {
    const std::string& label = plan.variants[r.variant].label;
    dat << "# " << gnuplot_line(label + " | " + r.pools->method) << "\n";  // one line
    for (const auto& [x, q] : r.pools->curve) {
      csv.write(label, r.pools->method, x, q.mean, q.se(), static_cast<std::int64_t>(q.n));
      dat << core::format_double(x) << " " << core::format_double(q.mean) << " "
          << core::format_double(q.se()) << "\n";
    }
    dat << "\n\n";
    titles.push_back(label + " | " + r.pools->method);
  }
  file.commit();
  return {dat.str(), titles};
}

// metrics.csv (per-replicate values pooled) and paired.csv (paired differences).
void write_metrics_and_paired_csv(const core::RunFolder& report, const SweepPlan& plan,
                                  const SweepRanking& k) {
  {
    core::AtomicFile file(report.path() / "metrics.csv");
    core::CsvWriter csv(file.stream(), {"variant", "method", "metric", "n", "mean", "se"});
    for (const RankedRow& r : k.rows)
      for (const auto& [metric, q] : r.pools->metrics)
        csv.write(plan.variants[r.variant].label, r.pools->method, metric,
                  static_cast<std::int64_t>(q.n), q.mean, q.se());
    file.commit();
  }
  core::AtomicFile file(report.path() / "paired.csv");
  core::CsvWriter csv(file.stream(), {"variant", "metric", "method_a", "method_b", "pairs",
                                      "mean_difference", "se", "t", "p_two_sided"});
  for (const PairRow& r : k.pairs)
    csv.write(plan.variants[r.variant].label, r.metric, r.a, r.b, static_cast<std::int64_t>(r.n),
              r.mean, r.se, r.t, r.p);
  file.commit();
}

// v with p digits after the point, or `nan_text` for NaN.
std::string fixed_digits(double v, int p, const char* nan_text) {
  if (std::isnan(v)) return nan_text;
  std::ostringstream o;
  o << std::fixed << std::setprecision(p) << v;
  return o.str();
}

std::string md(double v, int p) {
  return fixed_digits(v, p, "–");
}

// summary.md's table of the curves at up to 6 evenly spaced x of the longest curve.
void curves_markdown(const SweepPlan& plan, const SweepPools& p, const SweepRanking& k,
                     std::ostringstream& m) {
  std::vector<double> xs;
  for (const RankedRow& r : k.rows)
    if (r.pools->curve.size() > xs.size()) {
      xs.clear();
      for (const auto& [x, q] : r.pools->curve) xs.push_back(x);
    }
  if (xs.empty()) return;
  // every stride-th point counted back from the last (eval every 1000 to 10000: 2000, 4000,
  // ..., 10000), at most 6
  std::vector<double> picks;
  const std::size_t stride = (xs.size() + 5) / 6;
  for (std::size_t i = xs.size(); i >= stride && picks.size() < 6; i -= stride)
    picks.insert(picks.begin(), xs[i - 1]);
  m << "\n" << p.y_label << " (mean ± s.e.) at " << p.x_label << ":\n\n| variant | method |";
  for (double x : picks) m << " " << core::format_double(x) << " |";
  m << "\n|---|---|";
  for (std::size_t i = 0; i < picks.size(); ++i) m << "---|";
  m << "\n";
  for (const RankedRow& r : k.rows) {
    m << "| " << plan.variants[r.variant].label << " | " << r.pools->method << " |";
    for (double x : picks) {
      const auto it = r.pools->curve.find(x);
      m << " "
        << (it == r.pools->curve.end() ? std::string("–")
                                       : md(it->second.mean, 1) + " ± " + md(it->second.se(), 1))
        << " |";
    }
    m << "\n";
  }
}

// summary.md's table of the per-replicate metrics.
void metrics_markdown(const SweepPlan& plan, const SweepRanking& k, std::ostringstream& m) {
  std::vector<std::string> metric_names;
  for (const RankedRow& r : k.rows)
    for (const auto& [metric, q] : r.pools->metrics)
      if (std::find(metric_names.begin(), metric_names.end(), metric) == metric_names.end())
        metric_names.push_back(metric);
  if (metric_names.empty()) return;
  m << "\nPer-replicate values (mean ± s.e. over replicates × seeds):\n\n| variant | method |";
  for (const auto& name : metric_names) m << " " << name << " |";
  m << "\n|---|---|";
  for (std::size_t i = 0; i < metric_names.size(); ++i) m << "---|";
  m << "\n";
  for (const RankedRow& r : k.rows) {
    m << "| " << plan.variants[r.variant].label << " | " << r.pools->method << " |";
    for (const auto& name : metric_names) {
      const auto it = r.pools->metrics.find(name);
      const int digits = it != r.pools->metrics.end() && std::abs(it->second.mean) < 10 ? 4 : 1;
      m << " "
        << (it == r.pools->metrics.end()
                ? std::string("–")
                : md(it->second.mean, digits) + " ± " + md(it->second.se(), digits))
        << " |";
    }
    m << "\n";
  }
}

// comparison.dat and the comparison plot, last: an interrupted drawing leaves every table in
// place, and the pictures are redrawn from comparison.gp.
void draw_comparison(const core::RunFolder& report, const SweepPlan& plan, const SweepPools& p,
                     const std::string& dat, const std::vector<std::string>& titles) {
  report.write_text("comparison.dat", dat);
  std::ostringstream body;
  body << "set key outside right top box noenhanced\nset grid\nset xlabel "
       << gnuplot_quote(p.x_label) << "\nset ylabel " << gnuplot_quote(p.y_label) << "\nset title "
       << gnuplot_quote(plan.spec.command + ": mean ± s.e. over replicates and seeds (" +
                        std::to_string(p.cells_done) + " of " + std::to_string(p.cells_planned) +
                        " cells)")
       << " noenhanced\n";
  BandStyle style;
  style.data = "comparison.dat";
  style.opacity = 0.15;
  body << mean_se_bands(style, titles);
  render_plot(report, "comparison", body.str(), 1300, 650);
}

// The ranking and the paired differences on stdout.
void print_ranking(const SweepPlan& plan, const SweepPools& p, const SweepRanking& k) {
  auto fixed = [](double v, int digits) { return fixed_digits(v, digits, "-"); };
  std::size_t wv = 7, wm = 6;
  for (const RankedRow& r : k.rows) {
    wv = std::max(wv, plan.variants[r.variant].label.size());
    wm = std::max(wm, r.pools->method.size());
  }
  std::cout << "Ranking by " << p.metric
            << (p.higher_is_better ? " (higher is better" : " (lower is better")
            << "; 95% t intervals over replicates and seeds)\n"
            << std::left << std::setw(6) << "rank" << std::setw(static_cast<int>(wv) + 2)
            << "variant" << std::setw(static_cast<int>(wm) + 2) << "method" << std::right
            << std::setw(22) << (p.metric + " (mean +- se)") << std::setw(24) << "95% interval"
            << std::setw(8) << "cells"
            << "\n";
  for (std::size_t i = 0; i < k.order.size(); ++i) {
    const RankedRow& r = k.rows[k.order[i]];
    std::cout << std::left << std::setw(6) << i + 1 << std::setw(static_cast<int>(wv) + 2)
              << plan.variants[r.variant].label << std::setw(static_cast<int>(wm) + 2)
              << r.pools->method << std::right << std::setw(21)
              << (fixed(r.pools->score.mean, 2) + " +- " + fixed(r.pools->score.se(), 2))
              << std::setw(24) << ("[" + fixed(r.lower, 2) + ", " + fixed(r.upper, 2) + "]")
              << std::setw(8)
              << (std::to_string(r.pools->score.cells) + "/" + std::to_string(p.planned[r.variant]))
              << "\n";
  }
  if (!k.pairs.empty()) {
    std::cout << "Paired differences a - b over replicates x seeds (same problem draw; "
                 "paired.csv)\n";
    for (const PairRow& r : k.pairs) {
      std::ostringstream pv;
      pv << std::setprecision(3) << r.p;
      std::cout << "  " << plan.variants[r.variant].label << "  " << r.metric << ": " << r.a
                << " - " << r.b << " = " << fixed(r.mean, 4) << " +- " << fixed(r.se, 4)
                << "  (t = " << fixed(r.t, 2) << ", p = " << pv.str() << ", "
                << static_cast<std::int64_t>(r.n) << " pairs)\n";
    }
  }
  if (p.cells_done < p.cells_planned)
    std::cout << "partial: " << p.cells_done << " of " << p.cells_planned
              << " cells are done; the cells column says how many each row holds\n";
}

}  // namespace

SweepPools pool_cell_results(const SweepPlan& plan,
                             const std::vector<std::optional<nlohmann::json>>& results) {
  if (results.size() != plan.cells.size())
    fail("pool_cell_results: " + std::to_string(results.size()) + " results for " +
         std::to_string(plan.cells.size()) + " cells");
  SweepPools out;
  out.methods.resize(plan.variants.size());
  out.paired.resize(plan.variants.size());
  out.planned.assign(plan.variants.size(), 0);
  out.done.assign(plan.variants.size(), 0);
  out.cells_planned = plan.cells.size();
  bool labelled = false;
  for (std::size_t i = 0; i < plan.cells.size(); ++i) {
    const SweepCell& cell = plan.cells[i];
    ++out.planned[cell.variant];
    if (!results[i]) continue;
    const nlohmann::json& j = *results[i];
    if (!labelled) {
      out.x_label = j.value("x_label", out.x_label);
      out.y_label = j.value("y_label", out.y_label);
      out.metric = j.value("metric", out.metric);
      out.higher_is_better = j.value("higher_is_better", false);
      labelled = true;
    }
    ++out.done[cell.variant];
    ++out.cells_done;
    pool_one_cell(j, cell.variant, out);
  }
  return out;
}

SweepRanking rank_pools(const SweepPools& pools) {
  SweepRanking k;
  for (std::size_t v = 0; v < pools.methods.size(); ++v)
    for (const MethodPools& p : pools.methods[v]) {
      const double se = p.score.se();
      const double half =
          p.score.n >= 2.0 ? core::student_t_quantile(0.975, p.score.n - 1.0) * se : 0.0;
      k.rows.push_back({v, &p, p.score.mean - half, p.score.mean + half});
    }
  k.order.resize(k.rows.size());
  for (std::size_t i = 0; i < k.order.size(); ++i) k.order[i] = i;
  std::stable_sort(k.order.begin(), k.order.end(), [&](std::size_t a, std::size_t b) {
    return pools.higher_is_better ? k.rows[a].pools->score.mean > k.rows[b].pools->score.mean
                                  : k.rows[a].pools->score.mean < k.rows[b].pools->score.mean;
  });
  for (std::size_t v = 0; v < pools.paired.size(); ++v)
    for (const auto& [key, d] : pools.paired[v]) {
      const auto& [metric, a, b] = key;
      const double se = d.se();
      double t = std::nan(""), p = std::nan("");
      if (d.n >= 2.0) {
        if (se > 0.0) {
          t = d.mean / se;
          p = 2.0 * (1.0 - core::student_t_cdf(std::abs(t), d.n - 1.0));
        } else {
          p = d.mean == 0.0 ? 1.0 : 0.0;
        }
      }
      k.pairs.push_back({v, metric, pools.methods[v][a].method, pools.methods[v][b].method, d.n,
                         d.mean, se, t, p});
    }
  return k;
}

std::string summary_markdown(const SweepPlan& plan, const SweepPools& p, const SweepRanking& k) {
  std::ostringstream m;
  m << "Ranking by " << p.metric
    << (p.higher_is_better ? " (higher is better)" : " (lower is better)")
    << ", mean ± s.e. over replicates × seeds, " << p.cells_done << " of " << p.cells_planned
    << " cells:\n\n| rank | variant | method | " << p.metric
    << " | 95% interval | replicates | cells |\n|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < k.order.size(); ++i) {
    const RankedRow& r = k.rows[k.order[i]];
    m << "| " << i + 1 << " | " << plan.variants[r.variant].label << " | " << r.pools->method
      << " | " << md(r.pools->score.mean, 2) << " ± " << md(r.pools->score.se(), 2) << " | ["
      << md(r.lower, 2) << ", " << md(r.upper, 2) << "] | "
      << static_cast<std::int64_t>(r.pools->score.n) << " | " << r.pools->score.cells << "/"
      << p.planned[r.variant] << " |\n";
  }
  curves_markdown(plan, p, k, m);
  metrics_markdown(plan, k, m);
  if (!k.pairs.empty()) {
    m << "\nPaired differences a − b over the same replicates × seeds:\n\n"
         "| variant | metric | a − b | mean difference | t | p (two-sided) | pairs |\n"
         "|---|---|---|---|---|---|---|\n";
    for (const PairRow& r : k.pairs) {
      std::ostringstream pv;
      pv << std::setprecision(2) << r.p;
      m << "| " << plan.variants[r.variant].label << " | " << r.metric << " | " << r.a << " − "
        << r.b << " | " << md(r.mean, 4) << " ± " << md(r.se, 4) << " | " << md(r.t, 2) << " | "
        << pv.str() << " | " << static_cast<std::int64_t>(r.n) << " |\n";
    }
  }
  return m.str();
}

CollectSummary collect_sweep(const fs::path& sweep_dir, const SweepPlan& plan,
                             const core::RunFolder& report, bool quiet,
                             const CollectAggregate* aggregate) {
  std::vector<std::optional<nlohmann::json>> results;
  {
    core::AtomicFile cells_file(report.path() / "cells.csv");
    core::CsvWriter cells_csv(cells_file.stream(), {"cell", "variant", "seed", "folder", "done"});
    results = read_cell_results(sweep_dir, plan, &cells_csv);
    cells_file.commit();
  }
  const SweepPools pools = pool_cell_results(plan, results);
  const SweepRanking ranking = rank_pools(pools);
  write_compare_csv(report, plan, pools, ranking);
  const auto [dat, titles] = write_curves_csv(report, plan, ranking);
  write_metrics_and_paired_csv(report, plan, ranking);
  // summary.md: the same tables as markdown, for docs (a table in docs/ comes from a command)
  report.write_text("summary.md", summary_markdown(plan, pools, ranking));
  if (!ranking.rows.empty()) draw_comparison(report, plan, pools, dat, titles);
  if (!quiet) print_ranking(plan, pools, ranking);
  CollectSummary sum{pools.cells_done, pools.cells_planned, {}};
  if (aggregate != nullptr) {
    std::vector<AggregateRun> runs = aggregate_runs(plan, results, sweep_dir);
    AggregateSettings settings = aggregate->settings;
    for (const auto& [task, r] : plan.spec.normalize) settings.normalize.emplace(task, r);
    for (const fs::path& other : aggregate->with) {
      const SweepPlan other_plan = read_plan(other);
      for (const auto& [task, r] : other_plan.spec.normalize) settings.normalize.emplace(task, r);
      std::vector<AggregateRun> more =
          aggregate_runs(other_plan, read_cell_results(other, other_plan, nullptr), other);
      runs.insert(runs.end(), more.begin(), more.end());
    }
    sum.aggregate = write_aggregate(report, runs, settings);
    if (!sum.aggregate.unnormalised.empty()) {
      std::string tasks;
      for (const std::string& t : sum.aggregate.unnormalised)
        tasks += (tasks.empty() ? "'" : ", '") + t + "'";
      std::cerr << "note: no aggregate across tasks: no score range for task " << tasks
                << " (give normalize: {TASK: [LOW, HIGH]} in the sweep file and plan it again)\n";
    } else if (sum.aggregate.written && !quiet) {
      std::cout << "aggregate across " << sum.aggregate.tasks.size() << " task"
                << (sum.aggregate.tasks.size() == 1 ? "" : "s")
                << ": aggregate.md (IQM, probability of improvement, ...)\n";
      for (const std::string& n : sum.aggregate.notes) std::cout << "note: " << n << "\n";
    }
  }
  return sum;
}

}  // namespace maxinfo::experiments
