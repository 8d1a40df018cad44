// Scans shared by the control tests: ray layouts of a range sensor at given ranges.
#pragma once

#include <cmath>
#include <vector>

#include "smbc/control/types.hpp"

namespace smbc::test {

// A 270-degree fan of rays 22.5 degrees apart, from -135 to +135 degrees, at the given ranges
// (0 = no hit): a partial fan, whose end rays face its blind sector.
inline std::vector<control::RangeReading> fan(const std::vector<double>& ranges) {
  std::vector<control::RangeReading> r;
  for (std::size_t i = 0; i < ranges.size(); ++i)
    r.push_back({(-135.0 + 22.5 * static_cast<double>(i)) * M_PI / 180.0, ranges[i], ranges[i] > 0.0});
  return r;
}

}  // namespace smbc::test
