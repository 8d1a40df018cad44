#include <gtest/gtest.h>

#include "smbc/core/input_error.hpp"

#include <atomic>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>

#include "smbc/calibration/camera_model.hpp"

using namespace smbc::calibration;
namespace fs = std::filesystem;

namespace {

// Unique temporary files, removed (with anything a failed save left next to them) at the end.
class CameraFiles : public ::testing::Test {
 protected:
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  fs::path temp(const std::string& name) const { return dir_ / name; }

  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path p = temp(name);
    std::ofstream(p) << text;
    return p;
  }

  std::string input_error_of(const std::function<void()>& f) const {
    try {
      f();
    } catch (const smbc::core::InputError& e) {
      return e.what();
    }
    return "";
  }

  fs::path dir_ = make_dir();

 private:
  static fs::path make_dir() {
    static std::atomic<int> counter{0};
    std::random_device rd;
    const fs::path d = fs::temp_directory_path() /
                       ("smbc_camera_files_" + std::to_string(rd()) + "_" + std::to_string(counter++));
    fs::create_directories(d);
    return d;
  }
};

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test bug: '" << from << "' not in the text";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

CameraModel example_camera(DistortionModel model) {
  OverheadRig rig;
  rig.height = 2.37;
  rig.tilt = 0.3141592653589793;
  rig.yaw = -0.7;
  rig.hfov = 1.1;
  rig.width = 1920;
  rig.height_px = 1080;
  rig.target = Eigen::Vector2d(0.123456789, -1.987654321);
  rig.model = model;
  rig.distortion = model == DistortionModel::Rational
                       ? std::vector<double>{-0.2873, 0.0912, 1.234e-4, -5.678e-4, -0.0123, 0.0456, -0.0078, 0.0031}
                       : std::vector<double>{-0.2873, 0.0912, 1.234e-4, -5.678e-4, -0.0123};
  return CameraModel::from_rig(rig);
}

void expect_same_camera(const CameraModel& a, const CameraModel& b) {
  const Intrinsics &ka = a.intrinsics(), &kb = b.intrinsics();
  EXPECT_EQ(ka.width, kb.width);
  EXPECT_EQ(ka.height, kb.height);
  EXPECT_NEAR(ka.fx, kb.fx, 1e-12);
  EXPECT_NEAR(ka.fy, kb.fy, 1e-12);
  EXPECT_NEAR(ka.cx, kb.cx, 1e-12);
  EXPECT_NEAR(ka.cy, kb.cy, 1e-12);
  EXPECT_EQ(ka.model, kb.model);
  ASSERT_EQ(ka.distortion.size(), kb.distortion.size());
  for (std::size_t i = 0; i < ka.distortion.size(); ++i) EXPECT_NEAR(ka.distortion[i], kb.distortion[i], 1e-12) << i;
  EXPECT_NEAR((a.camera_from_world().matrix() - b.camera_from_world().matrix()).cwiseAbs().maxCoeff(), 0.0, 1e-12);
}

// What OpenCV's calibration sample writes, plus our floor pose: a straight-down camera 2.5 m up.
const std::string kOpenCvYaml = R"(%YAML:1.0
---
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 5.1e+02, 0., 3.195e+02, 0., 5.2e+02, 2.395e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -1.5e-01, 2.0e-02, 1.0e-03, -2.0e-03, 0. ]
avg_reprojection_error: 3.1e-01
camera_from_world_rotation: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1., 0., 0., 0., -1., 0., 0., 0., -1. ]
camera_from_world_translation: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ 0., 0., 2.5 ]
)";

// What ROS camera_calibration writes (its ost.yaml), monocular.
const std::string kRosYaml = R"(image_width: 640
image_height: 480
camera_name: narrow_stereo
camera_matrix:
  rows: 3
  cols: 3
  data: [423.2, 0, 311.6, 0, 424.7, 248.9, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.3263, 0.0961, -0.0005, 0.0012, 0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [318.9, 0, 309.1, 0, 0, 371.2, 247.5, 0, 0, 0, 1, 0]
)";

}  // namespace

TEST_F(CameraFiles, SaveLoadRoundTripsExactlyForBothModels) {
  for (DistortionModel model : {DistortionModel::PlumbBob, DistortionModel::Rational}) {
    const CameraModel camera = example_camera(model);
    const fs::path file = temp(model == DistortionModel::Rational ? "rational.yaml" : "plumb_bob.yaml");
    save_camera_yaml(camera, file, 0.2718);
    const CameraModel loaded = load_camera_yaml(file);
    expect_same_camera(camera, loaded);
    const std::string text = read(file);
    const auto at = text.find("avg_reprojection_error: ");
    ASSERT_NE(at, std::string::npos) << text;
    EXPECT_DOUBLE_EQ(std::stod(text.substr(at + 24)), 0.2718);
    EXPECT_NE(text.find(model == DistortionModel::Rational ? "cols: 8" : "cols: 5"), std::string::npos) << text;
  }
  // Only the two saved files are left: no temporary files next to them.
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++entries;
  EXPECT_EQ(entries, 2);
}

