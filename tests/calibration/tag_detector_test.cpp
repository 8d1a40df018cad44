// libapriltag on frames from the renderer: this checks renderer, camera model and detector
// together (ids, corner order, pixel convention), and the detector on real photographs.
#include "smbc/calibration/tag_detector.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>
#include <regex>

#include "smbc/sim/renderer.hpp"

using namespace smbc;
using Eigen::Vector2d;

namespace {

struct Case {
  const char* name;
  double height, tilt_deg, hfov_deg;
  std::vector<double> distortion;
};

std::vector<sim::RobotState> robots_on(const Vector2d& centre) {
  std::vector<sim::RobotState> rs;
  const double yaws[] = {0.0, 0.7, -2.0, 2.9, 1.6, -0.4};
  for (int i = 0; i < 6; ++i) {
    sim::RobotState r;
    r.pose = {centre.x() + 0.45 * (i % 3 - 1), centre.y() + 0.4 * (i / 3 - 0.5), yaws[i]};
    r.radius = 0.1;
    r.look.tag.id = 3 * i + 1;
    r.look.tag.size = 0.08;
    rs.push_back(r);
  }
  return rs;
}

}  // namespace

class RenderedTags : public ::testing::TestWithParam<Case> {};

TEST_P(RenderedTags, EveryTagFoundWithItsCornersWithinAThirdOfAPixel) {
  const Case c = GetParam();
  SCOPED_TRACE(c.name);
  calibration::OverheadRig rig;
  rig.height = c.height;
  rig.tilt = c.tilt_deg * M_PI / 180.0;
  rig.hfov = c.hfov_deg * M_PI / 180.0;
  rig.width = 1280;
  rig.height_px = 720;
  rig.target = {1.5, 1.0};
  if (!c.distortion.empty()) rig.distortion = c.distortion;
  if (c.distortion.size() == 8) rig.model = calibration::DistortionModel::Rational;
  const auto cam = calibration::CameraModel::from_rig(rig);
  sim::RenderParams rp;
  rp.noise_std = 0.0;
  rp.light_gradient = 0.0;
  rp.vignetting = 0.0;
  const sim::Renderer renderer(cam, rp);
  sim::World world;
  world.arena = {0, 0, 3, 2, false};
  const auto robots = robots_on(rig.target);
  const cv::Mat frame = renderer.render(world, 0.0, robots, 0);

  calibration::TagDetectorParams dp;
  dp.quad_decimate = 1.0;
  const calibration::TagDetector detector(dp);
  const auto dets = detector.detect(frame);
  ASSERT_EQ(dets.size(), robots.size()) << c.name;
  std::vector<double> errors;
  for (const auto& r : robots) {
    const auto it = std::find_if(dets.begin(), dets.end(), [&](const auto& d) { return d.id == r.look.tag.id; });
    ASSERT_NE(it, dets.end()) << "tag " << r.look.tag.id << " not found, " << c.name;
    const auto truth = renderer.tag_corners_px(r);
    for (int k = 0; k < 4; ++k) errors.push_back((it->corners[k] - truth[k]).norm());
  }
  std::sort(errors.begin(), errors.end());
  const double median = errors[errors.size() / 2];
  EXPECT_LT(median, 0.3) << c.name << ": median corner error " << median << " px, max " << errors.back();
  EXPECT_LT(errors.back(), 1.0) << c.name;
}

