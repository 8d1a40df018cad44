// The small straight-down camera of the vision tests: 960x540 over a 2 x 2 m arena from 2.2 m.
#pragma once

#include "smbc/calibration/camera_model.hpp"

namespace smbc::test {

inline calibration::CameraModel overhead_camera() {
  calibration::OverheadRig rig;
  rig.height = 2.2;
  rig.hfov = 1.3;
  rig.width = 960;
  rig.height_px = 540;
  rig.target = {1.0, 1.0};
  return calibration::CameraModel::from_rig(rig);
}

}  // namespace smbc::test
