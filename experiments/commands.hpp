// The `maxinfo` subcommands: each registers itself on the app and, when chosen, sets the runner.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace maxinfo::experiments {

/// What main runs once parsing succeeded; returns the process exit code.
using CommandRunner = std::function<int()>;

/// `maxinfo gp`: GP regression with fitted hyperparameters on a CSV or built-in data;
/// command_line (the process's arguments) goes into the run's meta.json.
void add_gp_command(CLI::App& app, CommandRunner& runner,
                    const std::vector<std::string>& command_line);
/// `maxinfo list`: what the registries hold (kernels, schedules).
void add_list_command(CLI::App& app, CommandRunner& runner);

}  // namespace maxinfo::experiments
