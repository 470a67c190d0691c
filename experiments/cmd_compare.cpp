// `maxinfo compare`: run every variant of a base config (the cartesian product of --vary lists)
// into one folder, draw every variant's curves on one plot and rank them with intervals.
#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "experiments/commands.hpp"
#include "experiments/common.hpp"
#include "experiments/plot.hpp"
#include "experiments/sweep.hpp"
#include "maxinfo/core/csv.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"
#include "maxinfo/core/parallel.hpp"

namespace maxinfo::experiments {
namespace {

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
  std::vector<std::string> seeds;
};

// compare is a sweep run here, in this process, then collected: the same expansion, cells and
// report as `maxinfo sweep plan|run|collect` on a sweep file with this base, grid and seeds.
namespace {

// The --base file (a map of config keys, without its 'experiment' key) and the experiment's
// name: --experiment, else the file's 'experiment', else bandit.
std::pair<YAML::Node, std::string> read_compare_base(const CompareOptions& o) {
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
  return {base, name};
}

// The sweep compare runs: the base, --set, one axis per --vary, the seeds (--seed or --seeds).
SweepSpec compare_spec(const CompareOptions& o, const YAML::Node& base, const std::string& name,
                       const Experiment& experiment) {
  SweepSpec spec;
  spec.origin = "compare";
  spec.vary_flag = "--vary";
  spec.experiment = experiment.name;
  spec.command = name == "tabular" ? "tabular run" : name == "deep" ? "deep train" : name;
  spec.base.push_back({base, "file '" + o.base + "'"});
  spec.sets = o.common.sets;
  for (const auto& v : o.vary) spec.axes.push_back(parse_vary_option(v));
  if (spec.axes.empty()) usage_fail("compare: give at least one --vary KEY=V1,V2,...");
  if (!o.seeds.empty() && o.common.seed_given)
    usage_fail("compare: give --seed or --seeds, not both");
  if (o.common.seed_given) spec.seeds = {o.common.seed};
  for (const std::string& s : o.seeds) {
    const std::uint64_t v = parse_seed_text(s, "--seeds");
    if (std::find(spec.seeds.begin(), spec.seeds.end(), v) != spec.seeds.end())
      usage_fail("--seeds: seed " + s + " is listed twice");
    spec.seeds.push_back(v);
  }
  return spec;
}

}  // namespace

int run_compare(const CompareOptions& o, const ExperimentRegistry& registry) {
  const auto [base, name] = read_compare_base(o);
  const Experiment& experiment = find_experiment(registry, name);
  if (experiment.handoff) experiment.handoff();
  SweepSpec spec = compare_spec(o, base, name, experiment);
  const SweepPlan plan = expand_sweep(std::move(spec), experiment.defaults());
  if (plan.variants.size() > 200)
    usage_fail("compare: " + std::to_string(plan.variants.size()) +
               " variants; at most 200 (a larger grid is a sweep: maxinfo sweep plan)");

  core::RunFolder top = create_run_folder(o.common, "compare");
  run_in_folder(top, [&] {
    top.write_text("sweep.yaml", YAML::Dump(plan_to_yaml(plan)) + "\n");
    const std::size_t n = plan.cells.size();
    for (const SweepCell& cell : plan.cells) {
      const std::string label =
          plan.variants[cell.variant].label +
          (plan.spec.seeds.size() > 1 ? ", seed " + std::to_string(cell.seed) : std::string());
      if (!o.common.quiet) std::cerr << "[" << cell.id + 1 << "/" << n << "] " << label << "\n";
      run_cell_here(top.path(), plan, cell, experiment,
                    {o.common.threads, o.common.quiet,
                     "cell " + std::to_string(cell.id + 1) + "/" + std::to_string(n)});
    }
    collect_sweep(top.path(), plan, top, false);
    top.write_meta(
        {{"command", "compare"},
         {"complete", true},
         {"experiment", experiment.name},
         {"base", o.base},
         {"vary", o.vary},
         {"cells", n},
         {"threads", o.common.threads == 0 ? core::default_threads() : o.common.threads}});
    std::cout << "results: " << top.target().string()
              << " (compare.csv, curves.csv, comparison.png/svg, cells/)\n";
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
      "Every combination of the --vary lists is one variant; each (variant, seed) is one cell, "
      "run\n"
      "into cells/NNN/ of the output folder with the experiment's own outputs. The ranking and\n"
      "compare.csv order every (variant, method) by the final score (R_T for bandits) pooled over\n"
      "replicates and seeds, with 95% t intervals; curves.csv holds the mean curves.\n"
      "compare is `maxinfo sweep` run here and collected (docs/sweeps.md), in one process.\n"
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
  cmd->add_option("--seeds", o->seeds,
                  "Seeds, comma-separated: one cell per variant and seed (default: the config's)")
      ->delimiter(',');
  // --config is the base here; the other shared flags apply to every variant.
  cmd->add_option("--set", o->common.sets, "Override a config key in every variant (repeatable)");
  cmd->add_option("--out", o->common.out, "Output folder (default: results/compare-<UTC time>)")
      ->check(non_empty_validator("--out", "a folder"));
  add_seed_option(*cmd, o->common.seed, "Master seed for every variant", &o->common.seed_given);
  add_threads_option(*cmd, o->common.threads, "Worker threads (0 = all cores)");
  cmd->add_flag("--force", o->common.force, "Overwrite a non-empty output folder");
  cmd->add_flag("--quiet", o->common.quiet, "No progress output");
  cmd->callback(
      [o, &runner, &registry] { runner = [o, &registry] { return run_compare(*o, registry); }; });
}

}  // namespace maxinfo::experiments
