// Which views of a live board to keep for intrinsic calibration (as ROS camera_calibration: the
// library, not the tool, decides which views are good). Frame by frame:
//   1. A frame without the board forgets the previous sighting: stillness needs the board in two
//      consecutive frames.
//   2. The board is still when its points moved less than still_px on average since the previous
//      frame (same points, index by index): a moving board smears its corners (motion blur, rolling
//      shutter), which biases the calibration.
//   3. It is new when its points moved more than min_move_fraction of the image width on average
//      since the last kept view (or nothing was kept yet): a second copy of the same pose adds no
//      information, only weight on one part of the image.
//   4. A view both still and new is kept and becomes the reference of step 3. Selection is done
//      after `views` kept views or `max_frames` frames.
// A view whose point count differs from the one it is compared with counts as "moved a lot": not
// still in step 2, new in step 3.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "smbc/calibration/intrinsics.hpp"

namespace smbc::calibration {

struct ViewSelectionParams {
  double still_px = 1.0;            // px: mean point motion since the previous frame below which the board is still
  double min_move_fraction = 0.05;  // of the image width: mean point motion since the last kept view above which
                                    // the view is new (a fraction, so the rule holds at any resolution)
  int views = 20;                   // views to keep; then the selection is done (0 or less: done at once)
  int max_frames = 30 * 600;        // frames to look at, at most (10 min at 30 fps); then it is done
};

// Throws core::InputError naming the field ("still_px: must be positive, got 0"); the counts may be
// anything.
void validate(const ViewSelectionParams& params);

// Mean distance (px) between the points of a and b, index by index; +infinity when they do not
// correspond (different counts, or none).
double mean_point_shift(const std::vector<cv::Point2f>& a, const std::vector<cv::Point2f>& b);

class ViewSelector {
 public:
  explicit ViewSelector(const ViewSelectionParams& params = {});  // validates params

  // One frame in which the board was detected, of `image_width` px: true when the view is to be kept
  // (steps 2-4).
  bool offer(const BoardView& view, int image_width);
  // One frame without the board (step 1).
  void missed();

  bool done() const { return kept_ >= params_.views || frames_ >= params_.max_frames; }
  int kept() const { return kept_; }      // views kept so far
  int frames() const { return frames_; }  // frames offered so far, with or without the board
  const ViewSelectionParams& params() const { return params_; }

 private:
  ViewSelectionParams params_;
  std::vector<cv::Point2f> previous_, last_kept_;  // px: the previous frame's points, the last kept view's
  int kept_ = 0, frames_ = 0;
};

}  // namespace smbc::calibration
