// End-to-end tests of `smbc synth` and `smbc tags`: they run the built executable (SMBC_EXE),
// each in a fresh temporary output folder, and check
//   1. synth's outputs on the doors scenario: the PNG frames (one per 1/fps s, frames 0..N),
//      groundtruth.csv (header, one row per frame per robot, t = frame / fps), camera.yaml (a
//      calibration file the camera model reads back) and scenario.yaml (the scenario, copied);
//   2. the ground truth against the libraries: the corners are the camera's projection of
//      sim::tag_corners for the row's pose, and libapriltag finds the tag there in the frames;
//   3. --format mp4: a video file that OpenCV can read back, frame count and size included;
//   4. bad input: exit code 2, one line "smbc: error: ..." naming the argument or key, and no
//      outputs;
//   5. tags: one PNG per id, big enough to print the asked size at the asked dpi, decodable.
#include <gtest/gtest.h>

#include "child_process.hpp"
#include "test_support.hpp"
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "smbc/calibration/camera_model.hpp"
#include "smbc/calibration/tag_family.hpp"
#include "smbc/sim/renderer.hpp"
#include "smbc/sim/scenario.hpp"
#include "smbc/calibration/tag_detector.hpp"

namespace {

using namespace smbc::test;

namespace fs = std::filesystem;
using Eigen::Vector2d;
using Eigen::Vector3d;

const fs::path kSource = SMBC_SOURCE_DIR;
const fs::path kExe = SMBC_EXE;
const fs::path kScenarios = kSource / "datasets" / "scenarios";
const fs::path kDoors = kScenarios / "doors.yaml";

constexpr const char* kHeader =
    "frame,t,robot,tag_id,x,y,yaw,c0_u,c0_v,c1_u,c1_v,c2_u,c2_v,c3_u,c3_v,t_pose,visible";
enum Col { FRAME, T, ROBOT, TAG_ID, X, Y, YAW, C0U, T_POSE = 15, VISIBLE };  // corner k: C0U + 2k, C0U + 2k + 1
constexpr std::size_t kColumns = 17;

std::string synth_args(const fs::path& scenario, const fs::path& out, const std::string& extra) {
  return "synth " + quote(scenario.string()) + " --out " + quote(out.string()) + (extra.empty() ? "" : " " + extra);
}

std::string frame_name(int k) {
  std::ostringstream s;
  s << "frame_" << std::setw(6) << std::setfill('0') << k << ".png";
  return s.str();
}

std::uint32_t be32(const std::string& s, std::size_t at) {
  return (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at])) << 24) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 1])) << 16) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 2])) << 8) |
         static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 3]));
}

std::uint16_t be16(const std::string& s, std::size_t at) {
  return static_cast<std::uint16_t>((static_cast<unsigned char>(s[at]) << 8) | static_cast<unsigned char>(s[at + 1]));
}

std::array<Vector3d, 4> floor_corners(const smbc::sim::RobotState& r) { return smbc::sim::tag_corners(r); }

// The scenario's robot `i` at the pose of a ground-truth row.
smbc::sim::RobotState robot_of_row(const smbc::sim::Scenario& sc, const std::vector<double>& row) {
  const auto i = static_cast<std::size_t>(row[ROBOT]);
  smbc::sim::RobotState st;
  st.pose = {row[X], row[Y], row[YAW]};
  st.radius = sc.robots.at(i).config.body_radius;
  st.look = sc.robots.at(i).look;
  return st;
}

// ---------------------------------------------------------------------------------------------
// 1, 2. One PNG run of the doors scenario, shared by the tests below: 1 s at 30 fps, 640x360.

class SynthDoorsPng : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    result_ = new RunResult(run(synth_args(kDoors, out(), "--duration 1 --format png --size 640x360")));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete dir_;
    result_ = nullptr;
    dir_ = nullptr;
  }
  void SetUp() override {
    ASSERT_TRUE(fs::exists(kExe)) << kExe;
    ASSERT_EQ(result_->exit_code, 0) << result_->err;
  }
  static fs::path out() { return dir_->path() / "out"; }
  static const RunResult& result() { return *result_; }

 private:
  static TempDir* dir_;
  static RunResult* result_;
};
TempDir* SynthDoorsPng::dir_ = nullptr;
RunResult* SynthDoorsPng::result_ = nullptr;

