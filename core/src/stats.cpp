#include "smbc/core/stats.hpp"

#include <algorithm>
#include <cmath>

namespace smbc::core {

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return std::nan("");
  const double rank = std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size()));
  const auto k = static_cast<std::size_t>(std::max(rank, 1.0)) - 1;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

}  // namespace smbc::core
