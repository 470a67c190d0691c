// `maxinfo bandit`: GP and independent-arm bandit experiments (replicates × policies), the tidy
// step CSV, the summary table and the regret plots; also the "bandit" experiment of compare.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>

#include "experiments/bandit_report.hpp"
#include "experiments/commands.hpp"
#include "experiments/common.hpp"
#include "experiments/key_tables.hpp"
#include "maxinfo/bandits/runner.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/parallel.hpp"
#include "maxinfo/core/progress.hpp"

namespace maxinfo::experiments {
namespace {

const bool key_table_registered =
    register_key_table({.name = "bandit",
                        .description = "maxinfo bandit (and compare's bandit experiment): the "
                                       "run, problem, arms and model keys (policy.*: maxinfo list "
                                       "policies)",
                        .keys = bandits::bandit_config_keys});

// Runs a resolved config, already parsed into settings, into an empty folder: the one code path
// of `bandit` and compare.
ExperimentOutput run_bandit_experiment(const core::Config& cfg,
                                       const bandits::BanditSettings& settings,
                                       const core::RunFolder& folder, const RunContext& ctx,
                                       BanditReport* report_out = nullptr) {
  folder.write_text("config.yaml", cfg.to_yaml_string());
  const std::size_t tasks =
      settings.policies.size() * static_cast<std::size_t>(settings.replicates);
  core::Progress progress(ctx.label.empty() ? "bandit" : ctx.label,
                          static_cast<std::int64_t>(tasks), ctx.quiet);
  const auto start = std::chrono::steady_clock::now();
  const bandits::BanditResults results = bandits::run_bandit(
      settings, ctx.threads, [&](std::size_t, std::size_t) { progress.advance(); });
  progress.finish();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_steps_csv(folder, results);
  BanditReport report = make_report(settings, results);
  write_report_csvs(folder, report);
  render_bandit_plots(folder, report);
  folder.write_meta({{"command", "bandit"},
                     {"complete", true},
                     {"seeds", {{"master", settings.seed}}},
                     {"threads", ctx.threads == 0 ? core::default_threads() : ctx.threads},
                     {"run_seconds", seconds}});
  ExperimentOutput out = to_experiment_output(report);
  // replicate r of every policy plays the same problem draw: the pairs sweep collect tests
  for (std::size_t p = 0; p < out.scores.size() && p < results.traces.size(); ++p)
    for (const bandits::RunTrace& tr : results.traces[p]) {
      double cum = 0.0;
      for (double r : tr.regret) cum += r;
      out.scores[p].per_replicate["R_T"].push_back(cum);
      out.scores[p].per_replicate["simple_regret"].push_back(
          tr.simple_regret.empty() ? std::nan("") : tr.simple_regret.back());
    }
  if (report_out != nullptr) *report_out = std::move(report);
  return out;
}

int run_bandit_command(const CommonOptions& opts, const YAML::Node& flags) {
  const core::Config cfg = load_config(bandits::bandit_defaults(), opts, flags);
  // Parsed once, before a folder exists, so bad input leaves nothing behind.
  const bandits::BanditSettings settings = bandits::parse_bandit_settings(cfg);
  core::RunFolder folder = create_run_folder(opts, "bandit");
  BanditReport report;
  run_in_folder(folder, [&] {
    run_bandit_experiment(cfg, settings, folder, {opts.threads, opts.quiet, "bandit"}, &report);
  });
  std::cout << report.title << "\n";
  print_summary_table(std::cout, report.summary);
  std::cout
      << "results: " << folder.path().string()
      << " (steps.csv, summary.csv, curves.csv, regret*.png/svg, simple_regret, exploration)\n";
  return 0;
}

}  // namespace

Experiment bandit_experiment() {
  return {"bandit",
          "GP / independent-arm bandits (maxinfo bandit)",
          bandits::bandit_defaults,
          [](const core::Config& cfg, const core::RunFolder& folder, const RunContext& ctx) {
            return run_bandit_experiment(cfg, bandits::parse_bandit_settings(cfg), folder, ctx);
          },
          {},
          {},
          [](const core::Config& cfg) {
            // 65 µs per policy-step of the default run (18 CPU-s for 7 policies x 20 replicates
            // x 2000 steps on K = 500 arms), scaled by the arm count; continuous mode 9 ms
            // (hartmann6, T = 200, 1000 candidates, refits every 10 steps; docs/performance.md).
            const bandits::BanditSettings s = bandits::parse_bandit_settings(cfg);
            const double arms = static_cast<double>(s.problem.arm_count);
            const double per_step =
                s.problem.continuous() ? 9e-3 : 65e-6 * std::max(1.0, arms / 500.0);
            return per_step * static_cast<double>(s.policies.size()) *
                   static_cast<double>(s.replicates) * static_cast<double>(s.horizon);
          }};
}

void add_bandit_command(CLI::App& app, CommandRunner& runner,
                        const std::vector<std::string>& command_line) {
  auto* cmd = app.add_subcommand(
      "bandit", "Run bandit policies on replicated problems; write regret CSVs, a summary, plots");
  cmd->footer(
      "With no arguments it runs the built-in experiment: gp-sample (RBF, d = 2, K = 500 arms,\n"
      "sigma_n = 0.1), T = 2000, 20 replicates, policies eps-maxinfo, boltzmann-maxinfo, gp-ucb,\n"
      "gp-ts, eps-greedy, boltzmann, greedy.\n"
      "Config sections (--config FILE.yaml or --set KEY=VALUE; 'maxinfo list keys bandit'\n"
      "prints every key with its default, what it accepts and what it means):\n"
      "  seed horizon replicates  problem.{name,dim,noise_sd,kernel,lengthscale,...}\n"
      "  arms.{type,count,per_axis,file}  model.{kernel,noise_sd,refit_every,...}\n"
      "  policies: [NAME | {name: NAME, label: LABEL, PARAM: VALUE}]\n"
      "  policy.NAME.PARAM, e.g. --set policy.eps-maxinfo.epsilon.alpha=0.25\n"
      "'maxinfo list policies' / 'maxinfo list problems' print the registries with defaults.\n"
      "Writes: steps.csv (tidy, one row per policy, replicate and step), summary.csv,\n"
      "curves.csv, references.csv, regret / regret_loglog / simple_regret / exploration\n"
      "(.png, .svg, .gp), config.yaml, meta.json. 'maxinfo plot DIR' redraws the plots.\n"
      "Example: maxinfo bandit --policies eps-maxinfo,gp-ucb --horizon 500 --out runs/b1");
  auto common = std::make_shared<CommonOptions>();
  common->command_line = command_line;
  auto policies = std::make_shared<std::vector<std::string>>();
  auto problem = std::make_shared<std::string>();
  // -T and -R are kept as text and checked with their config keys (horizon, replicates), so every
  // value is validated against the key's range and none is a hidden "not given" sentinel.
  auto horizon = std::make_shared<std::string>();
  auto replicates = std::make_shared<std::string>();
  cmd->add_option("--policies", *policies, "Policies to run, comma-separated")->delimiter(',');
  cmd->add_option("--problem", *problem, "Problem name (default: gp-sample)");
  CLI::Option* horizon_opt =
      cmd->add_option("--horizon,-T", *horizon, "Steps per run T (default: 2000)");
  CLI::Option* replicates_opt =
      cmd->add_option("--replicates,-R", *replicates, "Replicates (default: 20)");
  add_common_options(*cmd, *common);
  cmd->callback([=, &runner] {
    YAML::Node flags(YAML::NodeType::Map);
    if (!policies->empty()) flags["policies"] = *policies;
    if (!problem->empty()) flags["problem"]["name"] = *problem;
    if (horizon_opt->count() > 0) flags["horizon"] = *horizon;
    if (replicates_opt->count() > 0) flags["replicates"] = *replicates;
    runner = [common, flags] { return run_bandit_command(*common, flags); };
  });
}

}  // namespace maxinfo::experiments
