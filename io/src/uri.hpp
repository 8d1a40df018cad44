// Internal: the one URI splitter, shared by parse_sink and open_receiver.
#pragma once

#include <string>

#include "smbc/io/sinks.hpp"

namespace smbc::io::detail {

// parse_sink's grammar; `listening` (a receiver binding its own address) also allows port 0, any
// free port. Errors are core::InputError::argument(argument, "'URI': PROBLEM").
SinkSpec parse_uri(const std::string& uri, const std::string& argument, bool listening);

}  // namespace smbc::io::detail
