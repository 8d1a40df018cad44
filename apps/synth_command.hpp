#pragma once

#include <CLI/CLI.hpp>

namespace smbc::apps {

// Registers `smbc synth` (synthetic overhead frames with ground truth) and `smbc tags`
// (printable AprilTags).
void add_synth_commands(CLI::App& app);

}  // namespace smbc::apps
