#pragma once

#include <CLI/CLI.hpp>

namespace smbc::apps {

// Registers `smbc sim` on the app; the callback runs the scenario and writes the outputs.
void add_sim_command(CLI::App& app);

}  // namespace smbc::apps
