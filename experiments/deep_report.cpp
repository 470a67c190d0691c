#include "experiments/deep_report.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include "experiments/plot.hpp"
#include "maxinfo/core/csv.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"
#include "maxinfo/core/statistics.hpp"

namespace maxinfo::experiments {
namespace fs = std::filesystem;
namespace {

constexpr int kGrid = 30;
constexpr double kThetaDotMax = 8.0;

// eval.csv as step -> the returns of that evaluation's episodes.
std::map<std::int64_t, std::vector<double>> read_evals(const fs::path& dir) {
  const core::CsvTable t = core::read_csv(dir / "eval.csv");
  const std::size_t cs = t.column("step"), cr = t.column("return");
  std::map<std::int64_t, std::vector<double>> evals;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const auto step = static_cast<std::int64_t>(core::parse_double_field(t, i, cs, t.source));
    evals[step].push_back(core::parse_double_field(t, i, cr, t.source));
  }
  return evals;
}

std::vector<std::string> agent_order(const std::vector<DeepRun>& runs) {
  std::vector<std::string> agents;
  for (const DeepRun& r : runs)
    if (std::find(agents.begin(), agents.end(), r.agent) == agents.end()) agents.push_back(r.agent);
  return agents;
}

std::string curve_blocks(const std::vector<MethodCurve>& curves) {
  std::ostringstream dat;
  for (const MethodCurve& c : curves) {
    dat << "# " << gnuplot_line(c.method) << "\n";
    for (std::size_t k = 0; k < c.x.size(); ++k)
      dat << core::format_double(c.x[k]) << " " << core::format_double(c.mean[k]) << " "
          << core::format_double(c.se[k]) << "\n";
    dat << "\n\n";
  }
  return dat.str();
}

std::string band_plot(const std::string& dat, std::size_t n,
                      const std::vector<std::string>& titles) {
  BandStyle style;
  style.data = dat;
  style.line = "linespoints";
  style.noenhanced_titles = true;
  return mean_se_bands(style, std::vector<std::string>(titles.begin(), titles.begin() + n));
}

}  // namespace

bool is_deep_run(const fs::path& dir) {
  if (!fs::exists(dir / "config.yaml") || !fs::exists(dir / "eval.csv")) return false;
  try {
    const YAML::Node c = YAML::LoadFile((dir / "config.yaml").string());
    return c["experiment"] && c["experiment"].as<std::string>() == "deep";
  } catch (const YAML::Exception&) {
    return false;
  }
}

DeepRun read_deep_run(const fs::path& dir) {
  if (!is_deep_run(dir)) {
    usage_fail("'" + dir.string() +
               "' is not a deep run folder (no config.yaml with experiment: deep, or no eval.csv)");
  }
  const YAML::Node c = YAML::LoadFile((dir / "config.yaml").string());
  return {dir, c["agent"]["name"].as<std::string>(), c["env"]["name"].as<std::string>(),
          c["seed"].as<std::uint64_t>(), c["steps"].as<std::int64_t>()};
}

std::vector<MethodCurve> learning_curves(const std::vector<DeepRun>& runs) {
  std::vector<MethodCurve> curves;
  for (const std::string& agent : agent_order(runs)) {
    std::vector<std::map<std::int64_t, std::vector<double>>> per_run;
    for (const DeepRun& r : runs)
      if (r.agent == agent) per_run.push_back(read_evals(r.dir));
    MethodCurve c;
    c.method = agent + (per_run.size() > 1 ? " (" + std::to_string(per_run.size()) + " seeds)"
                                           : " (1 seed, s.e. over eval episodes)");
    for (const auto& [step, returns] : per_run.front()) {
      std::vector<double> means;
      for (const auto& run : per_run) {
        const auto it = run.find(step);
        if (it != run.end()) means.push_back(core::mean(it->second));
      }
      if (means.size() != per_run.size()) continue;  // only steps every seed has reached
      c.x.push_back(static_cast<double>(step));
      if (per_run.size() > 1) {
        c.mean.push_back(core::mean(means));
        c.se.push_back(core::standard_error(means));
      } else {
        c.mean.push_back(core::mean(returns));
        c.se.push_back(returns.size() > 1 ? core::standard_error(returns) : 0.0);
      }
    }
    curves.push_back(std::move(c));
  }
  return curves;
}