TEST_F(SynthDoorsPng, WritesFramesGroundTruthCameraAndScenario) {
  EXPECT_EQ(result().err, "");
  EXPECT_NE(result().out.find("doors"), std::string::npos) << result().out;
  const fs::path o = out();

  // Frames at k / 30 s for k = 0..30: 31 PNGs of 640x360, nothing else in frames/.
  ASSERT_TRUE(fs::is_directory(o / "frames")) << join(entries(o));
  std::vector<std::string> expected;
  for (int k = 0; k <= 30; ++k) expected.push_back(frame_name(k));
  EXPECT_EQ(entries(o / "frames"), expected);
  for (int k : {0, 17, 30}) {
    const std::string png = read_text(o / "frames" / frame_name(k));
    ASSERT_GE(png.size(), 24u);
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    EXPECT_EQ(png.substr(12, 4), "IHDR");
    EXPECT_EQ(be32(png, 16), 640u);
    EXPECT_EQ(be32(png, 20), 360u);
  }
  EXPECT_FALSE(fs::exists(o / "frames.mp4"));

  // groundtruth.csv: the header, one row per frame (one robot), t = frame / 30.
  ASSERT_TRUE(fs::is_regular_file(o / "groundtruth.csv"));
  const Csv gt = read_csv(o / "groundtruth.csv");
  EXPECT_EQ(gt.header, kHeader);
  ASSERT_EQ(gt.rows.size(), 31u);
  for (std::size_t k = 0; k < gt.rows.size(); ++k) {
    const auto& row = gt.rows[k];
    ASSERT_EQ(row.size(), kColumns) << "row " << k;
    EXPECT_EQ(row[FRAME], static_cast<double>(k));
    EXPECT_NEAR(row[T], static_cast<double>(k) / 30.0, 1e-9);
    EXPECT_EQ(row[ROBOT], 0.0);
    EXPECT_EQ(row[TAG_ID], 0.0);  // the robot's index: no tag id in doors.yaml
    EXPECT_EQ(row[T_POSE], row[T]);  // no exposure: the pose is the frame's
    EXPECT_EQ(row[VISIBLE], 1.0);    // the camera sees the whole arena, and nothing is in the way
    for (std::size_t c = C0U; c < kColumns; ++c) EXPECT_TRUE(std::isfinite(row[c])) << "row " << k << " col " << c;
    if (k > 0) {
      // At most max_wheel_speed (0.4 m/s) for 1/30 s between frames.
      const auto& prev = gt.rows[k - 1];
      EXPECT_LE(std::hypot(row[X] - prev[X], row[Y] - prev[Y]), 0.4 / 30.0 + 1e-9) << "row " << k;
    }
  }
  // The first frame is the start: (0.5, 2.0), yaw 0; the robot has moved by the last.
  EXPECT_DOUBLE_EQ(gt.rows.front()[X], 0.5);
  EXPECT_DOUBLE_EQ(gt.rows.front()[Y], 2.0);
  EXPECT_DOUBLE_EQ(gt.rows.front()[YAW], 0.0);
  EXPECT_GT(std::hypot(gt.rows.back()[X] - 0.5, gt.rows.back()[Y] - 2.0), 0.01);

  // camera.yaml: a calibration file for the 640x360 image.
  ASSERT_TRUE(fs::is_regular_file(o / "camera.yaml"));
  const smbc::calibration::CameraModel cam = smbc::calibration::load_camera_yaml(o / "camera.yaml");
  EXPECT_EQ(cam.intrinsics().width, 640);
  EXPECT_EQ(cam.intrinsics().height, 360);
  // It is the scenario's camera at that size.
  const smbc::sim::Scenario sc = smbc::sim::load_scenario(kDoors);
  const smbc::calibration::CameraModel expect_cam = smbc::sim::scenario_camera(sc, cv::Size(640, 360));
  EXPECT_NEAR(cam.intrinsics().fx, expect_cam.intrinsics().fx, 1e-9);
  EXPECT_NEAR(cam.intrinsics().cx, expect_cam.intrinsics().cx, 1e-9);
  EXPECT_NEAR(cam.intrinsics().cy, expect_cam.intrinsics().cy, 1e-9);
  ASSERT_EQ(cam.intrinsics().distortion.size(), expect_cam.intrinsics().distortion.size());
  for (std::size_t i = 0; i < cam.intrinsics().distortion.size(); ++i)
    EXPECT_DOUBLE_EQ(cam.intrinsics().distortion[i], expect_cam.intrinsics().distortion[i]);
  for (const Vector3d& p : {Vector3d(0.5, 2.0, 0.08), Vector3d(3.0, 2.0, 0.0), Vector3d(5.5, 0.5, 0.15)}) {
    const auto a = cam.project(p), b = expect_cam.project(p);
    ASSERT_TRUE(a && b);
    EXPECT_LT((*a - *b).norm(), 1e-9);
  }

  // scenario.yaml: the scenario, and a usable one: it loads from the output folder (files it
  // refers to by relative paths still found) into the same scenario.
  ASSERT_TRUE(fs::is_regular_file(o / "scenario.yaml"));
  try {
    const smbc::sim::Scenario copy = smbc::sim::load_scenario(o / "scenario.yaml");
    EXPECT_EQ(copy.name, sc.name);
    EXPECT_EQ(copy.world.obstacles.size(), sc.world.obstacles.size());
    ASSERT_EQ(copy.robots.size(), sc.robots.size());
    EXPECT_EQ(copy.robots[0].start.x, sc.robots[0].start.x);
    EXPECT_EQ(copy.robots[0].look.tag.id, sc.robots[0].look.tag.id);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "the copied scenario does not load: " << e.what();
  }

  expect_no_temp_files(o);
}

