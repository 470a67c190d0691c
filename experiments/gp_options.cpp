#include "experiments/gp_options.hpp"

#include <optional>

#include "experiments/key_tables.hpp"
#include "maxinfo/core/config.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"
#include "maxinfo/core/options.hpp"

namespace maxinfo::experiments {
namespace {

// x: a list of column names, read only with data (the built-in set has its own columns).
void read_columns(const core::OptionsReader& r, const std::string& k, GpSettings& o) {
  if (o.builtin()) return;
  const YAML::Node v = r.node(k);
  if (!v.IsDefined() || !v.IsSequence()) r.refuse(k, "a list of column names");
  o.x.clear();
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].IsScalar()) {
      usage_fail("config key '" + r.dotted(k) + "[" + std::to_string(i) +
                 "]': expected a string, got " + core::describe_yaml(v[i]));
    }
    o.x.push_back(v[i].Scalar());
  }
}

// grid_points: 0 (automatic) or a plain decimal integer >= 2.
void read_grid_points(const core::OptionsReader& r, const std::string& k, GpSettings& o) {
  const std::string what = "0 (automatic) or an integer >= 2";
  const YAML::Node v = r.node(k);
  const bool scalar = v.IsDefined() && v.IsScalar();
  if (scalar && core::is_non_decimal_integer(v.Scalar()))
    r.refuse(k, what + core::kPlainDecimalNote);
  const auto n = scalar ? core::parse_int64(v.Scalar()) : std::nullopt;
  if (!n || (*n != 0 && *n < 2)) r.refuse(k, what);
  o.grid_points = *n;
}

// The keys of the data: where it comes from and, per source, its columns or its size.
core::OptionSchema<GpSettings>& add_data_options(core::OptionSchema<GpSettings>& s) {
  using S = GpSettings;
  return s
      .text("data", &S::data, "\"\"",
            "CSV file with a header row; \"\" = the built-in synthetic 1-D data set",
            "a file path, or empty")
      .option({.key = "x",
               .accepts = "a list of column names",
               .default_yaml = "[]",
               .doc = "input columns of data; [] = every column except y"},
              read_columns)
      .option({.key = "y",
               .accepts = "a column name",
               .default_yaml = "y",
               .doc = "target column of data"},
              [](const core::OptionsReader& r, const std::string& k, S& o) {
                if (!o.builtin()) o.y = r.text(k);
              })
      .option({.key = "kernel",
               .accepts = "rbf, matern12, matern32 or matern52",
               .default_yaml = "matern52",
               .doc = "the covariance family, with ARD lengthscales (maxinfo list kernels)"},
              [](const core::OptionsReader& r, const std::string& k, S& o) {
                try {
                  o.kernel = gp::parse_kernel_type(r.text(k));
                } catch (const UsageError& e) {
                  usage_fail("config key '" + r.dotted(k) + "': " + e.what());
                }
              });
}

}  // namespace

const core::OptionSchema<GpSettings>& gp_options() {
  static const core::OptionSchema<GpSettings> schema = [] {
    using S = GpSettings;
    core::OptionSchema<S> s;
    s.seed("seed", &S::seed, "0",
           "master seed: the built-in data set and the random L-BFGS starts");
    add_data_options(s)
        .flag("fit_noise", &S::fit_noise, "true",
              "false keeps the noise variance at noise_init * var(y)")
        .positive("noise_init", &S::noise_init, "0.1",
                  "initial noise variance as a fraction of var(y)")
        .integer("restarts", &S::restarts, "5",
                 "random L-BFGS starts beside the data-scaled initial guess", 0, 1000)
        .integer("max_evaluations", &S::max_evaluations, "200",
                 "likelihood evaluations per L-BFGS start", 1, 1000000)
        .option({.key = "grid_points",
                 .accepts = "0 (automatic) or an integer >= 2",
                 .default_yaml = "0",
                 .doc = "points per axis of the prediction grid (at most 10^6 in all); 0 = 200 "
                        "(1-D), 50 (2-D), floor(20000^(1/d)) beyond"},
                read_grid_points)
        .option({.key = "synthetic.n",
                 .accepts = core::integer_range_text(2, kMaxGpPoints),
                 .default_yaml = "60",
                 .doc = "points in the built-in data set (used without data)"},
                [](const core::OptionsReader& r, const std::string& k, S& o) {
                  if (o.builtin()) o.synthetic_n = r.integer(k, 2, kMaxGpPoints);
                })
        .option({.key = "synthetic.noise_sd",
                 .accepts = "a number >= 0",
                 .default_yaml = "0.2",
                 .doc = "the observation noise sd of the built-in data set (used without data)"},
                [](const core::OptionsReader& r, const std::string& k, S& o) {
                  if (o.builtin())
                    o.synthetic_noise_sd = r.number(
                        k, [](double v) { return v >= 0; }, "a number >= 0");
                });
    return s;
  }();
  return schema;
}

namespace {

// Here rather than in cmd_gp.cpp: whatever links the declaration (the CLI, its tests) lists it.
const bool key_table_registered = register_key_table(
    {.name = "gp",
     .description = "maxinfo gp: the data, the kernel, the fit and the prediction grid",
     .keys = [] { return gp_options().docs(); }});

}  // namespace

}  // namespace maxinfo::experiments
