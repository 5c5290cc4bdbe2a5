// tlmp: the command line (docs/cli.md). Exit status 0 on success, 1 for a
// definite negative answer, 2 for bad usage or bad input with `tlmp: error: …` on stderr.
#include <CLI/CLI.hpp>

#include <iostream>
#include <new>
#include <stdexcept>
#include <string>

#include "automata_commands.hpp"
#include "check_controllers_command.hpp"
#include "common.hpp"
#include "crosscheck_command.hpp"
#include "ltl_commands.hpp"
#include "plan_command.hpp"
#include "simulate_command.hpp"
#include "triangulate_command.hpp"
#include "verify_command.hpp"
#include "tlmp/logic/parse.hpp"

namespace {

int report_error(const std::string& message) {
  std::cerr << "tlmp: error: " << message << '\n';
  return tlmp::cli::kBadInput;
}

/// The first argument when it is neither an option nor a command: CLI11 would only say "A
/// subcommand is required", which does not name the mistyped word.
std::string unknown_command(const CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return {};
  const std::string word = argv[1];
  for (const CLI::App* command : app.get_subcommands({})) {
    if (command->check_name(word)) return {};
  }
  return word;
}

std::string command_names(const CLI::App& app) {
  std::string names;
  for (const CLI::App* command : app.get_subcommands({})) {
    names += (names.empty() ? "" : ", ") + command->get_name();
  }
  return names;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tlmp: temporal-logic motion planning (Fainekos, Kress-Gazit, Pappas 2005)", "tlmp"};
  app.set_version_flag("--version", "tlmp " TLMP_VERSION);
  app.require_subcommand(1);
  int status = tlmp::cli::kSuccess;
  tlmp::cli::register_ltl_commands(app, status);
  tlmp::cli::register_automata_commands(app, status);
  tlmp::cli::register_triangulate_command(app, status);
  tlmp::cli::register_plan_command(app, status);
  tlmp::cli::register_simulate_command(app, status);
  tlmp::cli::register_verify_command(app, status);
  tlmp::cli::register_check_controllers_command(app, status);
  tlmp::cli::register_crosscheck_command(app, status);
  if (const std::string word = unknown_command(app, argc, argv); !word.empty()) {
    return report_error("unknown command '" + word + "' (commands: " + command_names(app) +
                        "; run with --help for usage)");
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return report_error(std::string(e.what()) + " (run with --help for usage)");
  } catch (const tlmp::cli::UsageError& e) {
    return report_error(e.what());
  } catch (const tlmp::logic::ParseFailure& e) {
    return report_error(e.what());
  } catch (const std::invalid_argument& e) {
    return report_error(e.what());
  } catch (const std::length_error& e) {
    return report_error(e.what());
  } catch (const std::bad_alloc&) {
    return report_error("out of memory");
  } catch (const std::exception& e) {
    // A failure no command anticipated (a library's assertion, a solver): a message and
    // status 2, never an abort.
    return report_error(std::string("internal error: ") + e.what());
  }
  return status;
}
