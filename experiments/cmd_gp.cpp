// `maxinfo gp`: fit a GP's hyperparameters to a CSV and write the posterior, a summary and a plot.
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "experiments/commands.hpp"
#include "experiments/common.hpp"
#include "experiments/gp_options.hpp"
#include "experiments/key_tables.hpp"
#include "experiments/plot.hpp"
#include "maxinfo/core/csv.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"
#include "maxinfo/core/option_schema.hpp"
#include "maxinfo/core/options.hpp"
#include "maxinfo/core/parallel.hpp"
#include "maxinfo/core/progress.hpp"
#include "maxinfo/core/rng.hpp"
#include "maxinfo/gp/likelihood.hpp"

namespace maxinfo::experiments {
namespace {

struct Dataset {
  Eigen::MatrixXd X;
  Eigen::VectorXd y;
  std::vector<std::string> x_names;
  std::string y_name;
};

// f(x) = sin(3x) + 0.3x on [0, 4] with Gaussian noise: smooth, not periodic, easy to eyeball.
Dataset synthetic_data(const GpSettings& s) {
  // An exact GP holds n x n kernel matrices: 20000 points already take about 6 GB.
  const std::int64_t n = s.synthetic_n;
  const double sd = s.synthetic_noise_sd;
  core::Rng rng = core::make_rng(s.seed, {core::stream_id(core::StreamPurpose::problem)});
  Dataset d{Eigen::MatrixXd(n, 1), Eigen::VectorXd(n), {"x"}, "y"};
  for (Eigen::Index i = 0; i < n; ++i) {
    const double x = 4.0 * core::uniform01(rng);
    d.X(i, 0) = x;
    d.y[i] = std::sin(3.0 * x) + 0.3 * x + sd * core::standard_normal(rng);
  }
  return d;
}

Dataset csv_data(const GpSettings& s) {
  const std::string& file = s.data;
  const core::CsvTable table = core::read_csv(file);
  Dataset d;
  d.y_name = s.y;
  const std::size_t ycol = table.column(d.y_name);
  d.x_names = s.x;
  if (d.x_names.empty()) {
    for (const std::string& h : table.header)
      if (h != d.y_name) d.x_names.push_back(h);
  }
  if (d.x_names.empty())
    throw UsageError("'" + file + "' has no input column besides '" + d.y_name + "'");
  std::vector<std::size_t> xcols;
  for (std::size_t i = 0; i < d.x_names.size(); ++i) {
    const std::string& name = d.x_names[i];
    if (name == d.y_name)
      throw UsageError("column '" + name + "' is both an input (--x) and the target (--y)");
    for (std::size_t j = 0; j < i; ++j) {
      if (d.x_names[j] == name) {
        throw UsageError("config key 'x': column '" + name +
                         "' is listed twice; give each input column once");
      }
    }
    xcols.push_back(table.column(name));
  }
  const auto n = static_cast<Eigen::Index>(table.rows.size());
  if (n < 2)
    throw UsageError("'" + file + "' has " + std::to_string(n) +
                     " data rows; a fit needs at least 2");
  d.X.resize(n, static_cast<Eigen::Index>(xcols.size()));
  d.y.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto r = static_cast<std::size_t>(i);
    for (std::size_t j = 0; j < xcols.size(); ++j)
      d.X(i, static_cast<Eigen::Index>(j)) = core::parse_double_field(table, r, xcols[j], file);
    d.y[i] = core::parse_double_field(table, r, ycol, file);
  }
  return d;
}

// The mean of v without overflow (scaled by its largest magnitude).
double stable_mean(const Eigen::VectorXd& v) {
  const double top = v.cwiseAbs().maxCoeff();
  return top > 0.0 ? top * (v / top).mean() : 0.0;
}

// Refuses, by column, data a fit cannot scale: an input whose span leaves a double's range, or a
// target whose spread about its mean is outside what the standardised fit can map back.
void check_columns(const Dataset& d, const std::string& source) {
  for (Eigen::Index j = 0; j < d.X.cols(); ++j) {
    const double span = d.X.col(j).maxCoeff() - d.X.col(j).minCoeff();
    if (!std::isfinite(span)) {
      throw UsageError("column '" + d.x_names[static_cast<std::size_t>(j)] + "' of " + source +
                       ": its values span from " + core::format_double(d.X.col(j).minCoeff()) +
                       " to " + core::format_double(d.X.col(j).maxCoeff()) +
                       ", beyond a double's range; rescale the column");
    }
  }
  const Eigen::VectorXd centred = d.y.array() - stable_mean(d.y);
  const double top = centred.cwiseAbs().maxCoeff();
  const double sd =
      top > 0.0
          ? top * std::sqrt((centred / top).squaredNorm() / static_cast<double>(centred.size()))
          : 0.0;
  const double hi = gp::max_target_scale(), lo = gp::min_target_scale();
  if (!(sd <= hi) || (sd > 0.0 && sd < lo)) {
    throw UsageError("column '" + d.y_name + "' of " + source + ": its standard deviation is " +
                     core::format_double(sd) + ", outside [" + core::format_double(lo) + ", " +
                     core::format_double(hi) +
                     "] where the fitted outputscale and noise (up to 1e4 times its square) "
                     "stay within a double's range; rescale the column");
  }
}

// A regular grid spanning the data (5% margin per side); per_axis_setting is grid_points, read
// by gp_options() (0 or >= 2).
Eigen::MatrixXd prediction_grid(const Eigen::MatrixXd& X, std::int64_t per_axis_setting) {
  const auto d = X.cols();
  std::int64_t per_axis = per_axis_setting;
  if (per_axis == 0) {
    per_axis = d == 1   ? 200
               : d == 2 ? 50
                        : std::max<std::int64_t>(
                              2, static_cast<std::int64_t>(std::floor(std::pow(2e4, 1.0 / d))));
  }
  const double total = std::pow(static_cast<double>(per_axis), static_cast<double>(d));
  if (total > 1e6) {
    throw UsageError("config key 'grid_points': expected at most 10^6 grid points in all, got '" +
                     std::to_string(per_axis) + "' per axis in " + std::to_string(d) +
                     " dimensions; choose a smaller value");
  }
  const Eigen::VectorXd lo = X.colwise().minCoeff(), hi = X.colwise().maxCoeff();
  const auto m = static_cast<Eigen::Index>(total);
  Eigen::MatrixXd G(m, d);
  for (Eigen::Index i = 0; i < m; ++i) {
    Eigen::Index rest = i;
    for (Eigen::Index j = 0; j < d; ++j) {
      const auto k = rest % per_axis;
      rest /= per_axis;
      const double span = hi[j] - lo[j] > 0 ? hi[j] - lo[j] : 1.0;
      const double a = lo[j] - 0.05 * span, b = hi[j] + 0.05 * span;
      G(i, j) = a + (b - a) * static_cast<double>(k) / static_cast<double>(per_axis - 1);
    }
  }
  return G;
}

void write_posterior_csv(const core::RunFolder& folder, const std::string& name,
                         const Dataset& data, const Eigen::MatrixXd& X, const gp::Prediction& p,
                         const Eigen::VectorXd* y) {
  std::vector<std::string> header = data.x_names;
  if (y) header.push_back(data.y_name);
  for (const char* c : {"mean", "sd", "sd_predictive"}) header.emplace_back(c);
  core::AtomicFile file(folder.path() / name);
  core::CsvWriter csv(file.stream(), header);
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    std::vector<std::string> row;
    for (Eigen::Index j = 0; j < X.cols(); ++j) row.push_back(core::format_double(X(i, j)));
    if (y) row.push_back(core::format_double((*y)[i]));
    row.push_back(core::format_double(p.mean[i]));
    row.push_back(core::format_double(std::sqrt(p.latent_variance[i])));
    row.push_back(core::format_double(std::sqrt(p.predictive_variance[i])));
    csv.row(row);
  }
  file.commit();
}