std::vector<std::pair<std::int64_t, double>> coverage_fraction(const fs::path& dir,
                                                               std::int64_t every) {
  const core::CsvTable t = core::read_csv(dir / "states.csv");
  const std::size_t cs = t.column("step"), ct = t.column("theta"), cd = t.column("theta_dot");
  std::vector<char> seen(kGrid * kGrid, 0);
  std::int64_t visited = 0;
  std::vector<std::pair<std::int64_t, double>> out;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const auto step = static_cast<std::int64_t>(core::parse_double_field(t, i, cs, t.source));
    const double th = core::parse_double_field(t, i, ct, t.source);
    const double td = core::parse_double_field(t, i, cd, t.source);
    const double u = (th + std::numbers::pi) / (2 * std::numbers::pi);
    const double v = (td + kThetaDotMax) / (2 * kThetaDotMax);
    if (u >= 0 && u < 1 && v >= 0 && v < 1) {
      const auto cell = static_cast<std::size_t>(std::floor(u * kGrid)) * kGrid +
                        static_cast<std::size_t>(std::floor(v * kGrid));
      if (!seen[cell]) {
        seen[cell] = 1;
        ++visited;
      }
    }
    if (step % every == 0 || i + 1 == t.rows.size())
      out.emplace_back(step, static_cast<double>(visited) / (kGrid * kGrid));
  }
  return out;
}

