// `maxinfo compare`: run every variant of a base config (the cartesian product of --vary lists)
// into one folder, draw every variant's curves on one plot and rank them with intervals.
#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/numeric_text.hpp"
#include "core/parallel.hpp"
#include "experiments/commands.hpp"
#include "experiments/common.hpp"
#include "experiments/plot.hpp"

namespace maxinfo::experiments {
namespace {

struct Variation {
  std::string key;
  std::vector<std::string> values;
};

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

Variation parse_vary(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    usage_fail("--vary '" + text +
               "': expected KEY=V1,V2,... (for example "
               "policy.eps-maxinfo.epsilon.alpha=0.25,0.333,0.5)");
  }
  Variation v{text.substr(0, eq), split_values(text.substr(eq + 1))};
  for (const auto& s : v.values)
    if (s.empty()) usage_fail("--vary '" + text + "': an empty value in the list");
  return v;
}

const Experiment& find_experiment(const ExperimentRegistry& registry, const std::string& name) {
  std::string names;
  for (const Experiment& e : registry) {
    if (e.name == name) return e;
    names += (names.empty() ? "" : ", ") + e.name;
  }
  usage_fail("compare: unknown experiment '" + name + "'; valid: " + names);
}

struct CompareOptions {
  CommonOptions common;
  std::string base;
  std::string experiment;
  std::vector<std::string> vary;
};

std::string fixed(double v, int p) {
  if (std::isnan(v)) return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(p) << v;
  return s.str();
}

int run_compare(const CompareOptions& o, const ExperimentRegistry& registry) {
  // The base config, and which experiment it is for.
  YAML::Node base = core::load_yaml_file(o.base, "--base file");
  if (!base.IsDefined() || base.IsNull()) base = YAML::Node(YAML::NodeType::Map);
  if (!base.IsMap()) usage_fail("--base '" + o.base + "': expected a YAML map of config keys");
  std::string name = o.experiment;
  if (base["experiment"]) {
    const std::string in_file = base["experiment"].Scalar();
    if (!name.empty() && name != in_file) {
      usage_fail("--experiment " + name + " contradicts 'experiment: " + in_file + "' in " +
                 o.base);
    }
    name = in_file;
    base.remove("experiment");
  }
  if (name.empty()) name = "bandit";
  const Experiment& experiment = find_experiment(registry, name);
  if (experiment.handoff) experiment.handoff();

  std::vector<Variation> vars;
  for (const auto& v : o.vary) vars.push_back(parse_vary(v));
  if (vars.empty()) usage_fail("compare: give at least one --vary KEY=V1,V2,...");
  std::size_t n = 1;
  for (const auto& v : vars) n *= v.values.size();
  if (n > 200) usage_fail("compare: " + std::to_string(n) + " variants; at most 200");

  // Every variant's config, resolved (and validated) before anything runs.
  struct Variant {
    std::string label;
    std::vector<std::string> sets;
    core::Config cfg;
  };
  std::vector<Variant> variants;
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t rest = i;
    std::vector<std::string> sets;
    std::string label;
    for (std::size_t k = vars.size(); k-- > 0;) {
      const auto& v = vars[k];
      const std::string& value = v.values[rest % v.values.size()];
      rest /= v.values.size();
      sets.insert(sets.begin(), v.key + "=" + value);
    }
    for (const auto& s : sets) label += (label.empty() ? "" : ", ") + s;
    core::Config cfg(experiment.defaults());
    cfg.merge_node(base, "file '" + o.base + "'");
    for (const auto& s : o.common.sets) cfg.set(s);
    for (const auto& s : sets) cfg.set(s, "--vary");
    if (o.common.seed_given) cfg.set("seed=" + std::to_string(o.common.seed));
    variants.push_back({label, sets, std::move(cfg)});
  }