std::string posterior_plot_body(const Dataset& d, const std::string& kernel_text) {
  std::ostringstream s;
  s << "set datafile separator ','\n"
    << "set key top left box opaque\n"
    << "set grid\n"
    << "set xlabel " << gnuplot_quote(d.x_names[0]) << "\n"
    << "set ylabel " << gnuplot_quote(d.y_name) << "\n"
    << "set title " << gnuplot_quote("GP posterior: " + kernel_text) << " noenhanced\n"
    << "plot 'posterior_grid.csv' skip 1 using 1:($2-2*$3):($2+2*$3) with filledcurves "
       "fillcolor rgb '#a0c4e8' fillstyle transparent solid 0.5 title 'mean ± 2σ (latent)', \\\n"
    << "     '' skip 1 using 1:2 with lines linecolor rgb '#1f4e89' linewidth 2 title 'posterior "
       "mean', \\\n"
    << "     'posterior_data.csv' skip 1 using 1:2 with points pointtype 7 pointsize 0.6 "
       "linecolor rgb '#c0392b' title 'data'\n";
  return s.str();
}

// Two heat maps side by side: the posterior mean and the latent sd, with the data on top.
std::string posterior_map_body(const Dataset& d, const std::string& kernel_text) {
  std::ostringstream s;
  const std::string points =
      "'posterior_data.csv' skip 1 using 1:2:(0) with points pointtype 7 pointsize 0.5 "
      "linecolor rgb '#e74c3c' title 'data'";
  s << "set datafile separator ','\n"
    << "set multiplot layout 1,2 title " << gnuplot_quote("GP posterior: " + kernel_text)
    << " noenhanced\n"
    << "set view map\nset size ratio -1\nset autoscale fix\nset key bottom right opaque\n"
    << "set palette defined (0 '#440154', 1 '#3b528b', 2 '#21918c', 3 '#5ec962', 4 '#fde725')\n"
    << "set xlabel " << gnuplot_quote(d.x_names[0]) << " noenhanced\n"
    << "set ylabel " << gnuplot_quote(d.x_names[1]) << " noenhanced\n"
    << "set title " << gnuplot_quote("posterior mean of " + d.y_name) << " noenhanced\n"
    << "splot 'posterior_grid.csv' skip 1 using 1:2:3 with image notitle, " << points << "\n"
    << "set title 'posterior sd (latent)'\n"
    << "splot 'posterior_grid.csv' skip 1 using 1:2:4 with image notitle, " << points << "\n"
    << "unset multiplot\n";
  return s.str();
}

