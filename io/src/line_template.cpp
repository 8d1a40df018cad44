#include "smbc/io/line_template.hpp"

#include <fmt/format.h>

#include <cmath>

#include "smbc/core/format.hpp"
#include "smbc/core/input_error.hpp"
#include "smbc/core/yaml_reader.hpp"

namespace smbc::io {

namespace {

std::string unescape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\\' && i + 1 < text.size()) {
      const char next = text[i + 1];
      const char replacement = next == 'n'    ? '\n'
                               : next == 'r'  ? '\r'
                               : next == 't'  ? '\t'
                               : next == '\\' ? '\\'
                                              : '\0';
      if (replacement != '\0') {
        out += replacement;
        ++i;
        continue;
      }
    }
    out += text[i];
  }
  return out;
}

// The format as a one-line message shows it: control characters as their escapes.
std::string shown(std::string_view text) {
  std::string out;
  for (char c : text) out += c == '\n' ? "\\n" : c == '\r' ? "\\r" : c == '\t' ? "\\t" : std::string(1, c);
  return out;
}

long long scaled(double metres_per_second, double scale) {
  const double x = metres_per_second * scale;
  if (!std::isfinite(x)) return 0;
  constexpr double kLimit = 9.0e18;  // inside long long, where llround is defined
  return std::llround(std::fmax(-kLimit, std::fmin(kLimit, x)));
}

template <class Wheel>
std::string format_line(const std::string& format, Wheel left, Wheel right, const RobotCommand& c) {
  return fmt::format(fmt::runtime(format), fmt::arg("v_L", left), fmt::arg("v_R", right), fmt::arg("v", c.v),
                     fmt::arg("omega", c.omega), fmt::arg("robot", c.robot), fmt::arg("id", c.tag_id),
                     fmt::arg("t", c.t), fmt::arg("status", c.status));
}

}  // namespace

std::optional<LineTemplate::Units> parse_units(const std::string& name) { return kLineUnitsNames.parse(name); }

std::string render(const LineTemplate& line, const RobotCommand& c) {
  const std::string format = unescape(line.format);
  switch (line.units) {
    case LineTemplate::Units::RadiansPerSecond:
      return format_line(format, c.wheel_L, c.wheel_R, c);
    case LineTemplate::Units::Scaled:
      return format_line(format, scaled(c.v_L, line.scale), scaled(c.v_R, line.scale), c);
    case LineTemplate::Units::MetresPerSecond:
      break;
  }
  return format_line(format, c.v_L, c.v_R, c);
}

void validate(const LineTemplate& line) {
  if (line.format.empty()) throw core::InputError::quantity("template", "must not be empty");
  if (!(std::isfinite(line.scale) && line.scale > 0.0))
    throw core::InputError::quantity("scale", "must be a positive number, got " + core::format_number(line.scale));
  RobotCommand zero;
  zero.robot = "robot";
  zero.status = "stopped";
  try {
    render(line, zero);
  } catch (const fmt::format_error& e) {
    throw core::InputError::quantity("template", "'" + shown(line.format) + "': " + e.what());
  }
}

LineTemplate read_line_template(const YAML::Node& node, const std::string& key, const std::string& file) {
  core::MapReader r(node, key, file);
  LineTemplate line;
  line.format = r.string("template");
  line.units = r.choice("units", kLineUnitsNames, line.units);
  line.scale = r.number("scale", line.scale);
  r.done();
  try {
    validate(line);
  } catch (const core::InputError& e) {
    throw e.located(file, key + "." + e.key());
  }
  return line;
}

}  // namespace smbc::io