  core::RunFolder top = create_run_folder(o.common, "compare");
  run_in_folder(top, [&] {
    struct Row {
      std::string variant, method;
      MethodScore score;
      std::size_t variant_index;
    };
    std::vector<Row> rows;
    std::ostringstream curves;  // gnuplot blocks, one per (variant, method)
    std::vector<std::string> titles;
    std::string x_label = "t", y_label, metric = "score";
    bool higher_is_better = false;
    nlohmann::json meta_variants = nlohmann::json::array();
    for (std::size_t i = 0; i < variants.size(); ++i) {
      const std::string dir = "variant-" + std::to_string(i + 1);
      core::RunFolder folder = core::RunFolder::create(top.path() / dir, false);
      folder.set_command_line(o.common.command_line);
      if (!o.common.quiet)
        std::cerr << "[" << i + 1 << "/" << n << "] " << variants[i].label << "\n";
      const ExperimentOutput out =
          experiment.run(variants[i].cfg, folder,
                         {o.common.threads, o.common.quiet,
                          "variant " + std::to_string(i + 1) + "/" + std::to_string(n)});
      x_label = out.x_label;
      y_label = out.y_label;
      metric = out.metric_name;
      higher_is_better = out.higher_is_better;
      for (const auto& s : out.scores) rows.push_back({variants[i].label, s.method, s, i});
      for (const auto& c : out.curves) {
        curves << "# " << variants[i].label << " | " << c.method << "\n";
        const std::size_t stride = std::max<std::size_t>(1, c.x.size() / 1000);
        for (std::size_t k = 0; k < c.x.size(); k += stride)
          curves << core::format_double(c.x[k]) << " " << core::format_double(c.mean[k]) << " "
                 << core::format_double(c.se[k]) << "\n";
        if ((c.x.size() - 1) % stride != 0)
          curves << core::format_double(c.x.back()) << " " << core::format_double(c.mean.back())
                 << " " << core::format_double(c.se.back()) << "\n";
        curves << "\n\n";
        titles.push_back(variants[i].label + " | " + c.method);
      }
      meta_variants.push_back({{"folder", dir}, {"sets", variants[i].sets}});
    }

    // compare.csv and the ranking (lower is better unless the experiment says otherwise).
    std::vector<std::size_t> order(rows.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return higher_is_better ? rows[a].score.mean > rows[b].score.mean
                              : rows[a].score.mean < rows[b].score.mean;
    });
    {
      core::AtomicFile file(top.path() / "compare.csv");
      core::CsvWriter csv(file.stream(), {"rank", "variant", "folder", "method", metric + "_mean",
                                          metric + "_se", "ci_lower", "ci_upper", "replicates"});
      for (std::size_t k = 0; k < order.size(); ++k) {
        const Row& r = rows[order[k]];
        csv.write(k + 1, r.variant, "variant-" + std::to_string(r.variant_index + 1), r.method,
                  r.score.mean, r.score.se, r.score.lower, r.score.upper, r.score.replicates);
      }
      file.commit();
    }
    top.write_text("comparison.dat", curves.str());
    std::ostringstream body;
    body << "set key outside right top box noenhanced\nset grid\nset xlabel "
         << gnuplot_quote(x_label) << "\nset ylabel " << gnuplot_quote(y_label) << "\nset title "
         << gnuplot_quote("compare: " + experiment.name + " (mean ± s.e.)") << " noenhanced\nplot ";
    for (std::size_t i = 0; i < titles.size(); ++i) {
      const std::string lc = "linecolor " + std::to_string(i + 1);
      body << (i ? ", \\\n     " : "") << "'comparison.dat' index " << i
           << " using 1:($2-$3):($2+$3) with filledcurves fillstyle transparent solid 0.15 "
              "noborder "
           << lc << " notitle, '' index " << i << " using 1:2 with lines linewidth 2 " << lc
           << " title " << gnuplot_quote(titles[i]);
    }
    body << "\n";
    render_plot(top, "comparison", body.str(), 1300, 650);
    top.write_meta(
        {{"command", "compare"},
         {"complete", true},
         {"experiment", experiment.name},
         {"base", o.base},
         {"vary", o.vary},
         {"variants", meta_variants},
         {"threads", o.common.threads == 0 ? core::default_threads() : o.common.threads}});

    std::size_t wv = 7, wm = 6;
    for (const Row& r : rows) {
      wv = std::max(wv, r.variant.size());
      wm = std::max(wm, r.method.size());
    }
    std::cout << "Ranking by " << metric
              << (higher_is_better ? " (higher is better" : " (lower is better")
              << "; 95% t intervals over replicates)\n"
              << std::left << std::setw(6) << "rank" << std::setw(static_cast<int>(wv) + 2)
              << "variant" << std::setw(static_cast<int>(wm) + 2) << "method" << std::right
              << std::setw(22) << (metric + " (mean +- se)") << std::setw(24) << "95% interval"
              << "\n";
    for (std::size_t k = 0; k < order.size(); ++k) {
      const Row& r = rows[order[k]];
      std::cout << std::left << std::setw(6) << k + 1 << std::setw(static_cast<int>(wv) + 2)
                << r.variant << std::setw(static_cast<int>(wm) + 2) << r.method << std::right
                << std::setw(21) << (fixed(r.score.mean, 2) + " +- " + fixed(r.score.se, 2))
                << std::setw(24)
                << ("[" + fixed(r.score.lower, 2) + ", " + fixed(r.score.upper, 2) + "]") << "\n";
    }
    std::cout << "results: " << top.target().string()
              << " (compare.csv, comparison.png/svg, variant-*/)\n";
  });
  return 0;
}

}  // namespace

