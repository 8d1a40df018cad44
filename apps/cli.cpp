// smbc's command line as a function, so that the bad-input catalogue can run it in a forked child
// without starting a process per case. Thin: parse, wire, report. Exit codes: 0 done, 2 bad input
// (arguments or files), 1 runtime failure, 128 + the signal for an interrupted run. Errors print one line: "smbc: error: ...".
#include "cli.hpp"

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>

#include "bench_command.hpp"
#include "calibrate_command.hpp"
#include "interrupt.hpp"
#include "run_command.hpp"
#include "sim_command.hpp"
#include "synth_command.hpp"
#include "smbc/core/input_error.hpp"

namespace smbc::apps {

namespace {

// No word, or one that is no subcommand, where a subcommand goes (smbc WORD, smbc calibrate WORD):
// the word, the subcommands there and a pointer to --help. CLI11 would say only "A subcommand is
// required".
std::optional<std::string> subcommand_problem(CLI::App& app, int argc, char** argv) {
  CLI::App* at = &app;
  std::string path = "smbc";
  for (int i = 1;; ++i) {
    // Option groups are nameless subcommands to CLI11.
    const auto subs = at->get_subcommands([](const CLI::App* a) { return !a->get_name().empty(); });
    if (subs.empty()) return std::nullopt;
    const std::string word = i < argc ? argv[i] : "";
    if (word == "-h" || word == "--help" || (at == &app && word == "--version")) return std::nullopt;
    CLI::App* next = nullptr;
    std::string names;
    for (CLI::App* sub : subs) {
      names += (names.empty() ? "" : ", ") + sub->get_name();
      if (sub->get_name() == word) next = sub;
    }
    if (!next) {
      const std::string what = word.empty()      ? "a subcommand is required"
                               : word[0] == '-' ? "unknown option '" + word + "' where a subcommand goes"
                                                : "unknown subcommand '" + word + "'";
      return what + "; the subcommands of " + path + " are " + names + " (" + path + " --help, " + path +
             " SUBCOMMAND --help)";
    }
    at = next;
    path += " " + word;
  }
}

}  // namespace

int run_cli(int argc, char** argv) {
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
  smbc::apps::add_bench_command(app);
  if (const auto problem = subcommand_problem(app, argc, argv)) {
    std::cerr << "smbc: error: " << *problem << "\n";
    return 2;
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

}  // namespace smbc::apps
