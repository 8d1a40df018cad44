#pragma once

#include <CLI/CLI.hpp>

namespace smbc::apps {

// Registers `smbc sim` (one scenario) and `smbc compare` (scenarios x the three controllers).
void add_sim_command(CLI::App& app);

}  // namespace smbc::apps
