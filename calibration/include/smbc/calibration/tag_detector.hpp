// The project's one AprilTag detector (libapriltag), for tag-grid boards, floor tags and vision
// alike, corners in the project's pixel convention.
// libapriltag puts (0, 0) at the top-left corner of the top-left pixel; OpenCV and this project
// at its centre, so every corner is moved by -0.5 px here, once. Corner order is libapriltag's:
// counter-clockwise around the tag as seen in the image... starting at the tag's bottom-left
// (lb, rb, rt, lt in the tag's own up direction).
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace smbc::calibration {

struct TagDetectorParams {
  std::string family = "tag36h11";
  double quad_decimate = 2.0;  // libapriltag's decimation of the image for quad finding
  double quad_sigma = 0.0;     // px, Gaussian blur before quad finding
  int threads = 1;
  bool refine_edges = true;
  double decode_sharpening = 0.25;
  int max_hamming = 1;             // bits corrected (at most 2 for the detector's tables)
  double min_decision_margin = 0;  // detections below are dropped
};

struct TagDetection {
  int id = 0;
  int hamming = 0;
  double decision_margin = 0.0;
  std::array<Eigen::Vector2d, 4> corners;  // px, OpenCV convention, libapriltag order
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
};

class TagDetector {
 public:
  explicit TagDetector(const TagDetectorParams& params = {});  // throws core::InputError
  ~TagDetector();
  TagDetector(const TagDetector&) = delete;
  TagDetector& operator=(const TagDetector&) = delete;

  // gray: CV_8UC1 (a BGR image is converted). Sorted by id.
  std::vector<TagDetection> detect(const cv::Mat& image) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace smbc::calibration
