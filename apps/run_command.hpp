#pragma once

#include <CLI/CLI.hpp>

namespace smbc::apps {

// Registers `smbc run`: recorded video or a live camera through the vision pipeline to wheel
// commands on sinks (run_command.cpp says how, step by step).
void add_run_command(CLI::App& app);

}  // namespace smbc::apps