TEST_F(SynthDoorsPng, GroundTruthCornersAreTheProjectedTagCorners) {
  const smbc::calibration::CameraModel cam = smbc::calibration::load_camera_yaml(out() / "camera.yaml");
  const smbc::sim::Scenario sc = smbc::sim::load_scenario(kDoors);
  const Csv gt = read_csv(out() / "groundtruth.csv");
  ASSERT_FALSE(gt.rows.empty());
  double worst = 0.0;
  for (const auto& row : gt.rows) {
    ASSERT_EQ(row.size(), kColumns);
    const smbc::sim::RobotState st = robot_of_row(sc, row);
    EXPECT_EQ(row[TAG_ID], st.look.tag.id);
    const auto corners = floor_corners(st);
    for (int k = 0; k < 4; ++k) {
      const auto px = cam.project(corners[k]);
      ASSERT_TRUE(px) << "frame " << row[FRAME] << " corner " << k;
      const Vector2d g(row[C0U + 2 * k], row[C0U + 2 * k + 1]);
      worst = std::max(worst, (g - *px).norm());
      EXPECT_LT((g - *px).norm(), 1e-6) << "frame " << row[FRAME] << " corner " << k << ": csv " << g.transpose()
                                        << ", projected " << px->transpose();
    }
  }
  RecordProperty("worst_corner_difference_px", std::to_string(worst));
}

