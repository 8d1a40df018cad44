// The one number formatter of messages and text files.
#pragma once

#include <string>

namespace smbc::core {

// Shortest-looking decimal with `digits` significant digits, as std::ostream prints it
// (0.1 -> "0.1", 1e-320 -> "9.99989e-321", inf -> "inf").
std::string format_number(double v, int digits = 6);

// The shortest decimal that reads back as exactly v (std::to_chars): 0.1 -> "0.1", not
// "0.10000000000000001". For files that are read again.
std::string format_exact(double v);

// A value from a file as a message may quote it: at most max_chars characters, bytes that are not
// printable ASCII as '?', "..." when cut, so that a binary file's bytes never reach a terminal.
std::string quoted_value(const std::string& raw, std::size_t max_chars = 40);

}  // namespace smbc::core