INSTANTIATE_TEST_SUITE_P(
    Rigs, RenderedTags,
    ::testing::Values(Case{"straight_down", 1.5, 0.0, 70.0, {}}, Case{"tilted_25deg", 1.6, 25.0, 70.0, {}},
                      Case{"barrel_lens", 1.4, 0.0, 90.0, {-0.25, 0.06, 0.0, 0.0, 0.0}},
                      Case{"rational_lens_tilted", 1.5, 15.0, 80.0, {0.1, -0.05, 0.001, -0.001, 0.0, 0.3, -0.02, 0.0}}),
    [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

TEST(TagDetector, UnknownFamilyIsAnError) {
  calibration::TagDetectorParams p;
  p.family = "tag99h99";
  EXPECT_THROW(calibration::TagDetector{p}, std::invalid_argument);
}

// The upstream photographs (../shared/data/apriltag/upstream): every reference tag found, corners
// within 0.25 px (NOTES_anchor.md: libapriltag 3.3.0 reproduces upstream's corners to 0.25 px;
// the reference uses the pixel-corner convention, 0.5 px off ours).
TEST(TagDetector, UpstreamPhotographs) {
  const std::filesystem::path dir = std::filesystem::path(SMBC_SOURCE_DIR) / "../shared/data/apriltag/upstream";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "shared data not found at " << dir << "; skipping";
  calibration::TagDetectorParams p;
  p.quad_decimate = 1.0;
  p.refine_edges = false;
  p.max_hamming = 2;
  const calibration::TagDetector detector(p);
  int checked = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".jpg") continue;
    const cv::Mat img = cv::imread(e.path().string(), cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(img.empty()) << e.path();
    const auto dets = detector.detect(img);
    std::ifstream ref(std::filesystem::path(e.path()).replace_extension(".txt"));
    std::string line;
    const std::regex num(R"(-?\d+\.\d+)");
    while (std::getline(ref, line)) {
      std::vector<double> v;
      for (auto it = std::sregex_iterator(line.begin(), line.end(), num); it != std::sregex_iterator(); ++it)
        v.push_back(std::stod(it->str()));
      ASSERT_EQ(v.size(), 8u) << line;
      // The matching detection: the one whose first corner is nearest.
      double best = 1e9;
      const calibration::TagDetection* match = nullptr;
      for (const auto& d : dets) {
        const double dist = (d.corners[0] + Vector2d(0.5, 0.5) - Vector2d(v[0], v[1])).norm();
        if (dist < best) best = dist, match = &d;
      }
      ASSERT_NE(match, nullptr);
      for (int k = 0; k < 4; ++k)
        EXPECT_LT((match->corners[k] + Vector2d(0.5, 0.5) - Vector2d(v[2 * k], v[2 * k + 1])).norm(), 0.25)
            << e.path().filename() << " corner " << k;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 47);  // every reference detection of the upstream set
}

// The duckietown overhead photograph (../shared/data/apriltag/duckietown/test_image.png): its five
// tags, by id, and nothing else (README of ../shared/data: 60, 82, 318, 328, 387 at decimation 1).
TEST(TagDetector, DuckietownPhotograph) {
  const std::filesystem::path file =
      std::filesystem::path(SMBC_SOURCE_DIR) / "../shared/data/apriltag/duckietown/test_image.png";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "shared data not found at " << file << "; skipping";
  calibration::TagDetectorParams p;
  p.quad_decimate = 1.0;
  const calibration::TagDetector detector(p);
  std::vector<int> ids;
  for (const auto& d : detector.detect(cv::imread(file.string(), cv::IMREAD_COLOR))) ids.push_back(d.id);
  EXPECT_EQ(ids, (std::vector<int>{60, 82, 318, 328, 387}));
}

// The recorded sample (datasets/samples/doors, made by smbc synth): decoded from H.264, every
// tenth frame, the robot's tag is found and its corners agree with groundtruth.csv.
TEST(TagDetector, DoorsSampleVideoAgreesWithGroundTruth) {
  const std::filesystem::path dir = std::filesystem::path(SMBC_SOURCE_DIR) / "datasets/samples/doors";
  cv::VideoCapture video((dir / "doors.mp4").string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(video.isOpened());
  std::ifstream gt(dir / "groundtruth.csv");
  std::string line;
  std::getline(gt, line);
  calibration::TagDetectorParams p;
  p.quad_decimate = 1.0;
  const calibration::TagDetector detector(p);
  std::vector<double> errors;
  int frames = 0, checked = 0;
  cv::Mat frame;
  while (video.read(frame) && std::getline(gt, line)) {
    ++frames;
    if ((frames - 1) % 10 != 0) continue;
    std::vector<double> v;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) v.push_back(std::stod(c));
    ASSERT_EQ(v.size(), 17u);
    const auto dets = detector.detect(frame);
    const auto it =
        std::find_if(dets.begin(), dets.end(), [&](const auto& d) { return d.id == static_cast<int>(v[3]); });
    ASSERT_NE(it, dets.end()) << "frame " << v[0];
    for (int k = 0; k < 4; ++k) errors.push_back((it->corners[k] - Vector2d(v[7 + 2 * k], v[8 + 2 * k])).norm());
    ++checked;
  }
  EXPECT_EQ(frames, 301);
  EXPECT_EQ(checked, 31);
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[errors.size() / 2], 0.3);
}
