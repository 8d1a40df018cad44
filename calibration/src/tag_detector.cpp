#include "smbc/calibration/tag_detector.hpp"

#include <apriltag.h>
#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "smbc/calibration/tag_family.hpp"
#include "smbc/core/input_error.hpp"

namespace smbc::calibration {

struct TagDetector::Impl {
  TagDetectorParams params;
  AprilTagFamilyPtr family{nullptr, nullptr};
  apriltag_detector_t* detector = nullptr;
};

TagDetector::TagDetector(const TagDetectorParams& p) : impl_(std::make_unique<Impl>()) {
  impl_->params = p;
  try {
    impl_->family = open_apriltag_family(p.family);
  } catch (const std::invalid_argument& e) {
    throw core::InputError::quantity("detector.family", e.what());
  }
  if (!(p.quad_decimate >= 1.0)) throw core::InputError::quantity("detector.quad_decimate", "must be at least 1");
  if (p.threads < 1) throw core::InputError::quantity("detector.threads", "must be at least 1");
  if (p.max_hamming < 0 || p.max_hamming > 2)
    throw core::InputError::quantity("detector.max_hamming", "must be 0, 1 or 2");
  impl_->detector = apriltag_detector_create();
  apriltag_detector_add_family_bits(impl_->detector, impl_->family.get(), p.max_hamming);
  impl_->detector->quad_decimate = static_cast<float>(p.quad_decimate);
  impl_->detector->quad_sigma = static_cast<float>(p.quad_sigma);
  impl_->detector->nthreads = p.threads;
  impl_->detector->refine_edges = p.refine_edges;
  impl_->detector->decode_sharpening = p.decode_sharpening;
}

TagDetector::~TagDetector() {
  if (impl_->detector) apriltag_detector_destroy(impl_->detector);
}

std::vector<TagDetection> TagDetector::detect(const cv::Mat& image) const {
  cv::Mat gray;
  if (image.channels() == 3) {
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  } else if (image.type() == CV_8UC1) {
    gray = image.isContinuous() ? image : image.clone();
  } else {
    throw std::invalid_argument("tag detection needs an 8-bit grey or BGR image");
  }
  image_u8_t im{gray.cols, gray.rows, static_cast<int32_t>(gray.step[0]), gray.data};
  zarray_t* dets = apriltag_detector_detect(impl_->detector, &im);
  std::vector<TagDetection> out;
  for (int i = 0; i < zarray_size(dets); ++i) {
    apriltag_detection_t* d = nullptr;
    zarray_get(dets, i, &d);
    if (d->decision_margin < impl_->params.min_decision_margin) continue;
    TagDetection t;
    t.id = d->id;
    t.hamming = d->hamming;
    t.decision_margin = d->decision_margin;
    for (int k = 0; k < 4; ++k) t.corners[k] = {d->p[k][0] - 0.5, d->p[k][1] - 0.5};
    t.centre = {d->c[0] - 0.5, d->c[1] - 0.5};
    out.push_back(t);
  }
  apriltag_detections_destroy(dets);
  std::sort(out.begin(), out.end(), [](const TagDetection& a, const TagDetection& b) { return a.id < b.id; });
  return out;
}

}  // namespace smbc::calibration