TEST_F(CameraFiles, SaveOmitsANegativeReprojectionErrorAndOverwrites) {
  const fs::path file = temp("camera.yaml");
  save_camera_yaml(example_camera(DistortionModel::Rational), file, 0.5);
  save_camera_yaml(example_camera(DistortionModel::PlumbBob), file);
  EXPECT_EQ(read(file).find("avg_reprojection_error"), std::string::npos);
  EXPECT_EQ(load_camera_yaml(file).intrinsics().model, DistortionModel::PlumbBob);
}

TEST_F(CameraFiles, LoadsWhatOpenCvWrites) {
  const CameraModel camera = load_camera_yaml(write("opencv.yaml", kOpenCvYaml));
  const Intrinsics& k = camera.intrinsics();
  EXPECT_EQ(k.width, 640);
  EXPECT_EQ(k.height, 480);
  EXPECT_EQ(k.fx, 510.0);
  EXPECT_EQ(k.fy, 520.0);
  EXPECT_EQ(k.cx, 319.5);
  EXPECT_EQ(k.cy, 239.5);
  EXPECT_EQ(k.model, DistortionModel::PlumbBob);
  EXPECT_EQ(k.distortion, (std::vector<double>{-0.15, 0.02, 0.001, -0.002, 0.0}));
  EXPECT_NEAR((camera.position() - Eigen::Vector3d(0.0, 0.0, 2.5)).norm(), 0.0, 1e-15);
  // The pose works: the floor origin is on the optical axis.
  const Eigen::Vector2d origin = *camera.project(Eigen::Vector3d::Zero());
  EXPECT_NEAR(origin.x(), 319.5, 1e-12);
  EXPECT_NEAR(origin.y(), 239.5, 1e-12);
}

TEST_F(CameraFiles, LoadAcceptsAColumnOfEightCoefficientsAsRational) {
  const std::string text = replaced(replaced(kOpenCvYaml, "rows: 1\n   cols: 5", "rows: 8\n   cols: 1"),
                                    "0. ]\navg", "0., 0.1, 0.2, 0.3 ]\navg");
  const Intrinsics k = load_camera_yaml(write("column.yaml", text)).intrinsics();
  EXPECT_EQ(k.model, DistortionModel::Rational);
  EXPECT_EQ(k.distortion, (std::vector<double>{-0.15, 0.02, 0.001, -0.002, 0.0, 0.1, 0.2, 0.3}));
}

TEST_F(CameraFiles, LoadErrorsNameTheFileAndTheKey) {
  const auto error_for = [&](const std::string& name, const std::string& text) {
    const fs::path f = write(name, text);
    return std::make_pair(f.string(), input_error_of([&] { load_camera_yaml(f); }));
  };
  {
    const auto [f, e] = error_for("no_k.yaml", replaced(kOpenCvYaml, "camera_matrix:", "camera_matrixx:"));
    EXPECT_EQ(e, f + ": key 'camera_matrix': is required");
  }
  {
    const auto [f, e] = error_for("k_2x3.yaml", replaced(replaced(kOpenCvYaml, "rows: 3\n   cols: 3\n   dt: d\n   data: [ 5.1e+02",
                                                                    "rows: 2\n   cols: 3\n   dt: d\n   data: [ 5.1e+02"),
                                                           ", 0., 0., 1. ]", " ]"));
    EXPECT_EQ(e, f + ": key 'camera_matrix': must be a 3x3 matrix, got 2x3");
  }
  {
    const auto [f, e] = error_for("k_scalar.yaml", replaced(kOpenCvYaml, "image_width: 640", "image_width: wide"));
    EXPECT_EQ(e, f + ": key 'image_width': must be an integer");
  }
  {
    const auto [f, e] = error_for("zero_f.yaml", replaced(kOpenCvYaml, "data: [ 5.1e+02", "data: [ 0."));
    EXPECT_EQ(e, f + ": key 'camera_matrix': fx (element 0,0) must be positive, got 0");
  }
  {
    const auto [f, e] = error_for("d6.yaml", replaced(replaced(kOpenCvYaml, "cols: 5", "cols: 6"), "-2.0e-03, 0. ]", "-2.0e-03, 0., 0. ]"));
    EXPECT_EQ(e, f + ": key 'distortion_coefficients': must be a 1x5 (plumb_bob), 1x8 (rational) or 1x4 (fisheye) matrix, got 1x6");
  }
  {
    const auto [f, e] = error_for("r_scaled.yaml", replaced(kOpenCvYaml, "data: [ 1., 0., 0., 0., -1.", "data: [ 1.1, 0., 0., 0., -1."));
    EXPECT_NE(e.find(f + ": key 'camera_from_world_rotation': must be a rotation matrix"), std::string::npos) << e;
  }
  {
    const auto [f, e] = error_for("r_mirror.yaml", replaced(kOpenCvYaml, "data: [ 1., 0., 0., 0., -1.", "data: [ 1., 0., 0., 0., 1."));
    EXPECT_EQ(e, f + ": key 'camera_from_world_rotation': must be a rotation matrix: determinant is -1, not +1");
  }
  {
    const auto [f, e] = error_for("no_t.yaml", replaced(kOpenCvYaml, "camera_from_world_translation", "translation"));
    EXPECT_EQ(e, f + ": key 'camera_from_world_translation': is required");
  }
  {
    const auto [f, e] = error_for("extra_key.yaml", kOpenCvYaml + "extra: 1\n");
    EXPECT_EQ(e, "") << "unknown keys are ignored, as OpenCV's own readers do";
  }
  const fs::path missing = temp("does_not_exist.yaml");
  EXPECT_EQ(input_error_of([&] { load_camera_yaml(missing); }), missing.string() + ": cannot read: no such file");
  EXPECT_EQ(input_error_of([&] { load_camera_yaml(dir_); }),
            dir_.string() + ": cannot read: a folder, not a regular file");
  const fs::path garbage = write("garbage.yaml", "%YAML:1.0\n---\ncamera_matrix: [ 1, 2\n");
  EXPECT_NE(
      input_error_of([&] { load_camera_yaml(garbage); }).find(garbage.string() + ": cannot parse calibration file"),
      std::string::npos);
}