namespace {

// learning_curve.csv/.dat and the learning-curve plot: mean ± s.e. over seeds per agent.
void render_learning_curves(const core::RunFolder& out, const std::vector<DeepRun>& runs,
                            const std::vector<std::string>& agents, const std::string& env_title) {
  const std::vector<MethodCurve> curves = learning_curves(runs);
  {
    core::AtomicFile f(out.path() / "learning_curve.csv");
    core::CsvWriter csv(f.stream(), {"agent", "step", "mean_return", "se", "seeds"});
    for (std::size_t a = 0; a < curves.size(); ++a) {
      const auto seeds = std::count_if(runs.begin(), runs.end(),
                                       [&](const DeepRun& r) { return r.agent == agents[a]; });
      for (std::size_t k = 0; k < curves[a].x.size(); ++k)
        csv.write(agents[a], static_cast<std::int64_t>(curves[a].x[k]), curves[a].mean[k],
                  curves[a].se[k], static_cast<std::int64_t>(seeds));
    }
    f.commit();
  }
  out.write_text("learning_curve.dat", curve_blocks(curves));
  std::vector<std::string> titles;
  for (const MethodCurve& c : curves) titles.push_back(c.method);
  render_plot(out, "learning_curve",
              "set key top left noenhanced\nset grid\nset xlabel 'agent steps'\n"
              "set ylabel 'evaluation return (mean ± s.e.)'\nset title " +
                  gnuplot_quote("learning curves: " + env_title) + " noenhanced\n" +
                  band_plot("learning_curve.dat", curves.size(), titles));
}

// temperatures.dat and its plot: every temperature or exploration-weight column of the first run
// of each agent.
void render_temperatures(const core::RunFolder& out, const std::vector<DeepRun>& runs,
                         const std::vector<std::string>& agents, const std::string& env_title) {
  std::ostringstream dat, body;
  std::vector<std::string> series;
  for (const std::string& agent : agents) {
    const DeepRun& r =
        *std::find_if(runs.begin(), runs.end(), [&](const DeepRun& x) { return x.agent == agent; });
    const core::CsvTable t = core::read_csv(r.dir / "train.csv");
    for (const std::string name : {"alpha", "beta", "lambda", "epsilon", "intrinsic_alpha"}) {
      if (std::find(t.header.begin(), t.header.end(), name) == t.header.end()) continue;
      if (t.rows.empty()) continue;  // a run shorter than log_every has no train.csv rows
      const std::size_t cs = t.column("step"), cv = t.column(name);
      dat << "# " << gnuplot_line(agent) << " " << name << "\n";
      for (std::size_t i = 0; i < t.rows.size(); ++i)
        dat << t.rows[i][cs] << " " << core::parse_double_field(t, i, cv, t.source) << "\n";
      dat << "\n\n";
      series.push_back(agent + ": " + name);
    }
  }
  out.write_text("temperatures.dat", dat.str());
  body << "set key outside right top noenhanced\nset grid\nset logscale y\n"
          "set xlabel 'agent steps'\nset ylabel 'value (log scale)'\nset title "
       << gnuplot_quote("temperatures and exploration weights: " + env_title)
       << " noenhanced\nplot ";
  for (std::size_t i = 0; i < series.size(); ++i)
    body << (i ? ", \\\n     " : "") << "'temperatures.dat' index " << i
         << " using 1:2 with lines linewidth 2 title " << gnuplot_quote(series[i]);
  body << "\n";
  if (!series.empty()) render_plot(out, "temperatures", body.str(), 1100, 600);
}

// Pendulum coverage (paper Fig. 4): states by training phase, and the visited fraction.
void render_coverage(const core::RunFolder& out, const std::vector<DeepRun>& runs,
                     const std::vector<std::string>& agents) {
  std::vector<const DeepRun*> pend;
  for (const DeepRun& r : runs)
    if (fs::exists(r.dir / "states.csv")) pend.push_back(&r);
  if (pend.empty()) return;
  std::ostringstream frac_dat;
  core::AtomicFile f(out.path() / "coverage.csv");
  core::CsvWriter csv(f.stream(), {"agent", "seed", "step", "visited_fraction"});
  std::vector<std::string> panel_agents;
  std::vector<fs::path> panel_files;
  for (const std::string& agent : agents) {
    std::map<std::int64_t, std::vector<double>> by_step;
    for (const DeepRun* r : pend) {
      if (r->agent != agent) continue;
      for (const auto& [step, fr] :
           coverage_fraction(r->dir, std::max<std::int64_t>(1, r->steps / 50))) {
        csv.write(agent, r->seed, step, fr);
        by_step[step].push_back(fr);
      }
      if (std::find(panel_agents.begin(), panel_agents.end(), agent) == panel_agents.end()) {
        panel_agents.push_back(agent);
        panel_files.push_back(fs::absolute(r->dir / "states.csv"));
      }
    }
    if (by_step.empty()) continue;
    frac_dat << "# " << gnuplot_line(agent) << "\n";
    for (const auto& [step, v] : by_step)
      frac_dat << step << " " << core::format_double(core::mean(v)) << " "
               << core::format_double(v.size() > 1 ? core::standard_error(v) : 0.0) << "\n";
    frac_dat << "\n\n";
  }
  f.commit();
  out.write_text("coverage.dat", frac_dat.str());
  std::ostringstream body;
  const std::size_t panels = panel_agents.size() + 1;
  body << "set multiplot layout 1," << panels << "\n"
       << "set datafile separator ','\nset xrange [-pi:pi]\nset yrange [-8:8]\n"
          "set xlabel 'theta'\nset ylabel 'theta dot'\nset palette rgb 33,13,10\n"
          "set cblabel 'training step'\n";
  for (std::size_t i = 0; i < panel_agents.size(); ++i)
    body << "set title " << gnuplot_quote(panel_agents[i] + ": states visited (first seed)")
         << " noenhanced\nplot " << gnuplot_quote(panel_files[i].string())
         << " every ::1 using 2:3:1 with dots linecolor palette notitle\n";
  body << "set datafile separator whitespace\nunset xrange\nset yrange [0:1]\nunset cblabel\n"
          "set xlabel 'agent steps'\nset ylabel 'fraction of 30x30 grid visited'\n"
          "set key bottom right noenhanced\nset grid\nset title 'coverage'\n"
       << band_plot("coverage.dat", panel_agents.size(), panel_agents) << "unset multiplot\n";
  render_plot(out, "coverage", body.str(), 500 * static_cast<int>(panels), 480);
}

}  // namespace

void render_deep_plots(const core::RunFolder& out, const std::vector<DeepRun>& runs) {
  if (runs.empty()) fail("render_deep_plots: no runs");
  const std::vector<std::string> agents = agent_order(runs);
  std::set<std::string> envs;
  for (const DeepRun& r : runs) envs.insert(r.env);
  std::string env_title;
  for (const std::string& e : envs) env_title += (env_title.empty() ? "" : ", ") + e;
  render_learning_curves(out, runs, agents, env_title);
  render_temperatures(out, runs, agents, env_title);
  render_coverage(out, runs, agents);
}

}  // namespace maxinfo::experiments
