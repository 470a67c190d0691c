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
/// Prints `maxinfo list envs` or `maxinfo list agents` (the deep registries), as text or as
/// markdown tables; returns the exit code.
using DeepTopicLister = std::function<int(const std::string& what, bool markdown)>;
/// `maxinfo list`: what the registries hold (kernels, schedules, policies, problems, each
/// command's config keys, and through list_deep envs, agents and the deep module's keys);
/// has_deep: this binary links the deep module.
void add_list_command(CLI::App& app, CommandRunner& runner, DeepTopicLister list_deep,
                      bool has_deep);
/// `maxinfo bandit`: replicated bandit experiments with regret CSVs, a summary and plots.
void add_bandit_command(CLI::App& app, CommandRunner& runner,
                        const std::vector<std::string>& command_line);
/// The bandit experiment as `maxinfo compare` runs it.
Experiment bandit_experiment();
/// `maxinfo compare`: variants of a base config run into one folder, plotted and ranked.
void add_compare_command(CLI::App& app, CommandRunner& runner, const ExperimentRegistry& registry,
                         const std::vector<std::string>& command_line);
/// `maxinfo sweep plan|run|cell|submit|status|resubmit|collect`: grids of cells, here or on Slurm.
void add_sweep_command(CLI::App& app, CommandRunner& runner, const ExperimentRegistry& registry,
                       const std::vector<std::string>& command_line);
/// `maxinfo tabular check|run|sweep`: Theorem 3.1 checks, exploration runs, the DeepSea sweep.
void add_tabular_command(CLI::App& app, CommandRunner& runner,
                         const std::vector<std::string>& command_line);
/// The tabular exploration run as `maxinfo compare` runs it.
Experiment tabular_experiment();
/// The `deep` subcommand's and the deep experiment's one-line descriptions (both binaries).
inline constexpr const char* kDeepCommandDescription =
    "Deep RL on MuJoCo and classic control: sac, maxinfosac, eps-maxinfosac, ...";
inline constexpr const char* kDeepExperimentDescription =
    "deep RL training (maxinfo deep train): evaluation return per agent";
/// `maxinfo deep train|eval`: SAC-family agents with evaluation, checkpoints and resume.
void add_deep_command(CLI::App& app, CommandRunner& runner,
                      const std::vector<std::string>& command_line);
/// The deep training run as `maxinfo compare` runs it.
Experiment deep_experiment();
/// `maxinfo list envs|agents` from the deep registries.
int list_deep_topic(const std::string& what);

/// `maxinfo deep compare-model`: a task on its built-in MJCF against another MJCF, side by side.
void add_compare_model_subcommand(CLI::App& deep_cmd, CommandRunner& runner);
/// `maxinfo list envs|agents --markdown`: the tables of docs/deep.md (experiments/deep_list.cpp).
int list_deep_markdown(const std::string& what);

// The `maxinfo` binary is built without libtorch, which costs about 0.8 s and 166 MB to load:
// whatever needs the deep module re-runs the same command line in maxinfo-deep (the full CLI,
// installed beside it) by exec, so the process, its pid and its exit code stay the same.

/// Replaces this process by maxinfo-deep (the directory of /proc/self/exe) with command_line;
/// throws core::Error if it is missing or cannot be started.
[[noreturn]] void run_in_deep_binary(const std::vector<std::string>& command_line);
/// `maxinfo deep ...` in the binary without libtorch: hands the command line to maxinfo-deep.
void add_deep_handoff_command(CLI::App& app, CommandRunner& runner,
                              const std::vector<std::string>& command_line);
/// The deep experiment's entry for compare in the binary without libtorch: its handoff execs.
Experiment deep_handoff_experiment(const std::vector<std::string>& command_line);
/// `maxinfo plot DIR`: redraws a run folder's plots from its CSVs.
void add_plot_command(CLI::App& app, CommandRunner& runner);

}  // namespace maxinfo::experiments