TEST_F(CameraFiles, CameraInfoRoundTripsForBothModels) {
  for (DistortionModel model : {DistortionModel::PlumbBob, DistortionModel::Rational}) {
    const Intrinsics k = example_camera(model).intrinsics();
    const fs::path file = temp("camera_info.yaml");
    save_camera_info(k, file, "overhead");
    const Intrinsics loaded = load_camera_info(file);
    EXPECT_EQ(loaded.width, k.width);
    EXPECT_EQ(loaded.height, k.height);
    EXPECT_NEAR(loaded.fx, k.fx, 1e-12);
    EXPECT_NEAR(loaded.fy, k.fy, 1e-12);
    EXPECT_NEAR(loaded.cx, k.cx, 1e-12);
    EXPECT_NEAR(loaded.cy, k.cy, 1e-12);
    EXPECT_EQ(loaded.model, model);
    ASSERT_EQ(loaded.distortion.size(), k.distortion.size());
    for (std::size_t i = 0; i < k.distortion.size(); ++i) EXPECT_NEAR(loaded.distortion[i], k.distortion[i], 1e-12);
    const std::string text = read(file);
    EXPECT_NE(text.find("camera_name: overhead"), std::string::npos) << text;
    EXPECT_NE(text.find(model == DistortionModel::Rational ? "distortion_model: rational_polynomial" : "distortion_model: plumb_bob"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("rectification_matrix:"), std::string::npos);
    EXPECT_NE(text.find("projection_matrix:\n  rows: 3\n  cols: 4"), std::string::npos) << text;
  }
}

TEST_F(CameraFiles, LoadsWhatRosCameraCalibrationWrites) {
  const Intrinsics k = load_camera_info(write("ost.yaml", kRosYaml));
  EXPECT_EQ(k.width, 640);
  EXPECT_EQ(k.height, 480);
  EXPECT_EQ(k.fx, 423.2);
  EXPECT_EQ(k.fy, 424.7);
  EXPECT_EQ(k.cx, 311.6);
  EXPECT_EQ(k.cy, 248.9);
  EXPECT_EQ(k.model, DistortionModel::PlumbBob);
  EXPECT_EQ(k.distortion, (std::vector<double>{-0.3263, 0.0961, -0.0005, 0.0012, 0.0}));
}

TEST_F(CameraFiles, CameraInfoErrorsNameTheFileAndTheKey) {
  const auto error_for = [&](const std::string& name, const std::string& text) {
    const fs::path f = write(name, text);
    return std::make_pair(f.string(), input_error_of([&] { load_camera_info(f); }));
  };
  {
    const auto [f, e] = error_for("no_k.yaml", replaced(kRosYaml, "camera_matrix:", "kamera_matrix:"));
    EXPECT_EQ(e, f + ": key 'camera_matrix': is required");
  }
  {
    const auto [f, e] = error_for("k8.yaml", replaced(kRosYaml, "248.9, 0, 0, 1]", "248.9, 0, 0]"));
    EXPECT_EQ(e, f + ": key 'camera_matrix.data': must have 9 numbers, got 8");
  }
  {
    const auto [f, e] = error_for("k_rows.yaml", replaced(kRosYaml, "camera_matrix:\n  rows: 3", "camera_matrix:\n  rows: 4"));
    EXPECT_EQ(e, f + ": key 'camera_matrix': must be a 3x3 matrix, got rows: 4, cols: 3");
  }
  {
    const auto [f, e] = error_for("zero_f.yaml", replaced(kRosYaml, "[423.2,", "[0,"));
    EXPECT_EQ(e, f + ": key 'camera_matrix': fx (element 0,0) must be positive, got 0");
  }
  {
    const auto [f, e] = error_for("model.yaml", replaced(kRosYaml, "plumb_bob", "kannala_brandt"));
    EXPECT_EQ(e, f + ": key 'distortion_model': must be plumb_bob, rational_polynomial or equidistant, got 'kannala_brandt'");
  }
  {
    const auto [f, e] = error_for("rational5.yaml", replaced(kRosYaml, "plumb_bob", "rational_polynomial"));
    EXPECT_EQ(e, f + ": key 'distortion_coefficients': distortion_model 'rational_polynomial' needs 8 coefficients, got cols: 5");
  }
  {
    const auto [f, e] = error_for("bad_number.yaml", replaced(kRosYaml, "[-0.3263,", "[minus,"));
    EXPECT_EQ(e, f + ": key 'distortion_coefficients.data[0]': must be a number, got 'minus'");
  }
  {
    const auto [f, e] = error_for("width.yaml", replaced(kRosYaml, "image_width: 640", "image_width: -640"));
    EXPECT_EQ(e, f + ": key 'image_width': must be positive, got -640");
  }
  {
    const auto [f, e] = error_for("list.yaml", "- 1\n- 2\n");
    EXPECT_EQ(e, f + ": must be a YAML map of keys");
  }
  const fs::path missing = temp("nope.yaml");
  EXPECT_EQ(input_error_of([&] { load_camera_info(missing); }), missing.string() + ": cannot read: no such file");
}

TEST_F(CameraFiles, SavingToAMissingFolderFailsWithTheFileName) {
  const fs::path file = temp("no/such/folder/camera.yaml");
  EXPECT_EQ(input_error_of([&] {
              save_camera_yaml(example_camera(DistortionModel::PlumbBob), file);
            }).rfind(file.string() + ": cannot write", 0),
            0u);
  EXPECT_EQ(input_error_of([&] {
              save_camera_info(example_camera(DistortionModel::PlumbBob).intrinsics(), file);
            }).rfind(file.string() + ": cannot write", 0),
            0u);
  EXPECT_FALSE(fs::exists(file));
}

TEST_F(CameraFiles, IntrinsicsOnlyFilesLoadAsCalibrationButNotAsCamera) {
  const CameraModel camera = example_camera(DistortionModel::PlumbBob);
  const fs::path file = temp("intrinsics.yaml");
  save_calibration_yaml({camera.intrinsics(), std::nullopt, 0.3}, file);
  EXPECT_EQ(read(file).find("camera_from_world"), std::string::npos);
  const CalibrationFile c = load_calibration_yaml(file);
  EXPECT_FALSE(c.camera_from_world.has_value());
  EXPECT_DOUBLE_EQ(c.avg_reprojection_error, 0.3);
  EXPECT_DOUBLE_EQ(c.intrinsics.fx, camera.intrinsics().fx);
  try {
    load_camera_yaml(file);
    FAIL() << "a file without the floor pose loaded as a camera";
  } catch (const smbc::core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("camera_from_world_rotation"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
  // With the pose, both read the same file.
  save_camera_yaml(camera, file);
  EXPECT_TRUE(load_calibration_yaml(file).camera_from_world.has_value());
}

TEST_F(CameraFiles, FisheyeRoundTripsThroughBothFormats) {
  Intrinsics k = example_camera(DistortionModel::PlumbBob).intrinsics();
  k.model = DistortionModel::Fisheye;
  k.distortion = {0.05, -0.01, 0.002, -0.0003};
  const fs::path yaml = temp("fisheye.yaml"), info = temp("fisheye_info.yaml");
  save_calibration_yaml({k, std::nullopt, -1.0}, yaml);
  const CalibrationFile c = load_calibration_yaml(yaml);
  EXPECT_EQ(c.intrinsics.model, DistortionModel::Fisheye);
  ASSERT_EQ(c.intrinsics.distortion.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(c.intrinsics.distortion[i], k.distortion[i]);
  save_camera_info(k, info);
  EXPECT_NE(read(info).find("equidistant"), std::string::npos);
  const Intrinsics ros = load_camera_info(info);
  EXPECT_EQ(ros.model, DistortionModel::Fisheye);
  EXPECT_DOUBLE_EQ(ros.distortion[3], k.distortion[3]);
}
