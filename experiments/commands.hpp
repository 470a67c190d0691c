// The `maxinfo` subcommands: each registers itself on the app and, when chosen, sets the runner.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace maxinfo::experiments {

/// What main runs once parsing succeeded; returns the process exit code.
using CommandRunner = std::function<int()>;

/// `maxinfo gp`: GP regression with fitted hyperparameters on a CSV or built-in data.
void add_gp_command(CLI::App& app, CommandRunner& runner);
/// `maxinfo list`: what the registries hold (kernels, schedules).
void add_list_command(CLI::App& app, CommandRunner& runner);

}  // namespace maxinfo::experiments
