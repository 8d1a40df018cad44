// Live view selection for intrinsic calibration (see view_selection.hpp for the steps).
#include "smbc/calibration/view_selection.hpp"

#include <cmath>
#include <limits>

#include "smbc/core/format.hpp"
#include "smbc/core/input_error.hpp"

namespace smbc::calibration {

void validate(const ViewSelectionParams& p) {
  if (!(p.still_px > 0.0) || !std::isfinite(p.still_px))
    throw core::InputError::quantity("still_px", "must be positive, got " + core::format_number(p.still_px));
  if (!(p.min_move_fraction >= 0.0) || !std::isfinite(p.min_move_fraction))
    throw core::InputError::quantity("min_move_fraction",
                                     "must not be negative, got " + core::format_number(p.min_move_fraction));
}

double mean_point_shift(const std::vector<cv::Point2f>& a, const std::vector<cv::Point2f>& b) {
  if (a.size() != b.size() || a.empty()) return std::numeric_limits<double>::infinity();
  double sum = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) sum += cv::norm(a[k] - b[k]);
  return sum / static_cast<double>(a.size());
}

ViewSelector::ViewSelector(const ViewSelectionParams& params) : params_(params) { validate(params_); }

bool ViewSelector::offer(const BoardView& view, int image_width) {
  ++frames_;
  const bool still = mean_point_shift(view.image_points, previous_) < params_.still_px;
  const bool fresh = mean_point_shift(view.image_points, last_kept_) > params_.min_move_fraction * image_width;
  previous_ = view.image_points;
  if (!still || !fresh) return false;
  last_kept_ = view.image_points;
  ++kept_;
  return true;
}

void ViewSelector::missed() {
  ++frames_;
  previous_.clear();
}

}  // namespace smbc::calibration
