// Line templates: the text a serial sink writes to one robot per tick, for firmware that reads its
// own line format ("L{v_L:.3f} R{v_R:.3f}\n", "M {v_L:d} {v_R:d}\r\n"). The format is libfmt's,
// with named fields:
//   {v_L}, {v_R}   the wheel speeds in the template's units: m/s at the rims, rad/s at the shafts,
//                  or scaled: llround(m/s * scale) as an integer (so that {v_L:d} works)
//   {v}, {omega}   the body speeds, m/s and rad/s, whatever the units
//   {robot}, {id}, {t}, {status}   the robot's name, its tag id, the command's time (s), its status
// The escapes \n, \r, \t and \\ written literally (a YAML single-quoted or plain string keeps the
// backslash; a double-quoted one has already turned them into characters) become the characters;
// any other backslash stays as it is.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include <yaml-cpp/yaml.h>

#include "smbc/core/names.hpp"
#include "smbc/io/command.hpp"

namespace smbc::io {

struct LineTemplate {
  enum class Units {
    MetresPerSecond,   // v_L, v_R = RobotCommand::v_L, v_R (rims)
    RadiansPerSecond,  // v_L, v_R = RobotCommand::wheel_L, wheel_R (shafts)
    Scaled,            // v_L, v_R = llround(RobotCommand::v_L * scale), an integer (e.g. mm/s)
  };
  std::string format;  // libfmt format string with the named fields above
  Units units = Units::MetresPerSecond;
  double scale = 1000.0;  // Scaled only: integer units per m/s, > 0 (1000: mm/s)
};

// The names robots.yaml uses for the units.
inline constexpr core::Names<LineTemplate::Units, 3> kLineUnitsNames({{{LineTemplate::Units::MetresPerSecond, "m/s"},
                                                                       {LineTemplate::Units::RadiansPerSecond, "rad/s"},
                                                                       {LineTemplate::Units::Scaled, "scaled"}}});
inline std::string_view to_string(LineTemplate::Units units) { return kLineUnitsNames.name(units); }
// "m/s", "rad/s" or "scaled"; nullopt otherwise.
std::optional<LineTemplate::Units> parse_units(const std::string& name);

// The line for one command. Throws std::runtime_error (fmt::format_error) for a bad format
// (validate() first); a
// non-finite speed renders as 0 in scaled units (an integer cannot say nan), as "nan"/"inf" otherwise.
std::string render(const LineTemplate& line, const RobotCommand& command);

// Renders a zero command; throws core::InputError::quantity("template", PROBLEM) with fmt's own
// message for a bad format (an unknown field, {v_L:d} on a non-scaled speed), for an empty one,
// and quantity("scale", ...) for a scale that is not a positive finite number.
void validate(const LineTemplate& line);

// A robot's `link:` map in robots.yaml, found under `key` in `file`, validated:
//   link: {template: "L{v_L:.3f} R{v_R:.3f}\n", units: m/s, scale: 1000}   # units: m/s | rad/s | scaled
// Throws core::InputError naming the file and the key.
LineTemplate read_line_template(const YAML::Node& node, const std::string& key, const std::string& file);

}  // namespace smbc::io
