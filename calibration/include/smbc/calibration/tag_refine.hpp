// Photometric refinement of a detected tag's corners: the tag's known pattern, blurred, fitted to
// the pixels around it.
//   1. Model. Pixel p (its centre, OpenCV convention) sees the pattern at u = M (p - c) + m, an
//      affine map (over a tag of a few tens of pixels, perspective and lens distortion bend it by
//      far less than the fit resolves), in cells, u along the pattern's columns and v down its
//      rows, the pattern's own outer ring included and white beyond. Its grey level is
//      lo + (hi - lo) T(u, v), T the cells (0 black, 1 white) weighted per axis by a smoothstep
//      ramp of width b cells: an edge blurred by a parabolic kernel of standard deviation b/sqrt(20),
//      the pixel's own area and the optics' blur in one parameter. Measured against a sharp box
//      ramp and a Gaussian (erf) edge on 11 px tags, it is the compromise: the box is best on
//      area-sampled frames (0.02 deg) and worst with 0.7 px of defocus (0.23 deg), the Gaussian the
//      reverse (0.13 and 0.09 deg) at twice the cost; the smoothstep gives 0.08 and 0.13 deg.
//   2. Gauss-Newton on the 9 parameters (M, m, lo, hi, b), from the affine map of the detector's
//      four corners, lo and hi the darkest and brightest pixel, b 1.5 px. The pixels fitted are
//      those whose centre lies inside the pattern by at least 0.3 cell: beyond its white ring is
//      the robot, or the page, which the model does not know.
//   3. The corners are the fitted map's images of the black square's corners. The refinement is
//      refused (corners unchanged) when the patch is nearly flat, too few pixels are inside, a
//      step is not finite, or a corner would move more than max_shift cells: a start too far off,
//      an occlusion, another pattern.
// Why: libapriltag fits each edge's line to the boundary of the thresholded image, a staircase. On
// an edge a few degrees off the pixel rows the staircase has one or two steps over the edge, and
// that tilts the line: on 11 px tags, the yaw errs by 0.45 deg RMS at 3-4 degrees off the axes
// and 0.07 deg at 45. Every edge of the pattern, modelled as the pixels integrate it, leaves no
// staircase (measured on rendered frames: at most 0.08 deg at any angle; README, the vision
// pipeline).
#pragma once

#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>

#include "smbc/calibration/tag_family.hpp"

namespace smbc::calibration {

struct TagRefineParams {
  bool enabled = true;
  int max_iterations = 2;   // Gauss-Newton steps at most (fewer once no corner moves 0.01 px)
  double max_shift = 0.5;   // cells: a corner moving farther than this refuses the refinement
};

// Throws core::InputError naming the field as "tags.refine_KEY".
void validate(const TagRefineParams& params);

struct TagRefinement {
  bool refined = false;
  double blur = 0.0;  // px, the fitted blur's standard deviation (step 1; a pixel's area alone: 0.29)
  double rms = 0.0;   // grey levels, the fit's residual
  int pixels = 0;     // in the fit
};

// gray: CV_8UC1. corners: px, OpenCV convention, libapriltag's order (lb, rb, rt, lt), replaced by
// the refined ones when the result says refined.
TagRefinement refine_tag_corners(const cv::Mat& gray, const TagImage& pattern, std::array<Eigen::Vector2d, 4>& corners,
                                 const TagRefineParams& params = {});

}  // namespace smbc::calibration