// Fits, predicts and writes every output of `maxinfo gp` into the (new, empty) run folder.
namespace {

// The fit from a data-scaled initial guess: ℓ = 0.3·range, s² = var(y), σ_n² = noise_init·var(y),
// m = mean(y); restarts, seed and noise fitting from the settings.
gp::FitResult fit_gp(const CommonOptions& opts, const GpSettings& s, const Dataset& data) {
  const int restarts = s.restarts;
  const int max_evals = s.max_evaluations;
  const double noise_init = s.noise_init;
  const Eigen::VectorXd range =
      (data.X.colwise().maxCoeff() - data.X.colwise().minCoeff()).transpose();
  const double mean_y = stable_mean(data.y);
  const double var_y = std::max((data.y.array() - mean_y).square().mean(), 1e-12);
  Eigen::VectorXd ls = (0.3 * range.array()).max(1e-3);
  const gp::Hyperparameters initial{gp::Kernel(s.kernel, ls, var_y), noise_init * var_y, mean_y};
  gp::FitOptions fit_options;
  fit_options.restarts = restarts;
  fit_options.threads = opts.threads;
  fit_options.seed = s.seed;
  fit_options.fit_noise = s.fit_noise;
  fit_options.optimizer.max_evaluations = max_evals;
  core::Progress progress("fit", restarts + 1, opts.quiet);
  fit_options.on_start_done = [&](int, int) { progress.advance(); };
  gp::FitResult fit = gp::fit_hyperparameters(initial, data.X, data.y, fit_options);
  progress.finish();
  return fit;
}

// summary.json: the fitted hyperparameters, the fit's starts and any bound it ended on.
nlohmann::json gp_summary(const Dataset& data, const gp::FitResult& fit,
                          const gp::GaussianProcess& model, const gp::Prediction& at_data) {
  const gp::Kernel& k = fit.hyperparameters.kernel;
  nlohmann::json summary;
  summary["kernel"] = gp::kernel_type_name(k.type());
  summary["inputs"] = data.x_names;
  summary["target"] = data.y_name;
  summary["n"] = data.y.size();
  summary["lengthscales"] =
      std::vector<double>(k.lengthscales().data(), k.lengthscales().data() + k.dim());
  summary["outputscale"] = k.outputscale();
  summary["noise_variance"] = fit.hyperparameters.noise_variance;
  summary["prior_mean"] = fit.hyperparameters.prior_mean;
  summary["log_marginal_likelihood"] = fit.log_likelihood;
  summary["jitter_events"] = model.jitter_events();
  summary["rmse_at_data"] =
      std::sqrt((at_data.mean - data.y).squaredNorm() / static_cast<double>(data.y.size()));
  nlohmann::json starts = nlohmann::json::array();
  for (const gp::FitStart& s : fit.starts) {
    starts.push_back({{"status", s.status},
                      {"ok", s.ok},
                      {"log_marginal_likelihood", std::isfinite(s.log_likelihood)
                                                      ? nlohmann::json(s.log_likelihood)
                                                      : nlohmann::json(nullptr)},
                      {"evaluations", s.evaluations}});
  }
  nlohmann::json at_bounds = nlohmann::json::array();
  for (const gp::BoundHit& h : fit.at_bounds) {
    at_bounds.push_back({{"parameter", h.parameter},
                         {"value", h.value},
                         {"bound", h.bound},
                         {"side", h.upper ? "upper" : "lower"}});
  }
  summary["fit"] = {{"optimizer", "NLopt LD_LBFGS"},
                    {"best_start", fit.best_start},
                    {"starts", starts},
                    {"standardised_by", fit.target_scale},
                    {"at_bounds", at_bounds}};
  return summary;
}

// The fit on stdout; a warning on stderr when it ended on a bound of its search box.
void print_gp_fit(const core::RunFolder& folder, const GpSettings& s, const Dataset& data,
                  const gp::FitResult& fit) {
  const gp::Kernel& k = fit.hyperparameters.kernel;
  std::cout << "GP fit on " << data.y.size() << " points in " << data.X.cols() << "-D ("
            << (s.builtin() ? "built-in synthetic data" : s.data) << ")\n"
            << "  kernel                   " << k.describe() << "\n"
            << "  noise variance           " << fit.hyperparameters.noise_variance << "\n"
            << "  log marginal likelihood  " << fit.log_likelihood << "\n"
            << "  L-BFGS starts            " << fit.starts.size() << " (best: " << fit.best_start
            << ", status '" << fit.starts[static_cast<std::size_t>(fit.best_start)].status << "')\n"
            << "  results                  " << folder.target().string() << "\n";
  if (!fit.at_bounds.empty()) {
    std::cerr << "warning: the fit ended on a bound of its search box (" +
                     gp::describe_bound_hits(fit.at_bounds) +
                     "): the box, not the data, set that value; summary.json lists it under "
                     "fit.at_bounds\n";
  }
}

}  // namespace

