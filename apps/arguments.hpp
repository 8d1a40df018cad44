// Command-line arguments shared by several subcommands.
#pragma once

#include <string>

#include "smbc/core/input_error.hpp"
#include "smbc/sim/scenario.hpp"

namespace smbc::apps {

// --controller NAME: replaces the scenario's controller; empty keeps it.
inline void apply_controller_arg(sim::Scenario& sc, const std::string& name) {
  if (name.empty()) return;
  const auto kind = control::parse_controller_kind(name);
  if (!kind) core::fail_argument("--controller", "must be smc, paper-literal or potential-field, got '" + name + "'");
  sc.controller.kind = *kind;
}

}  // namespace smbc::apps
