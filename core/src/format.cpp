#include "smbc/core/format.hpp"

#include <sstream>

namespace smbc::core {

std::string format_number(double v, int digits) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

}  // namespace smbc::core
