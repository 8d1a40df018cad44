#include "smbc/calibration/camera_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <random>
#include <stdexcept>

using namespace smbc::calibration;

namespace {

constexpr double kPi = std::numbers::pi;
double deg(double d) { return d * kPi / 180.0; }

std::string invalid_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// A realistic lens: k1 in [-0.3, 0.1], k2 in [0, 0.1] (it usually opposes k1), the others small.
std::vector<double> random_distortion(std::mt19937& rng, DistortionModel model) {
  std::uniform_real_distribution<double> k1(-0.3, 0.1), k2(0.0, 0.1), p(-0.002, 0.002), k3(-0.01, 0.01),
      k456(-0.05, 0.05);
  std::vector<double> d = {k1(rng), k2(rng), p(rng), p(rng), k3(rng)};
  if (model == DistortionModel::Rational) {
    for (int i = 0; i < 3; ++i) d.push_back(k456(rng));
  }
  return d;
}

Intrinsics random_intrinsics(std::mt19937& rng, DistortionModel model) {
  std::uniform_real_distribution<double> f(500.0, 1500.0), c(-20.0, 20.0);
  Intrinsics k;
  k.width = 1280;
  k.height = 720;
  k.fx = f(rng);
  k.fy = k.fx * (1.0 + c(rng) / 1000.0);
  k.cx = 639.5 + c(rng);
  k.cy = 359.5 + c(rng);
  k.model = model;
  k.distortion = random_distortion(rng, model);
  return k;
}

Eigen::Isometry3d random_pose(std::mt19937& rng) {
  std::uniform_real_distribution<double> a(-kPi, kPi), t(-1.0, 1.0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(a(rng), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(a(rng), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(a(rng), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(t(rng), t(rng), t(rng));
  return T;
}

// A tilted, yawed overhead camera with a realistic lens.
CameraModel tilted_camera(DistortionModel model = DistortionModel::PlumbBob) {
  OverheadRig rig;
  rig.height = 2.5;
  rig.tilt = deg(20.0);
  rig.yaw = deg(30.0);
  rig.target = Eigen::Vector2d(0.4, -0.3);
  rig.model = model;
  rig.distortion = model == DistortionModel::Rational ? std::vector<double>{-0.25, 0.06, 0.001, -0.0005, -0.008, 0.02, -0.01, 0.005}
                                                      : std::vector<double>{-0.25, 0.06, 0.001, -0.0005, -0.008};
  return CameraModel::from_rig(rig);
}

}  // namespace

// Step 1 against OpenCV: random intrinsics, distortions, poses and points; both models.
TEST(CameraModelProject, MatchesCvProjectPoints) {
  std::mt19937 rng(42);
  for (DistortionModel model : {DistortionModel::PlumbBob, DistortionModel::Rational}) {
    for (int trial = 0; trial < 20; ++trial) {
      const Intrinsics k = random_intrinsics(rng, model);
      const Eigen::Isometry3d T = random_pose(rng);
      const CameraModel camera(k, T);

      // Points in front of the camera, within about the field of view (|x/z|, |y/z| < 0.7).
      std::uniform_real_distribution<double> xy(-0.7, 0.7), z(0.5, 5.0);
      std::vector<cv::Point3d> world;
      for (int i = 0; i < 50; ++i) {
        const double zc = z(rng);
        const Eigen::Vector3d pc(xy(rng) * zc, xy(rng) * zc, zc);
        const Eigen::Vector3d pw = T.inverse() * pc;
        world.emplace_back(pw.x(), pw.y(), pw.z());
      }

      cv::Mat R(3, 3, CV_64F), rvec, tvec(3, 1, CV_64F);
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) R.at<double>(r, c) = T.linear()(r, c);
        tvec.at<double>(r) = T.translation()(r);
      }
      cv::Rodrigues(R, rvec);
      const cv::Mat K = (cv::Mat_<double>(3, 3) << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
      std::vector<cv::Point2d> expected;
      cv::projectPoints(world, rvec, tvec, K, k.distortion, expected);

      for (std::size_t i = 0; i < world.size(); ++i) {
        const auto p = camera.project(Eigen::Vector3d(world[i].x, world[i].y, world[i].z));
        ASSERT_TRUE(p.has_value());
        EXPECT_NEAR(p->x(), expected[i].x, 1e-6) << "trial " << trial << " point " << i;
        EXPECT_NEAR(p->y(), expected[i].y, 1e-6) << "trial " << trial << " point " << i;
      }
    }
  }
}

TEST(CameraModelProject, PointsBehindTheCameraAreNotProjected) {
  const CameraModel camera = CameraModel::from_rig(OverheadRig{});
  EXPECT_TRUE(camera.project(Eigen::Vector3d(0.0, 0.0, 0.0)).has_value());
  EXPECT_FALSE(camera.project(Eigen::Vector3d(0.0, 0.0, 3.0)).has_value());  // above the camera at 2.5 m
  EXPECT_FALSE(camera.project(Eigen::Vector3d(1.0, 0.0, 2.5)).has_value());  // in its image plane: Z_c = 0
}

// distort(undistort(p)) == p over the whole image, for random realistic lenses of both models.
TEST(CameraModelDistortion, UndistortInvertsDistortOverTheImage) {
  std::mt19937 rng(7);
  for (DistortionModel model : {DistortionModel::PlumbBob, DistortionModel::Rational}) {
    for (int trial = 0; trial < 20; ++trial) {
      Intrinsics k = random_intrinsics(rng, model);
      // hfov 2 atan(640 / 1200) = 56 deg: the corners at r = 0.61, where k1 = -0.3 moves them by
      // 1200 * 0.3 * 0.73^3 = 140 px, well short of the fold of r (1 + k1 r^2 + ...) at r_d = 0.69.
      k.fx = k.fy = 1200.0;
      const CameraModel camera(k, Eigen::Isometry3d::Identity());
      double worst = 0.0;
      for (int i = 0; i <= 40; ++i) {
        for (int j = 0; j <= 20; ++j) {
          const double u = (k.width - 1) * i / 40.0, v = (k.height - 1) * j / 20.0;
          const Eigen::Vector2d p(u, v);
          const Eigen::Vector2d ideal = camera.undistort(p);
          ASSERT_TRUE(ideal.allFinite()) << u << ", " << v;
          worst = std::max(worst, (camera.distort(ideal) - p).norm());
        }
      }
      EXPECT_LT(worst, 1e-6) << "trial " << trial << " k1 = " << k.distortion[0];
    }
  }
}

TEST(CameraModelDistortion, UndistortMovesPixelsWithBarrelDistortionOutward) {
  Intrinsics k;
  k.width = 1280;
  k.height = 720;
  k.fx = k.fy = 1200.0;
  k.cx = 639.5;
  k.cy = 359.5;
  k.distortion = {-0.3, 0.0, 0.0, 0.0, 0.0};
  const CameraModel camera(k, Eigen::Isometry3d::Identity());
  // Barrel (k1 < 0) pulls the image towards the centre; undistorting pushes it back out.
  const Eigen::Vector2d corner(0.0, 0.0);
  const Eigen::Vector2d ideal = camera.undistort(corner);
  EXPECT_LT(ideal.x(), corner.x() - 10.0);
  EXPECT_LT(ideal.y(), corner.y() - 10.0);
  // The principal point does not move; without distortion nothing moves.
  EXPECT_NEAR((camera.undistort(Eigen::Vector2d(639.5, 359.5)) - Eigen::Vector2d(639.5, 359.5)).norm(), 0.0, 1e-12);
  k.distortion.assign(5, 0.0);
  const CameraModel pinhole(k, Eigen::Isometry3d::Identity());
  EXPECT_EQ(pinhole.undistort(corner), corner);
  EXPECT_EQ(pinhole.distort(corner), corner);
}

// Beyond the fold of the radial polynomial a pixel is the image of no ray: k1 = -0.3 alone gives
// r_d = r (1 - 0.3 r^2), at most 0.703 (at r = 1 / sqrt(0.9)); with fx = 800 the image corner is at
// r_d = |(-639.5, -359.5)| / 800 = 0.917.
TEST(CameraModelDistortion, PixelsBeyondTheFoldHaveNoRay) {
  Intrinsics k;
  k.width = 1280;
  k.height = 720;
  k.fx = k.fy = 800.0;
  k.cx = 639.5;
  k.cy = 359.5;
  k.distortion = {-0.3, 0.0, 0.0, 0.0, 0.0};
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  T.translation() = Eigen::Vector3d(0.0, 0.0, 2.5);  // 2.5 m above the origin, looking down
  const CameraModel camera(k, T);
  EXPECT_FALSE(camera.undistort(Eigen::Vector2d(0.0, 0.0)).allFinite());
  EXPECT_FALSE(camera.backproject(Eigen::Vector2d(0.0, 0.0), 0.0).has_value());
  // r_d = 400 / 800 = 0.5 is inside the fold: it has a ray, and it round-trips.
  const Eigen::Vector2d inside(639.5 + 400.0, 359.5);
  ASSERT_TRUE(camera.backproject(inside, 0.0).has_value());
  EXPECT_NEAR((*camera.project(*camera.backproject(inside, 0.0)) - inside).norm(), 0.0, 1e-6);
}

// pixel -> plane z = h -> pixel, at several heights, over a grid of pixels, both models.
TEST(CameraModelBackproject, RoundTripsThroughPlanesAtSeveralHeights) {
  for (DistortionModel model : {DistortionModel::PlumbBob, DistortionModel::Rational}) {
    const CameraModel camera = tilted_camera(model);
    for (double h : {0.0, 0.1, 0.5}) {
      int checked = 0;
      for (int i = 0; i <= 20; ++i) {
        for (int j = 0; j <= 12; ++j) {
          const double u = 1279.0 * i / 20.0, v = 719.0 * j / 12.0;
          const Eigen::Vector2d p(u, v);
          const auto on_plane = camera.backproject(p, h);
          ASSERT_TRUE(on_plane.has_value()) << u << ", " << v << " h " << h;
          EXPECT_NEAR(on_plane->z(), h, 1e-12);
          const auto back = camera.project(*on_plane);
          ASSERT_TRUE(back.has_value());
          EXPECT_NEAR((*back - p).norm(), 0.0, 1e-6) << u << ", " << v << " h " << h;
          ++checked;
        }
      }
      EXPECT_EQ(checked, 21 * 13);
    }
  }
}

TEST(CameraModelBackproject, RaysThatMissThePlaneGiveNothing) {
  const CameraModel down = CameraModel::from_rig(OverheadRig{});  // 2.5 m up, looking straight down
  EXPECT_FALSE(down.backproject(Eigen::Vector2d(639.5, 359.5), 3.0).has_value());  // plane above the camera
  EXPECT_FALSE(down.backproject(Eigen::Vector2d(639.5, 359.5), 2.5).has_value());  // plane through the camera
  EXPECT_TRUE(down.backproject(Eigen::Vector2d(639.5, 359.5), 2.4).has_value());
  // A camera looking horizontally (optical axis along floor +y): the centre ray is parallel to z = 0.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 1, 0, 0, 0, 0, -1, 0, 1, 0;  // camera x = floor x, y = floor -z, z = floor y
  T.translation() = -T.linear() * Eigen::Vector3d(0.0, 0.0, 1.0);
  const CameraModel level(down.intrinsics(), T);
  EXPECT_FALSE(level.backproject(Eigen::Vector2d(639.5, 359.5), 0.0).has_value());
  EXPECT_TRUE(level.backproject(Eigen::Vector2d(639.5, 700.0), 0.0).has_value());   // below the horizon
  EXPECT_FALSE(level.backproject(Eigen::Vector2d(639.5, 10.0), 0.0).has_value());   // above it: behind
}

// DESIGN.md: a tag 0.1 m up, 1 m off the image centre, seen from 2.5 m, is about 4 cm off when
// intersected with the floor instead of its own plane.
TEST(CameraModelBackproject, TagHeightMattersAsInTheDesign) {
  OverheadRig rig;
  rig.height = 2.5;
  const CameraModel camera = CameraModel::from_rig(rig);
  const Eigen::Vector3d tag(1.0, 0.0, 0.1);
  const auto pixel = camera.project(tag);
  ASSERT_TRUE(pixel.has_value());

  const auto on_floor = camera.backproject(*pixel, 0.0);
  ASSERT_TRUE(on_floor.has_value());
  // Similar triangles: the ray through the tag drops 2.4 m to the tag and 2.5 m to the floor, so it
  // lands at x = 1 * 2.5 / 2.4 = 1.041667: 4.17 cm off (DESIGN.md's 1 * 0.1 / 2.5 = 4 cm, roughly).
  EXPECT_NEAR(on_floor->x() - tag.x(), 1.0 * 0.1 / 2.4, 1e-9);
  EXPECT_NEAR(on_floor->x() - tag.x(), 0.04, 0.002);
  EXPECT_NEAR(on_floor->y(), 0.0, 1e-12);

  const auto on_tag_plane = camera.backproject(*pixel, 0.1);
  ASSERT_TRUE(on_tag_plane.has_value());
  EXPECT_NEAR((*on_tag_plane - tag).norm(), 0.0, 1e-9);
}

// The mirror: a straight-down camera (yaw 0, tilt 0) shows the floor as a map, +x right and +y up;
// in (u, v) coordinates (v down) a counter-clockwise floor turn is clockwise, and flipping v once
// gives back the floor angle.
TEST(CameraModelMirror, StraightDownCameraShowsTheFloorAsAMap) {
  const CameraModel camera = CameraModel::from_rig(OverheadRig{});
  const Eigen::Vector2d centre = *camera.project(Eigen::Vector3d::Zero());
  EXPECT_NEAR(centre.x(), 639.5, 1e-9);  // (1280 - 1) / 2
  EXPECT_NEAR(centre.y(), 359.5, 1e-9);  // (720 - 1) / 2

  const Eigen::Vector2d north = *camera.project(Eigen::Vector3d(0.0, 0.5, 0.0));
  EXPECT_LT(north.y(), centre.y() - 10.0);  // larger y: higher in the image
  EXPECT_NEAR(north.x(), centre.x(), 1e-9);
  const Eigen::Vector2d east = *camera.project(Eigen::Vector3d(0.5, 0.0, 0.0));
  EXPECT_GT(east.x(), centre.x() + 10.0);  // larger x: to the right
  EXPECT_NEAR(east.y(), centre.y(), 1e-9);

  double previous_image_angle = 0.0;
  for (double yaw_deg = 0.0; yaw_deg < 180.0; yaw_deg += 15.0) {
    const double yaw = deg(yaw_deg);
    const Eigen::Vector2d tip = *camera.project(Eigen::Vector3d(0.5 * std::cos(yaw), 0.5 * std::sin(yaw), 0.0));
    const double du = tip.x() - centre.x(), dv = tip.y() - centre.y();
    EXPECT_NEAR(std::atan2(-dv, du), yaw, 1e-12) << yaw_deg;  // v flipped: the floor yaw
    const double image_angle = std::atan2(dv, du);            // in (u, v): clockwise
    EXPECT_NEAR(image_angle, -yaw, 1e-12) << yaw_deg;
    if (yaw_deg > 0.0) {
      EXPECT_LT(image_angle, previous_image_angle);
    }
    previous_image_angle = image_angle;
  }
}

TEST(CameraModelRig, FocalLengthFromTheFieldOfView) {
  OverheadRig rig;
  rig.hfov = 1.2;
  rig.width = 1280;
  rig.height_px = 720;
  const CameraModel camera = CameraModel::from_rig(rig);
  const Intrinsics& k = camera.intrinsics();
  EXPECT_NEAR(k.fx, 640.0 / std::tan(0.6), 1e-9);  // 936.8
  EXPECT_EQ(k.fy, k.fx);
  EXPECT_EQ(k.cx, 639.5);
  EXPECT_EQ(k.cy, 359.5);
  EXPECT_EQ(k.width, 1280);
  EXPECT_EQ(k.height, 720);
  // A floor point at half the field of view to the right lands on the image's right border,
  // u = cx + fx tan(hfov / 2) = 639.5 + 640 = 1279.5 (the outer edge of the last pixel).
  const auto edge = camera.project(Eigen::Vector3d(2.5 * std::tan(0.6), 0.0, 0.0));
  ASSERT_TRUE(edge.has_value());
  EXPECT_NEAR(edge->x(), 1279.5, 1e-9);
}

TEST(CameraModelRig, TiltPutsTheCameraSouthOfItsTarget) {
  OverheadRig rig;
  rig.height = 2.0;
  rig.tilt = deg(30.0);
  rig.target = Eigen::Vector2d(1.0, 2.0);
  const CameraModel camera = CameraModel::from_rig(rig);
  // 2.0 m up, 2.0 tan(30 deg) = 1.1547 m south of the target.
  EXPECT_NEAR((camera.position() - Eigen::Vector3d(1.0, 2.0 - 2.0 * std::tan(deg(30.0)), 2.0)).norm(), 0.0, 1e-12);
  const Eigen::Vector2d at_target = *camera.project(Eigen::Vector3d(1.0, 2.0, 0.0));
  EXPECT_NEAR(at_target.x(), 639.5, 1e-9);
  EXPECT_NEAR(at_target.y(), 359.5, 1e-9);
  const Eigen::Vector2d beyond = *camera.project(Eigen::Vector3d(1.0, 2.5, 0.0));
  EXPECT_LT(beyond.y(), at_target.y() - 10.0);  // looking north: farther north is higher up
  EXPECT_NEAR(beyond.x(), 639.5, 1e-9);
}

TEST(CameraModelRig, YawTurnsTheImageAxes) {
  OverheadRig rig;
  rig.yaw = deg(90.0);  // image x along floor +y, image up along floor -x
  rig.target = Eigen::Vector2d(-0.5, 0.5);
  const CameraModel camera = CameraModel::from_rig(rig);
  EXPECT_NEAR((camera.position() - Eigen::Vector3d(-0.5, 0.5, 2.5)).norm(), 0.0, 1e-12);
  const Eigen::Vector2d centre = *camera.project(Eigen::Vector3d(-0.5, 0.5, 0.0));
  const Eigen::Vector2d plus_y = *camera.project(Eigen::Vector3d(-0.5, 0.8, 0.0));
  const Eigen::Vector2d minus_x = *camera.project(Eigen::Vector3d(-0.8, 0.5, 0.0));
  EXPECT_GT(plus_y.x(), centre.x() + 10.0);
  EXPECT_NEAR(plus_y.y(), centre.y(), 1e-9);
  EXPECT_LT(minus_x.y(), centre.y() - 10.0);
  EXPECT_NEAR(minus_x.x(), centre.x(), 1e-9);
}

TEST(CameraModelRig, PositionIsTheCameraCentre) {
  const CameraModel camera = tilted_camera();
  // The centre is the point every ray starts from: two pixels' rays meet there.
  const Eigen::Vector3d a = *camera.backproject(Eigen::Vector2d(100.0, 100.0), 0.0);
  const Eigen::Vector3d b = *camera.backproject(Eigen::Vector2d(100.0, 100.0), 0.5);
  const Eigen::Vector3d c = camera.position();
  EXPECT_NEAR((b - a).normalized().cross((c - a).normalized()).norm(), 0.0, 1e-9);
  EXPECT_NEAR(c.z(), 2.5, 1e-12);
}

TEST(CameraModelValidation, RigErrorsNameTheKeyInUserUnits) {
  EXPECT_EQ(invalid_of([] {
              OverheadRig rig;
              rig.tilt = deg(95.0);
              CameraModel::from_rig(rig);
            }),
            "camera.tilt_deg: must be in [0, 90), got 95");
  EXPECT_EQ(invalid_of([] {
              OverheadRig rig;
              rig.tilt = deg(90.0);
              CameraModel::from_rig(rig);
            }),
            "camera.tilt_deg: must be in [0, 90), got 90");
  EXPECT_EQ(invalid_of([] {
              OverheadRig rig;
              rig.hfov = deg(180.0);
              CameraModel::from_rig(rig);
            }),
            "camera.hfov_deg: must be in (0, 180), got 180");
  EXPECT_EQ(invalid_of([] {
              OverheadRig rig;
              rig.height = 0.0;
              CameraModel::from_rig(rig);
            }),
            "camera.height: must be positive, got 0");
  EXPECT_EQ(invalid_of([] {
              OverheadRig rig;
              rig.width = 0;
              CameraModel::from_rig(rig);
            }),
            "camera.width: must be positive, got 0");
  EXPECT_EQ(invalid_of([] {
              OverheadRig rig;
              rig.model = DistortionModel::Rational;  // still 5 coefficients
              CameraModel::from_rig(rig);
            }),
            "camera.distortion: the rational model needs 8 coefficients, got 5");
  EXPECT_EQ(invalid_of([] {
              OverheadRig rig;
              rig.target.x() = std::nan("");
              CameraModel::from_rig(rig);
            }),
            "camera.target: must be finite");
  EXPECT_EQ(invalid_of([] { CameraModel::from_rig(OverheadRig{}); }), "");
}

TEST(CameraModelValidation, IntrinsicsErrorsNameTheField) {
  Intrinsics k = CameraModel::from_rig(OverheadRig{}).intrinsics();
  EXPECT_NO_THROW(validate(k));
  Intrinsics zero_f = k;
  zero_f.fx = 0.0;
  EXPECT_EQ(invalid_of([&] { validate(zero_f); }), "camera.fx: must be positive, got 0");
  Intrinsics neg_fy = k;
  neg_fy.fy = -5.0;
  EXPECT_EQ(invalid_of([&] { validate(neg_fy); }), "camera.fy: must be positive, got -5");
  Intrinsics no_height = k;
  no_height.height = 0;
  EXPECT_EQ(invalid_of([&] { validate(no_height); }), "camera.height: must be positive, got 0");
  Intrinsics short_dist = k;
  short_dist.distortion = {0.1, 0.0, 0.0, 0.0};
  EXPECT_EQ(invalid_of([&] { validate(short_dist); }), "camera.distortion: the plumb_bob model needs 5 coefficients, got 4");
  Intrinsics nan_dist = k;
  nan_dist.distortion[2] = std::nan("");
  EXPECT_EQ(invalid_of([&] { validate(nan_dist); }), "camera.distortion: coefficient 2 must be finite, got nan");
  // The constructor validates too.
  EXPECT_EQ(invalid_of([&] { CameraModel(zero_f, Eigen::Isometry3d::Identity()); }), "camera.fx: must be positive, got 0");
}

TEST(CameraModelValidation, ConstructorRejectsAPoseThatIsNotARotation) {
  const Intrinsics k = CameraModel::from_rig(OverheadRig{}).intrinsics();
  Eigen::Isometry3d scaled = Eigen::Isometry3d::Identity();
  scaled.linear() *= 1.01;
  EXPECT_THROW(CameraModel(k, scaled), std::invalid_argument);
  Eigen::Isometry3d mirrored = Eigen::Isometry3d::Identity();
  mirrored.linear() = Eigen::Vector3d(1.0, 1.0, -1.0).asDiagonal();  // orthonormal, det -1
  EXPECT_THROW(CameraModel(k, mirrored), std::invalid_argument);
  Eigen::Isometry3d down = Eigen::Isometry3d::Identity();
  down.linear() = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  EXPECT_NO_THROW(CameraModel(k, down));
}

TEST(CameraModelIdeal, ProjectIsDistortOfProjectIdeal) {
  OverheadRig rig;
  rig.height = 2.0;
  rig.tilt = deg(20.0);
  rig.distortion = {-0.2, 0.05, 0.001, -0.002, 0.0};
  const CameraModel cam = CameraModel::from_rig(rig);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p(u(rng), 0.5 + u(rng), 0.2 * (u(rng) + 1.0));
    const auto ideal = cam.project_ideal(p), real = cam.project(p);
    ASSERT_TRUE(ideal && real);
    EXPECT_LT((cam.distort(*ideal) - *real).norm(), 1e-9);
    EXPECT_LT((cam.undistort(*real) - *ideal).norm(), 1e-6);
  }
}

// The fisheye (equidistant) model against OpenCV's own, and its inverse.
TEST(CameraModelFisheye, ProjectMatchesCvFisheyeAndUndistortInverts) {
  Intrinsics k;
  k.width = 1280;
  k.height = 960;
  k.fx = 420.0;
  k.fy = 421.0;
  k.cx = 641.0;
  k.cy = 478.5;
  k.model = DistortionModel::Fisheye;
  k.distortion = {0.06, -0.02, 0.004, -0.0005};
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.2, Eigen::Vector3d(0.3, 1.0, 0.1).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.1, -0.2, 1.5);
  const CameraModel cam(k, T);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  std::vector<cv::Point3d> pts;
  for (int i = 0; i < 300; ++i) pts.emplace_back(u(rng), u(rng), 0.3 * u(rng));
  const cv::Mat K = (cv::Mat_<double>(3, 3) << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  cv::Mat R(3, 3, CV_64F), rvec, tvec(3, 1, CV_64F);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R.at<double>(r, c) = T.linear()(r, c);
    tvec.at<double>(r) = T.translation()(r);
  }
  cv::Rodrigues(R, rvec);
  std::vector<cv::Point2d> ref;
  cv::fisheye::projectPoints(pts, ref, rvec, tvec, K, k.distortion);
  int checked = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto p = cam.project({pts[i].x, pts[i].y, pts[i].z});
    if (!p) continue;
    EXPECT_NEAR(p->x(), ref[i].x, 1e-6);
    EXPECT_NEAR(p->y(), ref[i].y, 1e-6);
    const Eigen::Vector2d back = cam.distort(cam.undistort(*p));
    EXPECT_LT((back - *p).norm(), 1e-6);
    ++checked;
  }
  EXPECT_GT(checked, 200);
}
