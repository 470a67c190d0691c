// What `maxinfo bandit` writes and draws: the tidy step CSV, the summary, the mean curves and the
// regret plots; `maxinfo plot` rebuilds the same report from a run folder's CSVs.
#pragma once

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "experiments/experiment.hpp"
#include "maxinfo/bandits/runner.hpp"
#include "maxinfo/core/run_folder.hpp"

namespace maxinfo::experiments {

/// One policy's curves over t: mean ± standard error of R_t and of the simple regret, and the mean
/// of its exploration parameters (NaN where it has none).
struct PolicyCurves {
  std::string label;
  std::vector<double> regret_mean, regret_se, simple_mean, simple_se, epsilon, tau, lambda;
};

/// A theory reference curve for the log–log plot: its shape over t, scaled to meet a policy's
/// mean curve at T/10 (the bounds' constants are loose, their growth rate is the claim).
struct ReferenceCurve {
  std::string title, policy;
  std::vector<double> shape;  // unscaled, t = 1..T
};

/// Everything the plots need.
struct BanditReport {
  std::int64_t horizon = 0;
  std::string title;
  std::vector<PolicyCurves> curves;
  std::vector<bandits::PolicySummary> summary;
  std::vector<ReferenceCurve> references;
};

/// Mean curves, the summary and the references (T^{2/3} for eps-maxinfo, √(t β_t γ_t) for gp-ucb,
/// γ_t from the greedy bound on replicate 0's arms) of a finished run.
BanditReport make_report(const bandits::BanditSettings& settings,
                         const bandits::BanditResults& results);

/// steps.csv: policy, replicate, t, arm, observation, regret, cumulative_regret, simple_regret,
/// explored, epsilon, tau, lambda (empty where a policy has no such parameter).
void write_steps_csv(const core::RunFolder& folder, const bandits::BanditResults& results);
/// summary.csv, curves.csv and references.csv of a report.
void write_report_csvs(const core::RunFolder& folder, const BanditReport& report);
/// regret, regret_loglog, simple_regret and exploration plots (PNG + SVG, scripts kept).
void render_bandit_plots(const core::RunFolder& folder, const BanditReport& report);
/// Rebuilds a report from a run folder's steps.csv, summary.csv and references.csv.
BanditReport read_report(const std::filesystem::path& folder);
/// The summary as an aligned table.
void print_summary_table(std::ostream& out, const std::vector<bandits::PolicySummary>& summary);
/// The summary as compare's ExperimentOutput (curves of R_t, scores R_T).
ExperimentOutput to_experiment_output(const BanditReport& report);

}  // namespace maxinfo::experiments
