// Order statistics for reports (latencies, errors): the nearest-rank percentile, as summaries
// quote them.
#pragma once

#include <vector>

namespace smbc::core {

// The smallest value with at least q of the values at or below it (q in (0, 1]); NaN when empty.
double percentile(std::vector<double> values, double q);

}  // namespace smbc::core
