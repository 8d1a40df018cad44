// Command-line arguments shared by several subcommands: CLI11 validators for what CLI11 does not
// check by itself, and the options that more than one subcommand has.
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdlib>
#include <string>

#include "smbc/control/controller.hpp"
#include "smbc/core/format.hpp"
#include "smbc/core/input_error.hpp"
#include "smbc/sim/scenario.hpp"

namespace smbc::apps {

namespace detail {

// The whole of s as a finite number.
inline bool parse_finite(const std::string& s, double& v) {
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size() && std::isfinite(v);
}

}  // namespace detail

// A finite number: CLI11 reads "nan" and "inf" as numbers, which no option of ours takes.
inline CLI::Validator finite_number() {
  return CLI::Validator(
      [](std::string& s) {
        double v = 0.0;
        return detail::parse_finite(s, v) ? std::string() : "must be a finite number, got '" + s + "'";
      },
      "FINITE");
}

// A finite number in [lo, hi], or (lo, hi] with lo_open. CLI::Range closes both ends and lets NaN
// through (every comparison with NaN is false); rates and sizes need an open 0.
inline CLI::Validator number_in(double lo, double hi, bool lo_open = false) {
  const std::string interval = (lo_open ? "(" : "[") + core::format_number(lo) + ", " + core::format_number(hi) + "]";
  return CLI::Validator(
      [=](std::string& s) {
        double v = 0.0;
        const bool ok = detail::parse_finite(s, v) && (lo_open ? v > lo : v >= lo) && v <= hi;
        return ok ? std::string() : "must be in " + interval + ", got '" + s + "'";
      },
      "NUMBER in " + interval);
}

// A finite number > 0.
inline CLI::Validator positive_number() {
  return CLI::Validator(
      [](std::string& s) {
        double v = 0.0;
        return detail::parse_finite(s, v) && v > 0.0 ? std::string() : "must be a positive number, got '" + s + "'";
      },
      "POSITIVE");
}

// A finite number >= lo.
inline CLI::Validator number_at_least(double lo) {
  const std::string bound = core::format_number(lo);
  return CLI::Validator(
      [=](std::string& s) {
        double v = 0.0;
        return detail::parse_finite(s, v) && v >= lo ? std::string()
                                                     : "must be at least " + bound + ", got '" + s + "'";
      },
      "NUMBER >= " + bound);
}

// An option checked by a parser of ours, parse(text, problem), that leaves `problem` empty when
// the text is good (--size, --ids): the option is refused with the parser's own words.
template <class Parse>
CLI::Validator parsed_by(Parse parse, const std::string& name) {
  return CLI::Validator(
      [parse](std::string& s) {
        std::string problem;
        parse(s, problem);
        return problem;
      },
      name);
}

// Scenario files (a std::string or a std::vector of them): each must exist before anything runs
// (load_scenario says what is wrong inside one).
template <class Files>
CLI::Option* add_scenario_argument(CLI::App* app, const std::string& name, Files& files, const std::string& help) {
  return app->add_option(name, files, help)->required()->check(CLI::ExistingFile);
}

// --controller NAME: exactly the names of the controller kinds; empty keeps the scenario's.
inline CLI::Option* add_controller_option(CLI::App* app, std::string& name) {
  return app->add_option("--controller", name, "Controller (default: the scenario's)")
      ->check(CLI::IsMember(control::kControllerKindNames.all()));
}

// Applies --controller to the scenario; empty keeps the scenario's.
inline void apply_controller_arg(sim::Scenario& sc, const std::string& name) {
  if (name.empty()) return;
  const auto kind = control::parse_controller_kind(name);
  // add_controller_option lets only these names through; this guards a caller that did not use it.
  if (!kind)
    core::fail_argument("--controller", "must be " + control::kControllerKindNames.choices() + ", got '" + name + "'");
  sc.controller.kind = *kind;
}

}  // namespace smbc::apps
