#include "smbc/core/format.hpp"

#include <charconv>
#include <sstream>

namespace smbc::core {

std::string format_number(double v, int digits) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

std::string format_exact(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string quoted_value(const std::string& raw, std::size_t max_chars) {
  std::string out;
  for (std::size_t i = 0; i < raw.size() && i < max_chars; ++i) {
    const auto c = static_cast<unsigned char>(raw[i]);
    out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  return raw.size() > max_chars ? out + "..." : out;
}

}  // namespace smbc::core
