// Regions of interest: after a robot has been found, its tag is searched at full resolution in a
// small window around where the tracker predicts it, instead of decimating the whole frame.
// Decimation by 2 loses a third of 16 px tags (issue 8's measurements); a window of a few tag
// sizes at decimation 1 finds them at a fraction of a full frame's cost.
//   1. The window: the predicted tag square grown by `margin` on every side on the plane of the
//      tag (it covers the quiet border, the prediction's error and the motion within the frame),
//      projected with the camera model, its bounding box padded by pad_px and clipped to the image.
//   2. Windows that overlap are merged into their bounding box until none do, so that no tag is
//      searched twice and a tag on the seam between two windows is still whole in one.
//   3. Each window is detected alone, enlarged `upsample` times first (bicubic), and its corners
//      moved back into the image's pixels. libapriltag segments a tag's edges from the pixels'
//      gradients; at 12-16 px a side, and turned near 45 degrees, its quads often fail, and an
//      enlarged window gives it several pixels per edge pixel (on the camera loop's frames: 98.3-98.8 %
//      of the fully visible tags found at 1, all at 2; bench/README.md has the cost).
//   4. Sweeps: a search of the whole frame spread over several frames, one band of the image per
//      frame, so that no single frame pays for a whole one (a lost robot's search at decimate 1
//      is 20-90 ms at 720p, several frame periods for the other robots' commands). The bands
//      run across the image's longer side and overlap by the widest a tag and its white border
//      can be anywhere in the image (at 45 degrees, where it projects largest), so that every tag
//      is whole in at least one band.
#pragma once

#include <opencv2/core.hpp>
#include <cstdint>
#include <span>
#include <vector>

#include "smbc/calibration/tag_detector.hpp"
#include "smbc/vision/tag_pose.hpp"

namespace smbc::vision {

struct RoiParams {
  bool enabled = true;        // false: every frame is searched whole
  // frames; the whole frame, with the detector's decimation, is swept (step 4) once in this many
  int full_frame_every = 30;
  // frames; while a robot is lost (or its window is empty), the whole frame at the windows'
  // resolution is swept once in this many: a robot missing from the table must not make any frame
  // as slow as that (90 ms at 720p)
  int lost_search_every = 10;
  double margin = 0.02;       // m, added to each side of the tag square on its plane (step 1)
  int pad_px = 2;             // px, added to each side of the window
  double quad_decimate = 1.0; // libapriltag's decimation inside windows
  int upsample = 2;           // 1..4, windows are enlarged this many times before detection (step 3)
};

// Throws core::InputError naming the field ("roi.margin: ...").
void validate(const RoiParams& params);

// Step 1; an empty rectangle when the tag is not in front of the camera or outside the image.
cv::Rect search_window(const calibration::CameraModel& camera, const control::Pose2& robot, const TagMount& mount,
                       const RoiParams& params);

// Step 2.
std::vector<cv::Rect> merge_windows(std::vector<cv::Rect> windows);

// Step 3: the detections of every window, in the image's pixels (gray: the whole frame, CV_8UC1),
// each window enlarged upsample (>= 1) times first.
std::vector<calibration::TagDetection> detect_in_windows(const calibration::TagDetector& detector, const cv::Mat& gray,
                                                         std::span<const cv::Rect> windows, int upsample = 1);

// Step 4: the overlap of a sweep's bands, px: the widest (across the bands) that any of the tags,
// grown by its white border (a cell, size / 8) and pad_px, projects anywhere in the image.
int sweep_overlap_px(const calibration::CameraModel& camera, std::span<const TagMount> mounts, const RoiParams& params);

// Step 4: the band of a sweep over `every` frames that frame number `frame` searches; empty when
// it searches none. A sweep has min(every, long side / overlap) bands, at least one, each the
// long side's share plus the overlap before it.
cv::Rect sweep_band(cv::Size image, int every, std::uint64_t frame, int overlap_px);

// The detections of `extra` added to `base`, less those that `base` already has (same id, centres
// within 2 px: the same tag found twice), sorted by id.
void merge_detections(std::vector<calibration::TagDetection>& base,
                      const std::vector<calibration::TagDetection>& extra);

}  // namespace smbc::vision