void write_gp_run(const core::RunFolder& folder, const CommonOptions& opts, const core::Config& cfg,
                  const GpSettings& s, const Dataset& data, const Eigen::MatrixXd& grid) {
  folder.write_text("config.yaml", cfg.to_yaml_string());
  if (s.builtin()) {
    core::AtomicFile file(folder.path() / "data.csv");
    core::CsvWriter csv(file.stream(), {data.x_names[0], data.y_name});
    for (Eigen::Index i = 0; i < data.y.size(); ++i) csv.write(data.X(i, 0), data.y[i]);
    file.commit();
  }
  const gp::FitResult fit = fit_gp(opts, s, data);
  gp::GaussianProcess model(fit.hyperparameters);
  model.fit(data.X, data.y);
  const gp::Prediction at_data = model.predict(data.X);
  const gp::Prediction at_grid = model.predict(grid);
  write_posterior_csv(folder, "posterior_data.csv", data, data.X, at_data, &data.y);
  write_posterior_csv(folder, "posterior_grid.csv", data, grid, at_grid, nullptr);
  folder.write_text("summary.json", gp_summary(data, fit, model, at_data).dump(2) + "\n");
  const std::string kernel = fit.hyperparameters.kernel.describe();
  if (data.X.cols() == 1) render_plot(folder, "posterior", posterior_plot_body(data, kernel));
  if (data.X.cols() == 2)
    render_plot(folder, "posterior", posterior_map_body(data, kernel), 1200, 540);
  folder.write_meta({{"command", "gp"},
                     {"complete", true},
                     {"seeds", {{"master", s.seed}}},
                     {"threads", opts.threads == 0 ? core::default_threads() : opts.threads}});
  print_gp_fit(folder, s, data, fit);
}

