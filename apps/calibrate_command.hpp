#pragma once

#include <CLI/CLI.hpp>

namespace smbc::apps {

// Registers `smbc calibrate intrinsics | floor | check`.
void add_calibrate_command(CLI::App& app);

}  // namespace smbc::apps
