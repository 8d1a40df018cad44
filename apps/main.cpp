// smbc: the command line. Thin: parse, wire, report. Exit codes: 0 done, 2 bad input
// (arguments or files), 1 runtime failure, 128 + the signal for an interrupted run. Errors print one line: "smbc: error: ...".
#include <CLI/CLI.hpp>
#include <iostream>

#include "calibrate_command.hpp"
#include "interrupt.hpp"
#include "run_command.hpp"
#include "sim_command.hpp"
#include "synth_command.hpp"
#include "smbc/core/input_error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"smbc: sliding-mode behaviour control for differential-drive robots"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("smbc ") + SMBC_VERSION);
  app.footer(
      "Exit codes: 0 the command completed (whatever a run's outcome); 1 a runtime failure; 2 bad input\n"
      "(arguments or files): one line 'smbc: error: FILE: key 'KEY': PROBLEM' or 'smbc: error: --ARG: PROBLEM';\n"
      "130 / 143: smbc run stopped by SIGINT / SIGTERM (its outputs written whole, marked interrupted).");
  smbc::apps::add_sim_command(app);
  smbc::apps::add_synth_commands(app);
  smbc::apps::add_calibrate_command(app);
  smbc::apps::add_run_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "smbc: error: " << e.what() << "\n";
    return 2;
  } catch (const smbc::apps::Interrupted& e) {
    return 128 + e.signal;  // the command has said what it wrote
  } catch (const smbc::core::InputError& e) {
    std::cerr << "smbc: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "smbc: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
