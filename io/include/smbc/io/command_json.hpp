// The one wire form of a RobotCommand: a JSON object with the keys robot, tag_id, t, v, omega, v_R,
// v_L, wheel_R, wheel_L, status, in that order, on one line. The UDP and MQTT sinks send it, the
// JSON-lines sink writes it, and the receivers read it back, so that the two ends cannot drift apart.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "smbc/io/command.hpp"

namespace smbc::io {

// One line, no trailing newline. Numbers are written as the shortest decimal that reads back
// exactly; a non-finite number becomes null (JSON has no inf or nan).
std::string to_json(const RobotCommand& command);

// nullopt unless `text` is a JSON object holding every key of to_json with its type: robot and
// status strings (robot not empty), tag_id an integer, the others numbers or null (read as NaN).
// Other keys are ignored. Never throws.
std::optional<RobotCommand> command_from_json(std::string_view text);

}  // namespace smbc::io
