// Uses the installed smbc package: one call into each of core, control and calibration, each
// printed on a line that ../run_install_test.cmake checks.
#include <cmath>
#include <cstdio>
#include <exception>
#include <numbers>
#include <string>

#include "smbc/calibration/intrinsics.hpp"  // includes <opencv2/core.hpp>: opencv_core is PUBLIC
#include "smbc/calibration/tag_family.hpp"
#include "smbc/control/controller.hpp"  // Eigen: PUBLIC
#include "smbc/core/angle.hpp"

static_assert(__cplusplus >= 202002L, "smbc's targets must bring C++20 (target_compile_features PUBLIC cxx_std_20)");

int main() {
  try {
    std::printf("wrap_angle: %.6f\n", smbc::core::wrap_angle(1.5 * std::numbers::pi));

    const smbc::control::ControllerParams params;
    const smbc::control::RobotConfig robot;
    smbc::control::Controller controller(params, robot);
    smbc::control::ControlInput in;
    in.dt = 0.05;
    in.goal = smbc::control::Vec2(1.0, 0.0);
    const smbc::control::ControlOutput out = controller.step(in);
    const bool finite = std::isfinite(out.wheels.left) && std::isfinite(out.wheels.right);
    std::printf("controller: %s, wheels %s\n", std::string(to_string(controller.params().kind)).c_str(),
                finite ? "finite" : "not finite");

    // libapriltag, which only reaches this program's link line ($<LINK_ONLY:smbc::apriltag>).
    std::printf("tag36h11 codes: %d\n", smbc::calibration::tag_family_size("tag36h11"));
    // calibration's OpenCV code (calib3d, aruco: LINK_ONLY).
    const smbc::calibration::BoardSpec board = smbc::calibration::parse_board("chessboard:9x6:0.025");
    std::printf("board: %dx%d\n", board.cols, board.rows);
  } catch (const std::exception& e) {
    std::printf("error: %s\n", e.what());
    return 1;
  }
  std::printf("smbc consumer: OK\n");
  return 0;
}
