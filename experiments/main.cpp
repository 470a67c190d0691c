// The `maxinfo` command line: subcommands, and the exit codes (2 bad usage, 1 runtime failure).
// Built twice: maxinfo-deep (MAXINFO_WITH_DEEP=1, the whole CLI, linked with libtorch) and
// maxinfo (without libtorch; whatever needs the deep module re-runs in maxinfo-deep).
#include <CLI/CLI.hpp>
#include <iostream>
#include <string>
#include <vector>

#include "experiments/commands.hpp"
#include "experiments/key_tables.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/registry.hpp"
#include "maxinfo/core/run_folder.hpp"
#include "maxinfo/core/signals.hpp"

namespace {

using namespace maxinfo;

// CLI11 answers an unknown first word with "A subcommand is required": say what is wrong, in
// the registries' wording (the closest command suggested). Returns whether the word is known.
bool known_command(const CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return true;
  const std::string word = argv[1];
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    if (sub->check_name(word)) return true;
    names.push_back(sub->get_name());
  }
  std::cerr << "error: " << core::unknown_name_message("command", word, names)
            << "\nRun 'maxinfo --help' for what each does.\n";
  return false;
}

// Parses the command line: -1 when a command is to run, else the exit code (help, version:
// 0; bad usage: 2).
int parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // prints CLI11's message and usage
    return 2;
  } catch (const UsageError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  return -1;
}

// Runs the parsed command, mapping what it throws to the exit codes.
int run_command(const experiments::CommandRunner& runner) {
  try {
    return runner ? runner() : 2;
  } catch (const Interrupted& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 128 + e.signal_number();
  } catch (const UsageError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace maxinfo;
  core::install_signal_handlers();  // a signal removes open temporaries before it ends us
  const std::vector<std::string> command_line(argv, argv + argc);
  CLI::App app{"maxinfo: exploration by information-gain maximisation (MaxInfoRL, ICLR 2025)",
               "maxinfo"};
  app.set_version_flag("--version", "maxinfo " + core::version() + " (" + core::git_commit() + ")");
  app.require_subcommand(1);
  app.footer(
      "Run 'maxinfo COMMAND --help' for a command's options. Docs: docs/ in the repository.");
  experiments::CommandRunner runner;
  experiments::add_gp_command(app, runner, command_line);
  experiments::add_tabular_command(app, runner, command_line);
#if MAXINFO_WITH_DEEP
  experiments::add_list_command(
      app, runner,
      [](const std::string& what, bool markdown) {
        if (what.rfind("keys ", 0) == 0)
          return experiments::print_key_table(what.substr(5), markdown);
        return markdown ? experiments::list_deep_markdown(what)
                        : experiments::list_deep_topic(what);
      },
      true);
  experiments::add_bandit_command(app, runner, command_line);
  experiments::add_deep_command(app, runner, command_line);
  experiments::Experiment deep = experiments::deep_experiment();
#else
  experiments::add_list_command(
      app, runner,
      [&command_line](const std::string&, bool) -> int {
        experiments::run_in_deep_binary(command_line);
      },
      false);
  experiments::add_bandit_command(app, runner, command_line);
  experiments::add_deep_handoff_command(app, runner, command_line);
  experiments::Experiment deep = experiments::deep_handoff_experiment(command_line);
#endif
  experiments::add_plot_command(app, runner);
  const experiments::ExperimentRegistry registry = {
      experiments::bandit_experiment(), experiments::tabular_experiment(), std::move(deep)};
  experiments::add_compare_command(app, runner, registry, command_line);
  experiments::add_sweep_command(app, runner, registry, command_line);
  if (!known_command(app, argc, argv)) return 2;
  if (const int code = parse_command_line(app, argc, argv); code >= 0) return code;
  return run_command(runner);
}
