// smbc: the command line. Thin: parse, wire, report. Exit codes: 0 done, 2 bad input
// (arguments or files), 1 runtime failure, 128 + the signal for an interrupted run. Errors print one line: "smbc: error: ...".
#include <CLI/CLI.hpp>
#include <cstdlib>
#include <iostream>

#include "calibrate_command.hpp"
#include "interrupt.hpp"
#include "run_command.hpp"
#include "sim_command.hpp"
#include "synth_command.hpp"
#include "smbc/core/input_error.hpp"

int main(int argc, char** argv) {
  // FFmpeg reports each damaged packet of a video on stderr ("[h264 @ 0x...] error while decoding
  // MB"); the run says in its own words what it read. AV_LOG_QUIET, unless the user asks for more.
  ::setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", 0);
  CLI::App app{"smbc: sliding-mode behaviour control for differential-drive robots"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("smbc ") + SMBC_VERSION);
  app.footer(
      "Exit codes: 0 the command completed (whatever a run's outcome); 1 a runtime failure; 2 bad input\n"
      "(arguments or files): one line 'smbc: error: FILE: key 'KEY': PROBLEM' or 'smbc: error: --ARG: PROBLEM';\n"
      "130 / 143: run, sim, compare or synth stopped by SIGINT / SIGTERM (outputs written whole, marked\n"
      "interrupted).");
  smbc::apps::add_sim_command(app);
  smbc::apps::add_synth_commands(app);
  smbc::apps::add_calibrate_command(app);
  smbc::apps::add_run_command(app);
  // No word, or an unknown one, where the subcommand goes: name it, list them, point to --help.
  if (argc < 2 || argv[1][0] != '-') {
    std::string names;
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
      names += (names.empty() ? "" : ", ") + sub->get_name();
      known |= argc >= 2 && sub->get_name() == argv[1];
    }
    if (!known) {
      std::cerr << "smbc: error: " << (argc < 2 ? std::string("a subcommand is required")
                                                : "unknown subcommand '" + std::string(argv[1]) + "'")
                << "; the subcommands are " << names << " (smbc --help, smbc SUBCOMMAND --help)\n";
      return 2;
    }
  }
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
