#pragma once

#include <CLI/CLI.hpp>

namespace smbc::apps {

// Registers `smbc bench barn`: the BARN benchmark's worlds, run in parallel, scored as the challenge
// scores them.
void add_bench_command(CLI::App& app);

}  // namespace smbc::apps
