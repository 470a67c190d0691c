// The `maxinfo` subcommands: each registers itself on the app and, when chosen, sets the runner.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "experiments/experiment.hpp"

namespace maxinfo::experiments {

/// What main runs once parsing succeeded; returns the process exit code.
using CommandRunner = std::function<int()>;

/// `maxinfo gp`: GP regression with fitted hyperparameters on a CSV or built-in data;
/// command_line (the process's arguments) goes into the run's meta.json.
void add_gp_command(CLI::App& app, CommandRunner& runner,
                    const std::vector<std::string>& command_line);
/// `maxinfo list`: what the registries hold (kernels, schedules, policies, problems).
void add_list_command(CLI::App& app, CommandRunner& runner);
/// `maxinfo bandit`: replicated bandit experiments with regret CSVs, a summary and plots.
void add_bandit_command(CLI::App& app, CommandRunner& runner,
                        const std::vector<std::string>& command_line);
/// The bandit experiment as `maxinfo compare` runs it.
Experiment bandit_experiment();
/// `maxinfo compare`: variants of a base config run into one folder, plotted and ranked.
void add_compare_command(CLI::App& app, CommandRunner& runner, const ExperimentRegistry& registry,
                         const std::vector<std::string>& command_line);
/// `maxinfo tabular check|run|sweep`: Theorem 3.1 checks, exploration runs, the DeepSea sweep.
void add_tabular_command(CLI::App& app, CommandRunner& runner,
                         const std::vector<std::string>& command_line);
/// The tabular exploration run as `maxinfo compare` runs it.
Experiment tabular_experiment();
/// `maxinfo deep train|eval`: SAC-family agents with evaluation, checkpoints and resume.
void add_deep_command(CLI::App& app, CommandRunner& runner,
                      const std::vector<std::string>& command_line);
/// The deep training run as `maxinfo compare` runs it.
Experiment deep_experiment();
/// `maxinfo plot DIR`: redraws a run folder's plots from its CSVs.
void add_plot_command(CLI::App& app, CommandRunner& runner);

}  // namespace maxinfo::experiments