void add_compare_command(CLI::App& app, CommandRunner& runner, const ExperimentRegistry& registry,
                         const std::vector<std::string>& command_line) {
  std::string names;
  for (const Experiment& e : registry) names += (names.empty() ? "" : ", ") + e.name;
  auto* cmd = app.add_subcommand(
      "compare", "Run variants of a config (--vary KEY=v1,v2,...), plot them together, rank them");
  cmd->footer(
      "Every combination of the --vary lists is one variant, run into variant-N/ of the output\n"
      "folder with the experiment's own outputs. The ranking and compare.csv order every\n"
      "(variant, method) by the final score (R_T for bandits) with 95% t intervals.\n"
      "The base config may name its experiment with a top-level 'experiment: NAME' key.\n"
      "Experiments: " +
      names +
      "\n"
      "Examples:\n"
      "  maxinfo compare --base experiments/configs/compare-eps-maxinfo-alpha.yaml \\\n"
      "      --vary policy.eps-maxinfo.epsilon.alpha=0.25,0.3333,0.5\n"
      "  maxinfo compare --base b.yaml --vary 'policy.boltzmann-maxinfo.tau=auto,{type: power, "
      "c: 1, alpha: 0.5}'");
  auto o = std::make_shared<CompareOptions>();
  o->common.command_line = command_line;
  cmd->add_option("--base", o->base, "Base config (YAML)")
      ->required()
      ->check(regular_file_validator("--base file"));
  cmd->add_option("--experiment", o->experiment,
                  "Experiment kind (default: the base config's 'experiment' key, else bandit)");
  cmd->add_option("--vary", o->vary, "KEY=V1,V2,... (repeatable; values parsed as YAML)")
      ->required();
  // --config is the base here; the other shared flags apply to every variant.
  cmd->add_option("--set", o->common.sets, "Override a config key in every variant (repeatable)");
  cmd->add_option("--out", o->common.out, "Output folder (default: results/compare-<UTC time>)");
  add_seed_option(*cmd, o->common.seed, "Master seed for every variant", &o->common.seed_given);
  add_threads_option(*cmd, o->common.threads, "Worker threads (0 = all cores)");
  cmd->add_flag("--force", o->common.force, "Overwrite a non-empty output folder");
  cmd->add_flag("--quiet", o->common.quiet, "No progress output");
  cmd->callback(
      [o, &runner, &registry] { runner = [o, &registry] { return run_compare(*o, registry); }; });
}

}  // namespace maxinfo::experiments
