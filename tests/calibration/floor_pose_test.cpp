// The floor pose from tags laid on the floor: rendered by a known camera, detected by
// libapriltag, solved; and the files it reads.
#include "smbc/calibration/floor_pose.hpp"

#include <gtest/gtest.h>

#include "smbc/core/input_error.hpp"

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "smbc/calibration/tag_family.hpp"
#include "smbc/sim/renderer.hpp"
#include "smbc/calibration/tag_detector.hpp"

using namespace smbc;
namespace fs = std::filesystem;

namespace {

calibration::FloorTags field() {
  calibration::FloorTags f;
  int id = 10;
  for (double x : {0.4, 1.5, 2.6})
    for (double y : {0.4, 1.6}) f.tags.push_back({id++, {x, y}, 0.3 * id, 0.12});
  return f;
}

std::vector<calibration::FloorCorrespondence> correspondences(const calibration::FloorTags& f,
                                                              const std::vector<calibration::TagDetection>& dets) {
  std::vector<calibration::FloorCorrespondence> out;
  for (const auto& d : dets)
    for (const auto& t : f.tags)
      if (t.id == d.id) {
        const auto c = calibration::tag_corners(t.centre, t.yaw, t.size, 0.0);
        for (int k = 0; k < 4; ++k) out.push_back({d.corners[k], c[k]});
      }
  return out;
}

double angle_deg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle() * 180.0 / M_PI;
}

}  // namespace

TEST(FloorPose, RenderedFloorTagsGiveTheCameraWithinThreeMillimetres) {
  struct Lens {
    calibration::DistortionModel model;
    std::vector<double> k;
  };
  const Lens barrel{calibration::DistortionModel::PlumbBob, {-0.1, 0.02, 0.0, 0.0, 0.0}};
  const Lens fisheye{calibration::DistortionModel::Fisheye, {0.03, -0.005, 0.0, 0.0}};
  for (const auto& [tilt, lens] : {std::pair{0.0, barrel}, std::pair{15.0, barrel}, std::pair{10.0, fisheye}}) {
    calibration::OverheadRig rig;
    rig.height = 2.2;
    rig.tilt = tilt * M_PI / 180.0;
    rig.yaw = 0.08;
    rig.hfov = 80.0 * M_PI / 180.0;
    rig.target = {1.5, 1.0};
    rig.model = lens.model;
    rig.distortion = lens.k;
    const auto truth = calibration::CameraModel::from_rig(rig);
    sim::World world;
    world.arena = {0, 0, 3, 2, false};
    world.floor_tags = field();
    const sim::Renderer renderer(truth, {});
    const cv::Mat frame = renderer.render(world, 0.0, {}, 0);
    calibration::TagDetectorParams dp;
    dp.quad_decimate = 1.0;
    const auto dets = calibration::TagDetector(dp).detect(frame);
    ASSERT_EQ(dets.size(), world.floor_tags.tags.size()) << "tilt " << tilt;
    const auto fit = calibration::solve_floor_pose(truth.intrinsics(), correspondences(world.floor_tags, dets));
    const calibration::CameraModel solved(truth.intrinsics(), fit.camera_from_world);
    EXPECT_LT(1000.0 * (solved.position() - truth.position()).norm(), 3.0) << "tilt " << tilt;
    EXPECT_LT(angle_deg(solved.camera_from_world().linear(), truth.camera_from_world().linear()), 0.1) << "tilt " << tilt;
    EXPECT_LT(fit.rms_mm, 1.0);
    EXPECT_EQ(fit.points, 4 * world.floor_tags.tags.size());

    // The same view judged against a camera that moved 2 cm: the floor error says so.
    Eigen::Isometry3d moved = truth.camera_from_world();
    moved.translation().x() += 0.02;
    const auto check = calibration::evaluate_floor_pose(calibration::CameraModel(truth.intrinsics(), moved),
                                                        correspondences(world.floor_tags, dets));
    EXPECT_GT(check.rms_mm, 15.0);
  }
}

TEST(FloorPose, TooFewOrCollinearPointsAreErrors) {
  calibration::OverheadRig rig;
  const auto cam = calibration::CameraModel::from_rig(rig);
  std::vector<calibration::FloorCorrespondence> three(3), line;
  EXPECT_THROW(calibration::solve_floor_pose(cam.intrinsics(), three), std::runtime_error);
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d p(0.1 * i, 0.0, 0.0);
    line.push_back({*cam.project(p), p});
  }
  EXPECT_THROW(calibration::solve_floor_pose(cam.intrinsics(), line), std::runtime_error);
}

TEST(FloorPose, FilesAndTheirErrors) {
  const fs::path dir = fs::temp_directory_path() / ("smbc_floor_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  auto write = [&](const char* name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return dir / name;
  };
  const auto good = calibration::load_floor_tags(
      write("floor.yaml", "family: tag36h11\ntags:\n  - {id: 3, x: 0.5, y: 0.25, yaw_deg: 90, size: 0.1}\n"));
  ASSERT_EQ(good.tags.size(), 1u);
  EXPECT_EQ(good.tags[0].id, 3);
  EXPECT_NEAR(good.tags[0].yaw, M_PI / 2, 1e-12);
  auto error_of = [&](const fs::path& f) {
    try {
      calibration::load_floor_tags(f);
    } catch (const smbc::core::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of(write("a.yaml", "tags:\n  - {id: 3, x: 0.5, y: 0.25, size: -1}\n")).find("'tags[0].size'"), std::string::npos);
  EXPECT_NE(error_of(write("b.yaml", "tags:\n  - {id: 3, x: 0.5, y: 0.25, size: 0.1, z: 1}\n")).find("unknown key"), std::string::npos);
  EXPECT_NE(error_of(write("c.yaml", "tags:\n  - {id: 3, x: 0.5, size: 0.1}\n")).find("'tags[0].y'"), std::string::npos);
  EXPECT_NE(error_of(dir / "missing.yaml").find("missing.yaml"), std::string::npos);
  const auto pairs = calibration::load_point_pairs(
      write("p.yaml", "points:\n  - {pixel: [10, 20], floor: [1, 2]}\n  - {pixel: [30, 40], floor: [3, 4, 0.1]}\n"));
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_DOUBLE_EQ(pairs[1].floor.z(), 0.1);
  fs::remove_all(dir);
}