// A scenario that refers to other files (rooms-map.yaml: a ROS map beside it): the copy in the
// output folder still loads.
TEST(SynthCommand, CopiedScenarioWithAMapStillLoads) {
  TempDir tmp;
  const fs::path o = tmp.path() / "out";
  const fs::path scen = kSource / "datasets" / "scenarios" / "rooms-map.yaml";
  const RunResult r = run(synth_args(scen, o, "--duration 0.1 --format png --size 320x180"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(fs::is_regular_file(o / "scenario.yaml"));
  const smbc::sim::Scenario original = smbc::sim::load_scenario(scen);
  try {
    const smbc::sim::Scenario copy = smbc::sim::load_scenario(o / "scenario.yaml");
    EXPECT_EQ(copy.world.grids.size(), original.world.grids.size());
  } catch (const std::exception& e) {
    ADD_FAILURE() << "the copied scenario does not load from the output folder: " << e.what();
  }
}

// libapriltag finds the robot's tag in the frames where the ground truth puts it. Through doors'
// wide lens at 640x360 the 8 cm tag is under 10 px wide (a cell about 1 px): too small to
// decode. So the frames checked here come from the full-size run (the scenario's 1280x720); a
// tag that the detector cannot see at all is reported, not silently skipped.
TEST(SynthCommand, DetectorFindsTheTagAtTheGroundTruthCorners) {
  TempDir tmp;
  const fs::path o = tmp.path() / "out";
  // 3 fps: four frames over the second (each 720p PNG costs about 50 ms to render and write).
  const RunResult r = run(synth_args(kDoors, o, "--duration 1 --fps 3 --format png"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Csv gt = read_csv(o / "groundtruth.csv");
  ASSERT_EQ(gt.rows.size(), 4u);
  smbc::calibration::TagDetectorParams p;
  p.quad_decimate = 1.0;
  const smbc::calibration::TagDetector detector(p);
  int found = 0;
  for (const int k : {0, 1, 2, 3}) {
    const cv::Mat img = cv::imread((o / "frames" / frame_name(k)).string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(img.empty()) << frame_name(k);
    const auto& row = gt.rows[static_cast<std::size_t>(k)];
    const auto dets = detector.detect(img);
    const auto it = std::find_if(dets.begin(), dets.end(), [&](const auto& d) { return d.id == static_cast<int>(row[TAG_ID]); });
    EXPECT_NE(it, dets.end()) << "tag " << row[TAG_ID] << " not found in frame " << k << " (" << dets.size() << " detections)";
    if (it == dets.end()) continue;
    ++found;
    for (int c = 0; c < 4; ++c) {
      const Vector2d g(row[C0U + 2 * c], row[C0U + 2 * c + 1]);
      EXPECT_LT((it->corners[c] - g).norm(), 0.5) << "frame " << k << " corner " << c << ": detected "
                                                   << it->corners[c].transpose() << ", ground truth " << g.transpose();
    }
  }
  EXPECT_EQ(found, 4);
}

// The same check where the tag is large: a scenario with a camera 1.2 m over the robot's start
// and a mild barrel lens (the tag about 40 px wide), so that the corner agreement is tested
// whatever the doors camera is.
TEST(SynthCommand, DetectorAgreesWithGroundTruthUpClose) {
  TempDir tmp;
  const fs::path scen = tmp.path() / "close.yaml";
  write_text(scen,
             "name: close\n"
             "dt: 0.02\n"
             "duration: 5\n"
             "arena: {xmin: 0, ymin: 0, xmax: 3, ymax: 2}\n"
             "robot: {axle_length: 0.2, wheel_radius: 0.03, body_radius: 0.1, max_wheel_speed: 0.4, max_wheel_accel: 2.0}\n"
             "camera: {height: 1.2, tilt_deg: 10, hfov_deg: 60, width: 640, height_px: 480, target: [0.9, 1.0],\n"
             "         distortion: [-0.05, 0.01, 0, 0, 0]}\n"
             "render: {noise_std: 2.0, light_gradient: 0.15, vignetting: 0.2}\n"
             "robots:\n"
             "  - name: a\n"
             "    start: {x: 0.6, y: 1.0, yaw_deg: 30}\n"
             "    goal: {x: 2.5, y: 1.0}\n"
             "    tag: {family: tag36h11, id: 17, size: 0.08, yaw_deg: 90}\n");
  const fs::path o = tmp.path() / "out";
  const RunResult r = run(synth_args(scen, o, "--duration 1 --format png --fps 10"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Csv gt = read_csv(o / "groundtruth.csv");
  ASSERT_EQ(gt.rows.size(), 11u);  // frames 0..10 at 10 fps
  smbc::calibration::TagDetectorParams p;
  p.quad_decimate = 1.0;
  const smbc::calibration::TagDetector detector(p);
  for (const auto& row : gt.rows) {
    const int k = static_cast<int>(row[FRAME]);
    EXPECT_EQ(row[TAG_ID], 17.0);
    const cv::Mat img = cv::imread((o / "frames" / frame_name(k)).string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(img.empty()) << frame_name(k);
    const auto dets = detector.detect(img);
    ASSERT_EQ(dets.size(), 1u) << "frame " << k;
    EXPECT_EQ(dets[0].id, 17);
    for (int c = 0; c < 4; ++c) {
      const Vector2d g(row[C0U + 2 * c], row[C0U + 2 * c + 1]);
      EXPECT_LT((dets[0].corners[c] - g).norm(), 0.5) << "frame " << k << " corner " << c << ": detected "
                                                       << dets[0].corners[c].transpose() << ", ground truth "
                                                       << g.transpose();
    }
  }
}

// Blurred frames: the pose is at mid-exposure, and corners detected in the blurred frame agree with
// it; a camera that does not cover the arena is warned about, and the tag it cannot see is not
// listed as visible.
TEST(SynthCommand, GroundTruthIsAtMidExposureAndSaysWhatIsVisible) {
  TempDir tmp;
  const fs::path scen = tmp.path() / "blur.yaml";
  write_text(scen,
             "name: blur\n"
             "dt: 0.02\n"
             "arena: {xmin: 0, ymin: 0, xmax: 4, ymax: 2}\n"
             "camera: {height: 1.2, hfov_deg: 60, width: 640, height_px: 480, target: [0.9, 1.0]}\n"
             "render: {noise_std: 1.0, exposure: 0.04, motion_samples: 8}\n"
             "robots:\n"
             "  - name: a\n"
             "    start: {x: 0.6, y: 1.0, yaw_deg: 0}\n"
             "    goal: {x: 3.5, y: 1.0}\n"
             "  - name: b\n"
             "    start: {x: 3.5, y: 0.5, yaw_deg: 0}\n"
             "    goal: {x: 3.5, y: 1.5}\n");
  const fs::path o = tmp.path() / "out";
  const RunResult r = run(synth_args(scen, o, "--duration 1 --format png --fps 10"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // From 1.2 - 0.08 m with a 60 degree lens the view is 1.29 m wide around x = 0.9: not (0, 0).
  EXPECT_NE(r.err.find("smbc: warning: " + scen.string() + ": the camera does not see the arena's corner (0, 0)"),
            std::string::npos)
      << r.err;
  const Csv gt = read_csv(o / "groundtruth.csv");
  ASSERT_EQ(gt.rows.size(), 22u);  // frames 0..10, two robots
  smbc::calibration::TagDetectorParams p;
  p.quad_decimate = 1.0;
  const smbc::calibration::TagDetector detector(p);
  double worst = 0.0;
  for (const auto& row : gt.rows) {
    EXPECT_NEAR(row[T_POSE], row[T] - 0.02, 1e-9);
    if (row[ROBOT] == 1.0) {
      EXPECT_EQ(row[VISIBLE], 0.0);  // at x = 3.5, out of view
      continue;
    }
    EXPECT_EQ(row[VISIBLE], 1.0);
    const int k = static_cast<int>(row[FRAME]);
    if (k == 0) continue;  // still at the start: no blur
    const auto dets = detector.detect(cv::imread((o / "frames" / frame_name(k)).string(), cv::IMREAD_COLOR));
    ASSERT_EQ(dets.size(), 1u) << "frame " << k;
    for (int c = 0; c < 4; ++c)
      worst = std::max(worst, (dets[0].corners[c] - Vector2d(row[C0U + 2 * c], row[C0U + 2 * c + 1])).norm());
  }
  // At up to 0.4 m/s the tag moves 16 mm (about 10 px here) during the exposure; its centre of
  // blur is where the mid-exposure pose puts it.
  EXPECT_LT(worst, 1.0);
}

// ---------------------------------------------------------------------------------------------
// 3. --format mp4.

// The first ISO-BMFF box of `type` at or after `from`, searched in the box tree by name (a
// 4-byte match preceded by a plausible 32-bit size): its offset, or npos.
std::size_t find_box(const std::string& data, const std::string& type, std::size_t from = 0) {
  for (std::size_t at = data.find(type, from); at != std::string::npos; at = data.find(type, at + 1)) {
    if (at < 4) continue;
    const std::uint32_t size = be32(data, at - 4);
    if (size >= 8 && at - 4 + size <= data.size()) return at - 4;
  }
  return std::string::npos;
}

TEST(SynthCommand, Mp4IsAVideoOpenCvReadsBack) {
  TempDir tmp;
  const fs::path o = tmp.path() / "out";
  const RunResult r = run(synth_args(kDoors, o, "--duration 1 --format mp4 --size 640x360"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> mp4s;
  for (const std::string& name : entries(o))
    if (fs::path(name).extension() == ".mp4") mp4s.push_back(name);
  ASSERT_EQ(mp4s.size(), 1u) << join(entries(o));
  // The video is named after the scenario (datasets/samples/doors/doors.mp4).
  EXPECT_EQ(mp4s[0], "doors.mp4");
  const fs::path video = o / mp4s[0];
  EXPECT_FALSE(fs::exists(o / "frames")) << "an mp4 run writes no PNG frames";
  EXPECT_TRUE(fs::is_regular_file(o / "groundtruth.csv"));
  EXPECT_TRUE(fs::is_regular_file(o / "camera.yaml"));
  EXPECT_TRUE(fs::is_regular_file(o / "scenario.yaml"));
  expect_no_temp_files(o);

  // The container: an ISO-BMFF 'ftyp' box first, a 'moov' with one video track of 31 samples
  // ('stsz' sample_count) of 640x360 (the visual sample entry in 'stsd'), and an 'mdat'.
  const std::string data = read_text(video);
  ASSERT_GT(data.size(), 1024u);
  EXPECT_EQ(data.substr(4, 4), "ftyp");
  EXPECT_NE(find_box(data, "moov"), std::string::npos);
  EXPECT_NE(find_box(data, "mdat"), std::string::npos);
  const std::size_t stsz = find_box(data, "stsz");
  ASSERT_NE(stsz, std::string::npos);
  EXPECT_EQ(be32(data, stsz + 16), 31u) << "samples (frames) in the video";  // size, type, version+flags, sample_size
  const std::size_t stsd = find_box(data, "stsd");
  ASSERT_NE(stsd, std::string::npos);
  const std::size_t entry = stsd + 16;  // size, type, version+flags, entry_count
  const std::string codec = data.substr(entry + 4, 4);
  EXPECT_TRUE(codec == "avc1" || codec == "mp4v" || codec == "hvc1" || codec == "hev1") << codec;
  EXPECT_EQ(be16(data, entry + 32), 640u);  // visual sample entry: 8 header + 24, then width, height
  EXPECT_EQ(be16(data, entry + 34), 360u);

  // OpenCV reads it back: 31 frames of 640x360 whose pixels resemble the PNG render's.
  cv::VideoCapture cap(video.string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(cap.isOpened()) << video;
  cv::Mat frame;
  int n = 0;
  cv::Mat first;
  while (cap.read(frame)) {
    EXPECT_EQ(frame.cols, 640);
    EXPECT_EQ(frame.rows, 360);
    if (n == 0) first = frame.clone();
    ++n;
  }
  EXPECT_EQ(n, 31);
  const RunResult png = run(synth_args(kDoors, tmp.path() / "png", "--duration 0.1 --format png --size 640x360"));
  ASSERT_EQ(png.exit_code, 0) << png.err;
  const cv::Mat still = cv::imread((tmp.path() / "png" / "frames" / frame_name(0)).string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(still.empty());
  ASSERT_FALSE(first.empty());
  ASSERT_EQ(still.size(), first.size());
  double sum = 0.0;
  for (int y = 0; y < still.rows; ++y)
    for (int x = 0; x < still.cols; ++x)
      for (int c = 0; c < 3; ++c) sum += std::abs(still.at<cv::Vec3b>(y, x)[c] - first.at<cv::Vec3b>(y, x)[c]);
  EXPECT_LT(sum / (still.total() * 3.0), 6.0) << "mean absolute difference of the decoded first frame";
}

// Whatever the scenario's name, the outputs stay inside --out.
TEST(SynthCommand, Mp4StaysInsideTheOutputFolder) {
  TempDir tmp;
  const fs::path scen = tmp.path() / "named.yaml";
  write_text(scen,
             "name: ../escaped\n"
             "duration: 1\n"
             "arena: {xmin: 0, ymin: 0, xmax: 3, ymax: 2}\n"
             "robots:\n"
             "  - {name: a, start: {x: 0.5, y: 1.0}, goal: {x: 2.5, y: 1.0}}\n");
  const fs::path o = tmp.path() / "out";
  const RunResult r = run(synth_args(scen, o, "--duration 0.2 --format mp4 --size 320x240"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(tmp.path() / "escaped.mp4")) << "the video was written outside --out";
  EXPECT_EQ(entries(tmp.path()), (std::vector<std::string>{"named.yaml", "out"}));
}

// ---------------------------------------------------------------------------------------------
// 4. Bad input: exit 2, one error line naming the argument or key, no outputs.

void expect_bad_input(const RunResult& r, const fs::path& out, const std::vector<std::string>& needles) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  expect_one_error_line(r);
  for (const std::string& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << "'" << n << "' not in: " << r.err;
  EXPECT_TRUE(entries(out).empty()) << join(entries(out));
}

// A small valid scenario with one part replaced, for the scenario errors.
std::string small_scenario(const std::string& camera, const std::string& tag) {
  return "name: small\n"
         "dt: 0.02\n"
         "duration: 2\n"
         "arena: {xmin: 0, ymin: 0, xmax: 3, ymax: 2}\n"
         "robot: {axle_length: 0.2, wheel_radius: 0.03, body_radius: 0.1, max_wheel_speed: 0.4, max_wheel_accel: 2.0}\n" +
         (camera.empty() ? std::string() : "camera: " + camera + "\n") +
         "robots:\n"
         "  - name: a\n"
         "    start: {x: 0.5, y: 1.0, yaw_deg: 0}\n"
         "    goal: {x: 2.5, y: 1.0}\n" +
         (tag.empty() ? std::string() : "    tag: " + tag + "\n");
}

TEST(SynthCommand, SmallScenarioRuns) {
  // The control for the cases below: the same file with nothing wrong renders.
  TempDir tmp;
  const fs::path scen = tmp.path() / "ok.yaml";
  write_text(scen, small_scenario("{height: 2.0, tilt_deg: 20, hfov_deg: 80, width: 320, height_px: 240}",
                                  "{family: tag36h11, id: 3, size: 0.08}"));
  const fs::path o = tmp.path() / "out";
  const RunResult r = run(synth_args(scen, o, "--duration 0.2 --format png"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(entries(o / "frames").size(), 7u);  // 0, 1/30, ..., 6/30 = 0.2 s
  const Csv gt = read_csv(o / "groundtruth.csv");
  ASSERT_FALSE(gt.rows.empty());
  EXPECT_EQ(gt.rows[0][TAG_ID], 3.0);
  EXPECT_EQ(smbc::calibration::load_camera_yaml(o / "camera.yaml").intrinsics().width, 320);
}

TEST(SynthCommand, MissingScenarioFile) {
  TempDir tmp;
  const fs::path o = tmp.path() / "out";
  const RunResult r = run(synth_args(tmp.path() / "nope.yaml", o, "--duration 1"));
  expect_bad_input(r, o, {"nope.yaml"});
}

TEST(SynthCommand, UnwritableOut) {
  TempDir tmp;
  const fs::path file = tmp.path() / "a_file";
  write_text(file, "not a folder\n");
  const fs::path o = file / "out";
  const RunResult r = run(synth_args(kDoors, o, "--duration 1 --format png --size 640x360"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  expect_one_error_line(r);
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(file), "not a folder\n");
  EXPECT_EQ(entries(tmp.path()), std::vector<std::string>{"a_file"});
}

// ---------------------------------------------------------------------------------------------
// 5. smbc tags.

std::string tags_args(const std::string& options, const fs::path& out) { return "tags " + options + " --out " + quote(out.string()); }

TEST(TagsCommand, WritesOnePrintablePngPerId) {
  TempDir tmp;
  const fs::path o = tmp.path() / "tags";
  const RunResult r = run(tags_args("--family tag36h11 --ids 0-2,5 --size-mm 80", o));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(entries(o), (std::vector<std::string>{"tag36h11_00000.png", "tag36h11_00001.png", "tag36h11_00002.png",
                                                  "tag36h11_00005.png"}));

  // 80 mm at 300 dpi: 80 / 25.4 * 300 = 944.9 px for the black square (8 cells of 118 px:
  // 944 px = 79.9 mm), the pattern's white ring and the quiet cell around it, and margins.
  const smbc::calibration::TagImage t = smbc::calibration::tag_image("tag36h11", 5);
  const cv::Mat img = cv::imread((o / "tag36h11_00005.png").string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(img.empty());
  EXPECT_GE(img.cols, 945 + 4 * 118);
  EXPECT_GE(img.rows, 945 + 4 * 118);
  const std::string png = read_text(o / "tag36h11_00005.png");
  EXPECT_EQ(be32(png, 16), static_cast<std::uint32_t>(img.cols));  // IHDR agrees with the decoder
  EXPECT_EQ(be32(png, 20), static_cast<std::uint32_t>(img.rows));

  // The black square: the bounding box of the black pixels above the label.
  const int label_top = img.cols;  // the page is square but for the label strip at the bottom
  int x0 = img.cols, y0 = img.rows, x1 = -1, y1 = -1;
  for (int y = 0; y < std::min(label_top, img.rows); ++y)
    for (int x = 0; x < img.cols; ++x)
      if (img.at<std::uint8_t>(y, x) < 50) {
        x0 = std::min(x0, x), x1 = std::max(x1, x);
        y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
  ASSERT_GE(x1, 0);
  const int side_x = x1 - x0 + 1, side_y = y1 - y0 + 1;
  EXPECT_NEAR(side_x, 945, 2) << "black square width, px";
  EXPECT_NEAR(side_y, 945, 2) << "black square height, px";
  EXPECT_NEAR(side_x / 300.0 * 25.4, 80.0, 0.3) << "mm at 300 dpi";
  // At least two white cells (the ring and the quiet cell, 236 px) around it.
  EXPECT_GE(x0, 2 * 118);
  EXPECT_GE(y0, 2 * 118);
  EXPECT_GE(img.cols - 1 - x1, 2 * 118);

  // The cells are the family's layout, and libapriltag reads the id.
  const double cell = side_x / static_cast<double>(t.width_at_border);
  const double b = (t.total_width - t.width_at_border) / 2.0;
  int wrong = 0;
  for (int row = 0; row < t.total_width; ++row)
    for (int col = 0; col < t.total_width; ++col) {
      const int x = static_cast<int>(x0 + (col - b + 0.5) * cell), y = static_cast<int>(y0 + (row - b + 0.5) * cell);
      if ((img.at<std::uint8_t>(y, x) > 128) != (t.at(row, col) != 0)) ++wrong;
    }
  EXPECT_EQ(wrong, 0);
  const smbc::calibration::TagDetector det{smbc::calibration::TagDetectorParams{}};
  const auto found = det.detect(img);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].id, 5);
  // Its corners are the black square's: bottom-left first (libapriltag's order, image v down).
  EXPECT_NEAR(found[0].corners[0].x(), x0 - 0.5, 2.0);
  EXPECT_NEAR(found[0].corners[0].y(), y1 + 0.5, 2.0);
  EXPECT_NEAR(found[0].corners[2].x(), x1 + 0.5, 2.0);
  EXPECT_NEAR(found[0].corners[2].y(), y0 - 0.5, 2.0);

  for (const char* name : {"tag36h11_00000.png", "tag36h11_00001.png", "tag36h11_00002.png"}) {
    const cv::Mat other = cv::imread((o / name).string(), cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(other.empty()) << name;
    EXPECT_EQ(other.size(), img.size()) << name;
    const auto d = det.detect(other);
    ASSERT_EQ(d.size(), 1u) << name;
    EXPECT_EQ(d[0].id, std::stoi(std::string(name).substr(9, 5))) << name;
  }
  expect_no_temp_files(o);
}

TEST(TagsCommand, DpiScalesTheImage) {
  TempDir tmp;
  const RunResult r = run(tags_args("--family tag36h11 --ids 3 --size-mm 80 --dpi 150", tmp.path() / "t"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const cv::Mat img = cv::imread((tmp.path() / "t" / "tag36h11_00003.png").string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(img.empty());
  // 80 mm at 150 dpi: 472 px for the black square (8 cells of 59 px).
  int x0 = img.cols, x1 = -1;
  for (int x = 0; x < img.cols; ++x)
    for (int y = 0; y < img.cols && y < img.rows; ++y)
      if (img.at<std::uint8_t>(y, x) < 50) {
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
      }
  EXPECT_NEAR(x1 - x0 + 1, 472, 2);
}

// tag16h5 has 30 codes: 0..29 are fine (the bad ids are in tests/cli's catalogue).
TEST(TagsCommand, TheLastIdOfAFamily) {
  TempDir tmp;
  const RunResult ok = run(tags_args("--family tag16h5 --ids 29 --size-mm 40", tmp.path() / "t"));
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_TRUE(fs::is_regular_file(tmp.path() / "t" / "tag16h5_00029.png"));
}

// A folder where an output file goes, and repeated tag ids: exit 2 before any work, nothing written.
TEST(SynthCommand, TargetsInTheWayAndRepeatedIdsAreRefusedBeforeAnyWork) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  fs::create_directories(out / "camera.yaml");
  const RunResult r = run("synth " + quote((kScenarios / "stationary.yaml").string()) + " --duration 0.1 --out " +
                          quote(out.string()));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  expect_one_error_line(r);
  EXPECT_NE(r.err.find("camera.yaml' is in the way"), std::string::npos) << r.err;
  EXPECT_EQ(join(entries(out)), "camera.yaml");
  const RunResult ids = run("tags --ids 0-3,2-5 --out " + quote((tmp.path() / "tags").string()));
  EXPECT_EQ(ids.exit_code, 2) << ids.err;
  expect_one_error_line(ids);
  EXPECT_NE(ids.err.find("--ids: id 2 is given twice"), std::string::npos) << ids.err;
  EXPECT_FALSE(fs::exists(tmp.path() / "tags"));
  // More frames than one run may make (5000 s at 30 fps).
  const RunResult many = run("synth " + quote((kScenarios / "stationary.yaml").string()) + " --duration 5000 --out " +
                             quote((tmp.path() / "many").string()));
  EXPECT_EQ(many.exit_code, 2) << many.err;
  expect_one_error_line(many);
  EXPECT_NE(many.err.find("at most 100000 frames"), std::string::npos) << many.err;
  EXPECT_FALSE(fs::exists(tmp.path() / "many"));
}

// SIGTERM during synth: the frames made so far and their ground truth, whole; exit 143.
TEST(SynthCommand, SigtermWritesTheFramesSoFar) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  fs::create_directories(out);
  Child c = spawn("synth " + quote((kScenarios / "doors.yaml").string()) + " --format png --out " + quote(out.string()),
                  tmp.path() / "stdout.txt", tmp.path() / "stderr.txt");
  ASSERT_TRUE(wait_for_temp_output(out)) << read_text(tmp.path() / "stderr.txt");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ::kill(c.pid(), SIGTERM);
  EXPECT_EQ(c.wait_exit(), 143) << read_text(tmp.path() / "stderr.txt");
  EXPECT_EQ(join(entries(out)), "camera.yaml, frames, groundtruth.csv, robots.yaml, scenario.yaml");
  const std::size_t frames = entries(out / "frames").size();
  EXPECT_GT(frames, 0u);
  const Csv gt = read_csv(out / "groundtruth.csv");
  ASSERT_FALSE(gt.rows.empty());
  EXPECT_EQ(gt.rows.back()[0] + 1, static_cast<double>(frames));  // one robot: one row per frame
  EXPECT_EQ(gt.rows.size(), frames);
  EXPECT_NE(read_text(tmp.path() / "stdout.txt").find("interrupted at t ="), std::string::npos);
}

}  // namespace