int run_gp(const CommonOptions& opts, const YAML::Node& flags) {
  const core::Config cfg =
      load_config(gp_options().defaults(core::NestedStyle::block), opts, flags);
  const GpSettings s = gp_options().parse(cfg.root(), "");  // every key, before the folder exists
  const Dataset data = s.builtin() ? synthetic_data(s) : csv_data(s);
  check_columns(data, s.builtin() ? "the built-in data" : "'" + s.data + "'");
  if (data.y.size() > kMaxGpPoints) {
    throw UsageError("config key 'data': " + std::to_string(data.y.size()) +
                     " points; an exact GP needs about " +
                     core::format_double(std::round(16.0 * static_cast<double>(data.y.size()) *
                                                    static_cast<double>(data.y.size()) / 1e9)) +
                     " GB for its n x n matrices, and the limit is " +
                     std::to_string(kMaxGpPoints) + " points (subsample the data)");
  }
  const Eigen::MatrixXd grid = prediction_grid(data.X, s.grid_points);

  core::RunFolder folder = create_run_folder(opts, "gp");
  run_in_folder(folder, [&] { write_gp_run(folder, opts, cfg, s, data, grid); });
  return 0;
}

}  // namespace

namespace {

// The help footer's key list: the declared keys, two spaces in, wrapped at 81 columns.
std::string gp_key_list() {
  std::string out, line = " ";
  for (const core::OptionDoc& d : gp_options().docs()) {
    if (line.size() + 1 + d.key.size() > 81) {
      out += line + "\n";
      line = " ";
    }
    line += " " + d.key;
  }
  return out + line;
}

}  // namespace

void add_gp_command(CLI::App& app, CommandRunner& runner,
                    const std::vector<std::string>& command_line) {
  auto* cmd = app.add_subcommand(
      "gp", "Fit GP hyperparameters to a CSV; write the posterior, summary.json and a plot");
  cmd->footer(
      "Without --data it runs on a built-in synthetic 1-D data set.\n"
      "Config keys (--config FILE.yaml, or --set KEY=VALUE, e.g. --set synthetic.n=200):\n" +
      gp_key_list() +
      "      (maxinfo list keys gp and docs/gp.md explain each)\n"
      "Writes: summary.json (hyperparameters, log marginal likelihood, each L-BFGS start's\n"
      "status), posterior_data.csv, posterior_grid.csv, posterior.png/.svg (the mean ± 2σ band\n"
      "for 1-D data, mean and sd maps for 2-D data), config.yaml, meta.json.\n"
      "Example: maxinfo gp --data points.csv --x x1,x2 --y y --kernel matern52 --out runs/gp1");
  auto common = std::make_shared<CommonOptions>();
  common->command_line = command_line;
  auto data = std::make_shared<std::string>();
  auto x = std::make_shared<std::vector<std::string>>();
  auto y = std::make_shared<std::string>();
  auto kernel = std::make_shared<std::string>();
  auto restarts = std::make_shared<std::string>();
  cmd->add_option("--data", *data, "CSV file with a header row (default: built-in synthetic data)")
      ->check(regular_file_validator("data file"));
  cmd->add_option("--x", *x, "Input columns, comma-separated (default: all but --y)")
      ->delimiter(',');
  cmd->add_option("--y", *y, "Target column (default: y)");
  cmd->add_option("--kernel", *kernel, "rbf, matern12, matern32 or matern52 (default: matern52)");
  // Kept as text and checked with the config key, so every value (-1 included) is validated.
  CLI::Option* restarts_opt =
      cmd->add_option("--restarts", *restarts, "Random L-BFGS restarts (default: 5)");
  add_common_options(*cmd, *common);
  cmd->callback([=, &runner] {
    YAML::Node flags(YAML::NodeType::Map);
    if (!data->empty()) flags["data"] = *data;
    if (!x->empty()) flags["x"] = *x;
    if (!y->empty()) flags["y"] = *y;
    if (!kernel->empty()) flags["kernel"] = *kernel;
    if (restarts_opt->count() > 0) flags["restarts"] = *restarts;
    runner = [common, flags] { return run_gp(*common, flags); };
  });
}

}  // namespace maxinfo::experiments
