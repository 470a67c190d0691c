#include "experiments/bandit_report.hpp"

#include <cmath>
#include <iomanip>
#include <map>
#include <optional>
#include <sstream>

#include "experiments/plot.hpp"
#include "maxinfo/core/csv.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"
#include "maxinfo/core/schedule.hpp"
#include "maxinfo/core/statistics.hpp"
#include "maxinfo/gp/information_gain.hpp"

namespace maxinfo::experiments {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Distinguishable line colours (gnuplot's default cycle includes a hard-to-see yellow).
const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                         "#17becf", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22"};
std::string color(std::size_t i) {
  return std::string("linecolor rgb '") + kColors[i % 10] + "'";
}

std::string field(double v) {
  return std::isnan(v) ? std::string() : core::format_double(v);
}

double parse_or_nan(const core::CsvTable& table, std::size_t row, std::size_t col,
                    const std::string& file) {
  if (table.rows[row][col].empty()) return kNaN;
  return core::parse_double_field(table, row, col, file);
}

// The mean of a per-step parameter over replicates, ignoring NaN (a policy without it stays NaN).
std::vector<double> nan_mean(const std::vector<bandits::RunTrace>& traces,
                             std::vector<double> bandits::RunTrace::*member) {
  const std::size_t n = traces.front().regret.size();
  std::vector<double> m(n, kNaN);
  for (std::size_t i = 0; i < n; ++i) {
    double s = 0;
    int c = 0;
    for (const auto& tr : traces) {
      const double v = (tr.*member)[i];
      if (!std::isnan(v)) {
        s += v;
        ++c;
      }
    }
    if (c > 0) m[i] = s / c;
  }
  return m;
}

// Every policy's mean curves over its replicates.
std::vector<PolicyCurves> policy_curves(const bandits::BanditResults& results) {
  std::vector<PolicyCurves> out;
  for (std::size_t p = 0; p < results.labels.size(); ++p) {
    const auto& traces = results.traces[p];
    PolicyCurves c;
    c.label = results.labels[p];
    const auto R = bandits::mean_curve(traces, bandits::cumulative_regret);
    const auto S =
        bandits::mean_curve(traces, [](const bandits::RunTrace& t) { return t.simple_regret; });
    c.regret_mean = R.mean;
    c.regret_se = R.se;
    c.simple_mean = S.mean;
    c.simple_se = S.se;
    c.epsilon = nan_mean(traces, &bandits::RunTrace::epsilon);
    c.tau = nan_mean(traces, &bandits::RunTrace::tau);
    c.lambda = nan_mean(traces, &bandits::RunTrace::lambda);
    out.push_back(std::move(c));
  }
  return out;
}

// The t values drawn: every step up to 1000 points, plus a log-spaced set for the log–log plot.
std::vector<std::size_t> plotted_steps(std::int64_t T) {
  std::vector<std::size_t> ts;
  const std::int64_t stride = std::max<std::int64_t>(1, T / 1000);
  std::vector<bool> pick(static_cast<std::size_t>(T + 1), false);
  for (std::int64_t t = 1; t <= T; t += stride) pick[static_cast<std::size_t>(t)] = true;
  for (int k = 0; k <= 200; ++k) {
    const auto t = static_cast<std::int64_t>(std::llround(std::pow(double(T), k / 200.0)));
    if (t >= 1 && t <= T) pick[static_cast<std::size_t>(t)] = true;
  }
  pick[static_cast<std::size_t>(T)] = true;
  for (std::size_t t = 1; t < pick.size(); ++t)
    if (pick[t]) ts.push_back(t);
  return ts;
}

std::string format_fixed(double v, int precision) {
  if (std::isnan(v)) return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << v;
  return s.str();
}

// gnuplot blocks: one per policy (t, R mean, R se, simple mean, simple se, eps, tau, lambda).
std::string curves_dat(const BanditReport& r) {
  std::ostringstream s;
  const auto ts = plotted_steps(r.horizon);
  for (const PolicyCurves& c : r.curves) {
    s << "# " << gnuplot_line(c.label) << "\n";
    for (std::size_t t : ts) {
      const std::size_t i = t - 1;
      auto v = [](double x) { return std::isnan(x) ? std::string("NaN") : core::format_double(x); };
      s << t << " " << v(c.regret_mean[i]) << " " << v(c.regret_se[i]) << " " << v(c.simple_mean[i])
        << " " << v(c.simple_se[i]) << " " << v(c.epsilon[i]) << " " << v(c.tau[i]) << " "
        << v(c.lambda[i]) << "\n";
    }
    s << "\n\n";
  }
  return s.str();
}

const PolicyCurves* find_curves(const BanditReport& r, const std::string& label) {
  for (const auto& c : r.curves)
    if (c.label == label) return &c;
  return nullptr;
}

std::string references_dat(const BanditReport& r, std::vector<std::string>& titles) {
  std::ostringstream s;
  const auto ts = plotted_steps(r.horizon);
  const std::size_t anchor =
      static_cast<std::size_t>(std::max<std::int64_t>(1, r.horizon / 10)) - 1;
  for (const ReferenceCurve& ref : r.references) {
    const PolicyCurves* c = find_curves(r, ref.policy);
    if (c == nullptr || !(c->regret_mean[anchor] > 0) || !(ref.shape[anchor] > 0)) continue;
    const double scale = c->regret_mean[anchor] / ref.shape[anchor];
    s << "# " << gnuplot_line(ref.title) << "\n";
    for (std::size_t t : ts) s << t << " " << core::format_double(scale * ref.shape[t - 1]) << "\n";
    s << "\n\n";
    titles.push_back(ref.title);
  }
  return s.str();
}

std::string plot_header(const std::string& title, const std::string& ylabel) {
  return "set key top left box opaque noenhanced\nset grid\nset xlabel 't'\nset ylabel " +
         gnuplot_quote(ylabel) + "\nset title " + gnuplot_quote(title) + " noenhanced\n";
}

std::string band_plot(const BanditReport& r, int mean_col, int se_col) {
  BandStyle style;
  style.data = "curves.dat";
  style.mean_col = mean_col;
  style.se_col = se_col;
  std::vector<std::string> titles;
  for (std::size_t i = 0; i < r.curves.size(); ++i) {
    style.colors.push_back(color(i));
    titles.push_back(r.curves[i].label);
  }
  return mean_se_bands(style, titles);
}

}  // namespace

namespace {

// The plots' title: problem, arm count (or arm type), horizon and replicates.
std::string report_title(const bandits::BanditSettings& settings,
                         const bandits::BanditResults& results) {
  std::string title;
  title = settings.problem.name + ", K = " +
          (settings.problem.kind() == bandits::ProblemKind::independent
               ? std::to_string(settings.problem.arm_count)
               : std::to_string(settings.problem.arms_type == "random" ? settings.problem.arm_count
                                                                       : -1)) +
          ", T = " + std::to_string(results.horizon) + ", " + std::to_string(settings.replicates) +
          " replicates";
  if (settings.problem.kind() == bandits::ProblemKind::kernel &&
      settings.problem.arms_type != "random") {
    title = settings.problem.name + " (" + settings.problem.arms_type +
            " arms), T = " + std::to_string(results.horizon) + ", " +
            std::to_string(settings.replicates) + " replicates";
  }
  return title;
}

// The ε-MaxInfo bound O(T^{1−α} polylog + T^{2α}) (docs/theory.md §2) for the first eps-maxinfo
// policy with a power schedule, if any.
std::optional<ReferenceCurve> eps_maxinfo_reference(const bandits::BanditSettings& settings,
                                                    std::int64_t T) {
  for (const auto& spec : settings.policies) {
    if (spec.name != "eps-maxinfo") continue;
    // The schedule the policy runs with (its typed options; no second default here).
    const auto* options = spec.options_as<bandits::EpsilonOptions>();
    if (options == nullptr || options->epsilon->name() != "power") continue;
    const double alpha = options->epsilon->to_yaml()["alpha"].as<double>();
    const double b = std::max(1.0 - alpha, 2.0 * alpha);
    std::ostringstream title;
    title << "T^{" << std::setprecision(3) << b << "} (eps-maxinfo bound at alpha = " << alpha
          << ")";
    ReferenceCurve ref{title.str(), spec.label, {}};
    for (std::int64_t t = 1; t <= T; ++t) ref.shape.push_back(std::pow(double(t), b));
    return ref;
  }
  return std::nullopt;
}

// The GP-UCB bound sqrt(t β_t γ_t) for the first gp-ucb policy on a finite kernel problem.
std::optional<ReferenceCurve> gp_ucb_reference(const bandits::BanditSettings& settings,
                                               std::int64_t T) {
  for (const auto& spec : settings.policies) {
    if (spec.name != "gp-ucb" || settings.problem.kind() != bandits::ProblemKind::kernel ||
        settings.problem.continuous())
      continue;
    // γ_t ≤ G_t / (1 − 1/e) from the greedy set on replicate 0's arms (Srinivas et al. 2010).
    const bandits::BanditInstance inst =
        bandits::draw_instance(settings.problem, settings.seed, 0, 1);
    const gp::GreedyGain g = gp::greedy_information_gain(
        settings.model.gp.kernel, settings.model.gp.noise_variance, inst.arms, static_cast<int>(T));
    ReferenceCurve ref{"sqrt(t beta_t gamma_t) (GP-UCB bound)", spec.label, {}};
    const auto* options = spec.options_as<bandits::ConfidenceOptions>();
    if (options == nullptr) continue;
    const double K = static_cast<double>(inst.arms.rows());
    for (std::int64_t t = 1; t <= T; ++t) {
      const double beta = std::isnan(options->beta)
                              ? bandits::srinivas_beta(K, double(t), options->delta)
                              : options->beta;
      ref.shape.push_back(std::sqrt(double(t) * beta * g.upper_bound(static_cast<std::size_t>(t))));
    }
    return ref;
  }
  return std::nullopt;
}

}  // namespace

BanditReport make_report(const bandits::BanditSettings& settings,
                         const bandits::BanditResults& results) {
  BanditReport r;
  r.horizon = results.horizon;
  r.title = report_title(settings, results);
  r.curves = policy_curves(results);
  r.summary = bandits::summarize(results, settings.seed);
  // A non-finite regret must not reach a plot or the summary table silently.
  for (const bandits::PolicySummary& p : r.summary) {
    for (const auto& [name, v] : {std::pair<const char*, double>{"R_T", p.final_regret_mean},
                                  {"simple regret", p.simple_regret_mean}}) {
      if (!std::isfinite(v))
        fail("policy " + p.label + ": " + name + " is not finite (" + core::format_double(v) +
             "); the rewards overflowed, so steps.csv is kept but no summary or plot is drawn");
    }
  }

  for (auto reference : {eps_maxinfo_reference(settings, results.horizon),
                         gp_ucb_reference(settings, results.horizon)})
    if (reference) r.references.push_back(std::move(*reference));
  return r;
}

void write_steps_csv(const core::RunFolder& folder, const bandits::BanditResults& results) {
  core::AtomicFile file(folder.path() / "steps.csv");
  std::vector<std::string> header = {"policy", "replicate", "t", "arm"};
  if (results.continuous)
    for (int j = 0; j < results.dim; ++j) header.push_back("x" + std::to_string(j + 1));
  for (const char* h : {"observation", "regret", "cumulative_regret", "simple_regret", "explored",
                        "epsilon", "tau", "lambda"})
    header.push_back(h);
  core::CsvWriter csv(file.stream(), header);
  std::vector<std::string> row(header.size());
  for (std::size_t p = 0; p < results.labels.size(); ++p) {
    for (std::size_t r = 0; r < results.traces[p].size(); ++r) {
      const bandits::RunTrace& tr = results.traces[p][r];
      double cum = 0.0;
      for (std::size_t i = 0; i < tr.regret.size(); ++i) {
        cum += tr.regret[i];
        std::size_t k = 0;
        row[k++] = results.labels[p];
        row[k++] = std::to_string(r);
        row[k++] = std::to_string(i + 1);
        row[k++] = std::to_string(tr.arm[i]);
        if (results.continuous)
          for (int j = 0; j < results.dim; ++j)
            row[k++] = core::format_double(tr.point[i * static_cast<std::size_t>(results.dim) + j]);
        row[k++] = core::format_double(tr.observation[i]);
        row[k++] = core::format_double(tr.regret[i]);
        row[k++] = core::format_double(cum);
        row[k++] = core::format_double(tr.simple_regret[i]);
        row[k++] = tr.explored[i] ? "1" : "0";
        row[k++] = field(tr.epsilon[i]);
        row[k++] = field(tr.tau[i]);
        row[k++] = field(tr.lambda[i]);
        csv.row(row);
      }
    }
  }
  file.commit();
}

void write_report_csvs(const core::RunFolder& folder, const BanditReport& report) {
  {
    core::AtomicFile file(folder.path() / "summary.csv");
    core::CsvWriter csv(
        file.stream(),
        {"policy", "replicates", "final_regret_mean", "final_regret_se", "final_regret_ci_lower",
         "final_regret_ci_upper", "simple_regret_mean", "simple_regret_se", "exponent",
         "exponent_ci_lower", "exponent_ci_upper", "explored_fraction", "us_per_step"});
    for (const auto& s : report.summary) {
      csv.row({s.label, std::to_string(s.replicates), field(s.final_regret_mean),
               field(s.final_regret_se), field(s.final_regret_lower), field(s.final_regret_upper),
               field(s.simple_regret_mean), field(s.simple_regret_se), field(s.exponent),
               field(s.exponent_lower), field(s.exponent_upper), field(s.explored_fraction),
               field(s.microseconds_per_step)});
    }
    file.commit();
  }
  {
    core::AtomicFile file(folder.path() / "curves.csv");
    core::CsvWriter csv(file.stream(),
                        {"policy", "t", "regret_mean", "regret_se", "simple_regret_mean",
                         "simple_regret_se", "epsilon", "tau", "lambda"});
    for (const auto& c : report.curves) {
      for (std::size_t i = 0; i < c.regret_mean.size(); ++i) {
        csv.row({c.label, std::to_string(i + 1), field(c.regret_mean[i]), field(c.regret_se[i]),
                 field(c.simple_mean[i]), field(c.simple_se[i]), field(c.epsilon[i]),
                 field(c.tau[i]), field(c.lambda[i])});
      }
    }
    file.commit();
  }
  {
    core::AtomicFile file(folder.path() / "references.csv");
    core::CsvWriter csv(file.stream(), {"reference", "policy", "t", "shape"});
    for (const auto& ref : report.references)
      for (std::size_t i = 0; i < ref.shape.size(); ++i)
        csv.row({ref.title, ref.policy, std::to_string(i + 1), field(ref.shape[i])});
    file.commit();
  }
}

namespace {

// regret_loglog: each policy's cumulative regret with its fitted exponent, and the references.
void render_loglog(const core::RunFolder& folder, const BanditReport& r,
                   const std::vector<std::string>& ref_titles) {
  std::ostringstream ll;
  ll << plot_header("Cumulative regret, log-log, fitted exponent b on [T/10, T]: " + r.title, "R_t")
     << "set logscale xy\nset format y '10^{%L}'\nset format x '10^{%L}'\n"
     << "set xrange [1:" << r.horizon << "]\nplot ";
  // Log axes cannot show a curve that is 0 at every plotted t (greedy on the best arm from the
  // start): gnuplot refuses a plot element without a point, so such a curve is left out, and
  // with nothing left the plot is not drawn at all.
  const auto ts = plotted_steps(r.horizon);
  std::size_t drawn = 0;
  for (std::size_t i = 0; i < r.curves.size(); ++i) {
    bool positive = false;
    for (std::size_t t : ts) positive = positive || r.curves[i].regret_mean[t - 1] > 0;
    if (!positive) continue;
    const auto& s = r.summary[i];
    const std::string title = r.curves[i].label + " (b = " + format_fixed(s.exponent, 2) + " [" +
                              format_fixed(s.exponent_lower, 2) + ", " +
                              format_fixed(s.exponent_upper, 2) + "])";
    ll << (drawn++ ? ", \\\n     " : "") << "'curves.dat' index " << i
       << " using 1:($2 > 0 ? $2 : NaN) with lines linewidth 2 " << color(i) << " title "
       << gnuplot_quote(title);
  }
  for (std::size_t k = 0; k < ref_titles.size(); ++k) {
    ll << (drawn++ ? ", \\\n     " : "") << "'references.dat' index " << k
       << " using 1:2 with lines dashtype " << (k == 0 ? 2 : 4) << " linewidth 2 linecolor rgb '"
       << (k == 0 ? "black" : "#555555") << "' title "
       << gnuplot_quote(ref_titles[k] + ", scaled at T/10");
  }
  ll << "\n";
  if (drawn > 0) render_plot(folder, "regret_loglog", ll.str());
}

// exploration: one panel per exploration parameter (ε_t, τ_t, λ_t) that some policy has.
void render_exploration(const core::RunFolder& folder, const BanditReport& r) {
  struct Param {
    const char* name;
    int column;
    std::vector<double> PolicyCurves::*member;
  };
  const Param params[] = {{"epsilon_t", 6, &PolicyCurves::epsilon},
                          {"tau_t", 7, &PolicyCurves::tau},
                          {"lambda_t", 8, &PolicyCurves::lambda}};
  std::vector<const Param*> present;
  for (const Param& p : params) {
    bool any = false;
    for (const auto& c : r.curves)
      for (double v : c.*(p.member)) any = any || !std::isnan(v);
    if (any) present.push_back(&p);
  }
  if (!present.empty()) {
    std::ostringstream e;
    e << "set multiplot layout 1," << present.size() << " title "
      << gnuplot_quote("Exploration parameters (mean over replicates): " + r.title)
      << " noenhanced\nset grid\nset key top right noenhanced\nset xlabel 't'\nset logscale y\n";
    for (const Param* p : present) {
      e << "set title '" << p->name << "'\nplot ";
      bool first = true;
      for (std::size_t i = 0; i < r.curves.size(); ++i) {
        bool has = false;
        for (double v : r.curves[i].*(p->member)) has = has || !std::isnan(v);
        if (!has) continue;
        e << (first ? "" : ", ") << "'curves.dat' index " << i << " using 1:" << p->column
          << " with lines linewidth 2 " << color(i) << " title "
          << gnuplot_quote(r.curves[i].label);
        first = false;
      }
      e << "\n";
    }
    e << "unset multiplot\n";
    render_plot(folder, "exploration", e.str(), 420 * static_cast<int>(present.size()) + 180, 480);
  }
}

}  // namespace

void render_bandit_plots(const core::RunFolder& folder, const BanditReport& r) {
  folder.write_text("curves.dat", curves_dat(r));
  std::vector<std::string> ref_titles;
  const std::string refs = references_dat(r, ref_titles);
  folder.write_text("references.dat", refs);
  render_plot(folder, "regret",
              plot_header("Cumulative regret (mean ± s.e.): " + r.title, "R_t") +
                  "set key top left\n" + band_plot(r, 2, 3));
  render_loglog(folder, r, ref_titles);
  render_plot(
      folder, "simple_regret",
      plot_header("Simple regret at argmax of the posterior mean: " + r.title, "f(x*) - f(x_rec)") +
          "set key top right\n" + band_plot(r, 4, 5));
  render_exploration(folder, r);
}

namespace {

// steps.csv back into the run's traces: policies in first-seen order, replicates by number;
// every run must have t = 1, 2, ... and the same length.
bandits::BanditResults read_step_traces(const std::string& steps_file) {
  const core::CsvTable steps = core::read_csv(steps_file);
  const std::size_t cp = steps.column("policy"), cr = steps.column("replicate"),
                    ct = steps.column("t"), creg = steps.column("regret"),
                    csr = steps.column("simple_regret"), ce = steps.column("epsilon"),
                    ctau = steps.column("tau"), cl = steps.column("lambda"),
                    cx = steps.column("explored");
  // policy → replicate → trace, in the order policies first appear.
  std::vector<std::string> order;
  std::map<std::string, std::map<std::int64_t, bandits::RunTrace>> traces;
  for (std::size_t i = 0; i < steps.rows.size(); ++i) {
    const std::string& label = steps.rows[i][cp];
    if (!traces.count(label)) order.push_back(label);
    const auto rep = static_cast<std::int64_t>(core::parse_double_field(steps, i, cr, steps_file));
    const auto t = static_cast<std::int64_t>(core::parse_double_field(steps, i, ct, steps_file));
    bandits::RunTrace& tr = traces[label][rep];
    if (t != static_cast<std::int64_t>(tr.regret.size()) + 1) {
      usage_fail(steps_file + ":" + std::to_string(steps.lines[i]) +
                 ": expected t = " + std::to_string(tr.regret.size() + 1) + " for policy " + label +
                 ", replicate " + std::to_string(rep) + ", found " + std::to_string(t));
    }
    tr.regret.push_back(core::parse_double_field(steps, i, creg, steps_file));
    tr.simple_regret.push_back(core::parse_double_field(steps, i, csr, steps_file));
    tr.epsilon.push_back(parse_or_nan(steps, i, ce, steps_file));
    tr.tau.push_back(parse_or_nan(steps, i, ctau, steps_file));
    tr.lambda.push_back(parse_or_nan(steps, i, cl, steps_file));
    tr.explored.push_back(steps.rows[i][cx] == "1" ? 1 : 0);
  }
  if (order.empty()) usage_fail(steps_file + " has no rows");
  bandits::BanditResults results;
  for (const std::string& label : order) {
    results.labels.push_back(label);
    std::vector<bandits::RunTrace> v;
    for (auto& [rep, tr] : traces[label]) v.push_back(std::move(tr));
    results.traces.push_back(std::move(v));
  }
  results.horizon = static_cast<std::int64_t>(results.traces[0][0].regret.size());
  for (const auto& v : results.traces)
    for (const auto& tr : v)
      if (static_cast<std::int64_t>(tr.regret.size()) != results.horizon)
        usage_fail(steps_file + ": the runs have different lengths");
  return results;
}

// The run's own microseconds per step from its summary.csv (the one column not recomputed).
void read_step_timing(const std::string& summary_file,
                      std::vector<bandits::PolicySummary>& summary) {
  if (std::filesystem::exists(summary_file)) {
    const core::CsvTable sum = core::read_csv(summary_file);
    const std::size_t sp = sum.column("policy"), su = sum.column("us_per_step");
    for (std::size_t i = 0; i < sum.rows.size(); ++i)
      for (auto& s : summary)
        if (s.label == sum.rows[i][sp])
          s.microseconds_per_step = parse_or_nan(sum, i, su, summary_file);
  }
}

// references.csv: each reference curve's title, policy and shape.
void read_references(const std::string& ref_file, BanditReport& r) {
  if (std::filesystem::exists(ref_file)) {
    const core::CsvTable refs = core::read_csv(ref_file);
    const std::size_t cn = refs.column("reference"), cpol = refs.column("policy"),
                      cs = refs.column("shape");
    for (std::size_t i = 0; i < refs.rows.size(); ++i) {
      if (r.references.empty() || r.references.back().title != refs.rows[i][cn])
        r.references.push_back({refs.rows[i][cn], refs.rows[i][cpol], {}});
      r.references.back().shape.push_back(core::parse_double_field(refs, i, cs, ref_file));
    }
  }
}

}  // namespace

BanditReport read_report(const std::filesystem::path& dir) {
  BanditReport r;
  const std::string steps_file = (dir / "steps.csv").string();
  if (!std::filesystem::exists(steps_file)) {
    usage_fail("'" + dir.string() + "' has no steps.csv: is it a `maxinfo bandit` run folder?");
  }
  const bandits::BanditResults results = read_step_traces(steps_file);
  r.horizon = results.horizon;
  r.curves = policy_curves(results);
  // The summary's timing column comes from the run; everything else is recomputed identically.
  std::uint64_t seed = 0;
  const auto cfg_path = dir / "config.yaml";
  if (std::filesystem::exists(cfg_path)) {
    const YAML::Node cfg = YAML::LoadFile(cfg_path.string());
    if (cfg["seed"]) seed = cfg["seed"].as<std::uint64_t>();
  }
  r.summary = bandits::summarize(results, seed);
  read_step_timing((dir / "summary.csv").string(), r.summary);
  read_references((dir / "references.csv").string(), r);
  r.title = dir.filename().string();
  if (std::filesystem::exists(cfg_path)) {
    const YAML::Node cfg = YAML::LoadFile(cfg_path.string());
    if (cfg["problem"] && cfg["problem"]["name"]) {
      r.title = cfg["problem"]["name"].as<std::string>() + ", T = " + std::to_string(r.horizon) +
                ", " + std::to_string(results.traces[0].size()) + " replicates";
    }
  }
  return r;
}

void print_summary_table(std::ostream& out, const std::vector<bandits::PolicySummary>& summary) {
  std::size_t w = 6;
  for (const auto& s : summary) w = std::max(w, s.label.size());
  out << std::left << std::setw(static_cast<int>(w) + 2) << "policy" << std::right << std::setw(20)
      << "R_T (mean +- se)" << std::setw(22) << "95% interval" << std::setw(18) << "simple regret"
      << std::setw(24) << "exponent b [95%]" << std::setw(10) << "explored" << std::setw(10)
      << "us/step"
      << "\n";
  for (const auto& s : summary) {
    out << std::left << std::setw(static_cast<int>(w) + 2) << s.label << std::right << std::setw(19)
        << (format_fixed(s.final_regret_mean, 2) + " +- " + format_fixed(s.final_regret_se, 2))
        << std::setw(22)
        << ("[" + format_fixed(s.final_regret_lower, 2) + ", " +
            format_fixed(s.final_regret_upper, 2) + "]")
        << std::setw(18) << format_fixed(s.simple_regret_mean, 4) << std::setw(24)
        << (format_fixed(s.exponent, 3) + " [" + format_fixed(s.exponent_lower, 2) + ", " +
            format_fixed(s.exponent_upper, 2) + "]")
        << std::setw(10) << format_fixed(s.explored_fraction, 3) << std::setw(10)
        << format_fixed(s.microseconds_per_step, 1) << "\n";
  }
}

ExperimentOutput to_experiment_output(const BanditReport& report) {
  ExperimentOutput out;
  out.x_label = "t";
  out.y_label = "cumulative regret R_t";
  out.metric_name = "R_T";
  for (std::size_t i = 0; i < report.curves.size(); ++i) {
    const auto& c = report.curves[i];
    MethodCurve m{c.label, {}, c.regret_mean, c.regret_se};
    for (std::size_t t = 1; t <= c.regret_mean.size(); ++t) m.x.push_back(double(t));
    out.curves.push_back(std::move(m));
    const auto& s = report.summary[i];
    out.scores.push_back({s.label,
                          s.final_regret_mean,
                          s.final_regret_se,
                          s.final_regret_lower,
                          s.final_regret_upper,
                          s.replicates,
                          {}});
  }
  return out;
}

}  // namespace maxinfo::experiments
