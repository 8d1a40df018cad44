// End-to-end tests of `smbc calibrate intrinsics | floor | check`: they run the built executable
// (SMBC_EXE), each in a fresh temporary folder, and check
//   1. intrinsics on OpenCV's "left" chessboard set (/work/shared/data, skipped when absent)
//      against the published result of OpenCV's own test (recipe A of the data set's README:
//      K = [532.81 0 342.50; 0 532.93 233.89], RMS 0.1963 px), the report folder (report.json
//      with the numbers of report.txt and of the calibration file; the set written whole or not at
//      all), the rational model, a video of the same views (its progress line only on a terminal);
//   2. intrinsics on bad input: exit code 2, one line "smbc: error: ..." naming the cause, and no
//      calibration file;
//   3. floor on a synthetic doors frame (`smbc synth`, whose camera.yaml is the true camera):
//      the pose from the floor tags within 3 mm and 0.1 deg, and from exact pixel/floor pairs
//      within 1 mm (with or without an image);
//   4. floor on bad input: exit code 2, one line, no output;
//   5. check: the true calibration holds; one whose camera moved 3 cm does not (exit 1); a
//      tolerance that is not positive is bad input (exit 2).
#include <gtest/gtest.h>

#include "test_support.hpp"
#include <fcntl.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "smbc/calibration/camera_model.hpp"

namespace {

using namespace smbc::test;

namespace fs = std::filesystem;
using Eigen::Vector2d;
using Eigen::Vector3d;
namespace cal = smbc::calibration;

const fs::path kSource = SMBC_SOURCE_DIR;
const fs::path kExe = SMBC_EXE;
const fs::path kLeft = kSource / ".." / "shared" / "data" / "calibration" / "opencv-left";
const fs::path kDoors = kSource / "datasets" / "scenarios" / "doors.yaml";
const fs::path kFloorTags = kSource / "datasets" / "calibration" / "floor.yaml";

std::string quote(const fs::path& p) { return smbc::test::quote(p.string()); }

// Bad input: exit 2, one error line containing every one of `words`, and `out` not written.
void expect_bad_input(const RunResult& r, const fs::path& out, const std::vector<std::string>& words) {
  EXPECT_EQ(r.exit_code, 2) << "stdout: " << r.out << "\nstderr: " << r.err;
  expect_one_error_line(r);
  for (const std::string& w : words) EXPECT_NE(r.err.find(w), std::string::npos) << "'" << w << "' not in: " << r.err;
  EXPECT_FALSE(fs::exists(out)) << out << " was written";
  // Nor a temporary left next to it.
  if (fs::is_directory(out.parent_path())) {
    for (const auto& e : fs::directory_iterator(out.parent_path())) {
      const std::string name = e.path().filename().string();
      EXPECT_NE(name.rfind(out.filename().string(), 0), 0u) << "leftover " << e.path();
    }
  }
}

// The number right after the first occurrence of `prefix` in `text`; NaN when absent.
double number_after(const std::string& text, const std::string& prefix) {
  const std::size_t at = text.find(prefix);
  if (at == std::string::npos) return std::numeric_limits<double>::quiet_NaN();
  const char* begin = text.c_str() + at + prefix.size();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  return end == begin ? std::numeric_limits<double>::quiet_NaN() : v;
}

bool is_png(const fs::path& p) {
  const std::string s = read_text(p);
  return s.size() > 8 && s.substr(0, 8) == std::string("\x89PNG\r\n\x1a\n", 8);
}

double angle_deg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle() * 180.0 / std::numbers::pi;
}

// Runs `smbc ARGS` with stderr (and stdin) on a pseudo-terminal, so that what draws only on a
// terminal draws, and stdout to /dev/null; returns everything the terminal received, or nothing when
// the machine has no pseudo-terminals to give.
std::optional<std::string> run_on_a_terminal(const std::vector<std::string>& args, int& exit_code) {
  std::vector<std::string> all = {kExe.string()};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;  // built before fork: the child only calls async-signal-safe functions
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  int master = -1;
  const pid_t pid = ::forkpty(&master, nullptr, nullptr, nullptr);
  if (pid < 0) {
    exit_code = -1;
    return std::nullopt;
  }
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) ::dup2(null, STDOUT_FILENO);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  std::string got;
  std::array<char, 4096> buf{};
  for (;;) {  // read() fails with EIO once the child has exited and the terminal is drained
    const ssize_t n = ::read(master, buf.data(), buf.size());
    if (n <= 0) break;
    got.append(buf.data(), static_cast<std::size_t>(n));
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ::close(master);
  exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return got;
}

std::string intrinsics_args(const fs::path& images, const fs::path& out, const std::string& extra = "") {
  return "calibrate intrinsics --images " + quote(images) + " --board chessboard:9x6:1.0 --out " + quote(out) +
         (extra.empty() ? "" : " " + extra);
}

// ---- 1. intrinsics on opencv-left ------------------------------------------------------------

class CalibrateIntrinsics : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::is_directory(kLeft) || !fs::is_regular_file(kLeft / "left01.jpg"))
      GTEST_SKIP() << "the OpenCV left chessboard set is not at " << kLeft.lexically_normal();
  }
  // The plumb_bob run with --report, shared by the tests below.
  static const RunResult& shared() {
    if (!result_) {
      dir_ = new TempDir;
      result_ = new RunResult(run(intrinsics_args(kLeft, out(), "--report " + quote(report()))));
    }
    return *result_;
  }
  static fs::path out() { return dir_->path() / "left.yaml"; }
  static fs::path report() { return dir_->path() / "report"; }
  static void TearDownTestSuite() {
    delete result_;
    result_ = nullptr;
    delete dir_;
    dir_ = nullptr;
  }

 private:
  static inline TempDir* dir_ = nullptr;
  static inline RunResult* result_ = nullptr;
};

TEST_F(CalibrateIntrinsics, OpenCvLeftMatchesThePublishedResult) {
  const RunResult& r = shared();
  ASSERT_EQ(r.exit_code, 0) << "stdout: " << r.out << "\nstderr: " << r.err;
  ASSERT_TRUE(fs::is_regular_file(out()));
  const cal::CalibrationFile f = cal::load_calibration_yaml(out());
  EXPECT_FALSE(f.camera_from_world.has_value()) << "intrinsics alone must not write a floor pose";
  const cal::Intrinsics& k = f.intrinsics;
  EXPECT_EQ(k.width, 640);
  EXPECT_EQ(k.height, 480);
  EXPECT_EQ(k.model, cal::DistortionModel::PlumbBob);
  EXPECT_EQ(k.distortion.size(), 5u);
  // OpenCV's test_calibration.py, recipe A of the data set's README.
  EXPECT_NEAR(k.fx, 532.81, 1.0);
  EXPECT_NEAR(k.fy, 532.93, 1.0);
  EXPECT_NEAR(k.cx, 342.50, 1.0);
  EXPECT_NEAR(k.cy, 233.89, 1.0);
  EXPECT_NEAR(f.avg_reprojection_error, 0.1963, 0.01);
}

TEST_F(CalibrateIntrinsics, StdoutReportsRmsAndPerViewErrors) {
  const RunResult& r = shared();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NEAR(number_after(r.out, "RMS reprojection error: "), 0.1963, 0.01) << r.out;
  EXPECT_NE(r.out.find("views: 13 with the board, 0 without"), std::string::npos) << r.out;
  const std::size_t per_view = r.out.find("per view (px):");
  ASSERT_NE(per_view, std::string::npos) << r.out;
  const std::string tail = r.out.substr(per_view);
  const std::vector<std::string> names = {"left01.jpg", "left02.jpg", "left03.jpg", "left04.jpg", "left05.jpg",
                                          "left06.jpg", "left07.jpg", "left08.jpg", "left09.jpg", "left11.jpg",
                                          "left12.jpg", "left13.jpg", "left14.jpg"};
  for (const std::string& n : names) {
    const double e = number_after(tail, "  " + n + " ");
    EXPECT_TRUE(e > 0.0 && e < 1.5) << n << ": " << e << "\n" << r.out;
  }
}

TEST_F(CalibrateIntrinsics, ReportFolderHasTextAndImages) {
  const RunResult& r = shared();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(fs::is_regular_file(report() / "report.txt"));
  const std::string txt = read_text(report() / "report.txt");
  EXPECT_NE(txt.find("RMS reprojection error"), std::string::npos) << txt;
  EXPECT_NE(txt.find("per view"), std::string::npos) << txt;
  for (const char* png : {"coverage.png", "undistorted.png"}) {
    ASSERT_TRUE(fs::is_regular_file(report() / png)) << png;
    EXPECT_TRUE(is_png(report() / png)) << png << " has no PNG signature";
    const cv::Mat img = cv::imread((report() / png).string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(img.empty()) << png;
    EXPECT_EQ(img.cols, 640) << png;
    EXPECT_EQ(img.rows, 480) << png;
  }
}

// report.json holds the numbers of report.txt unrounded (the text prints 4 decimals, its
// deviations of the distortion 6) and those of the calibration file (written with 16 digits).
TEST_F(CalibrateIntrinsics, ReportJsonHasTheNumbersOfTheTextAndTheCalibrationFile) {
  const RunResult& r = shared();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(fs::is_regular_file(report() / "report.json"));
  const nlohmann::json j = nlohmann::json::parse(read_text(report() / "report.json"));
  const std::string txt = read_text(report() / "report.txt");
  const cal::CalibrationFile f = cal::load_calibration_yaml(out());
  const cal::Intrinsics& k = f.intrinsics;

  EXPECT_EQ(j.at("board"), "chessboard:9x6:1.0");
  EXPECT_EQ(j.at("model"), "plumb_bob");
  EXPECT_EQ(j.at("image_width"), k.width);
  EXPECT_EQ(j.at("image_height"), k.height);
  EXPECT_EQ(j.at("views_with_board"), 13);
  EXPECT_TRUE(j.at("views_without_board").empty());
  EXPECT_NE(txt.find("views: 13 with the board, 0 without\n"), std::string::npos) << txt;

  const double rms = j.at("rms_px");
  EXPECT_NEAR(rms, number_after(txt, "RMS reprojection error: "), 0.5e-4 + 1e-12);
  EXPECT_NEAR(rms, f.avg_reprojection_error, 1e-12 * rms);

  // "fx F +- S  fy F +- S  cx F +- S  cy F +- S (px, 1 sigma)"
  const nlohmann::json& in = j.at("intrinsics");
  const nlohmann::json& sd = j.at("std_dev");
  double v[8] = {};
  const std::size_t at = txt.find("\nfx ");
  ASSERT_NE(at, std::string::npos) << txt;
  ASSERT_EQ(std::sscanf(txt.c_str() + at + 1, "fx %lf +- %lf  fy %lf +- %lf  cx %lf +- %lf  cy %lf +- %lf", &v[0],
                        &v[1], &v[2], &v[3], &v[4], &v[5], &v[6], &v[7]),
            8)
      << txt;
  const char* names[4] = {"fx", "fy", "cx", "cy"};
  const double file[4] = {k.fx, k.fy, k.cx, k.cy};
  for (int i = 0; i < 4; ++i) {
    const double value = in.at(names[i]), sigma = sd.at(names[i]);
    EXPECT_NEAR(value, v[2 * i], 0.5e-4 + 1e-9) << names[i];
    EXPECT_NEAR(value, file[i], 1e-12 * std::abs(file[i])) << names[i];
    EXPECT_NEAR(sigma, v[2 * i + 1], 0.5e-4 + 1e-9) << names[i];
    EXPECT_GT(sigma, 0.0) << names[i];
  }
  // "distortion: D +- S D +- S ..."
  ASSERT_EQ(in.at("distortion").size(), 5u);
  ASSERT_EQ(sd.at("distortion").size(), 5u);
  std::istringstream dist(txt.substr(txt.find("\ndistortion:") + 12));
  for (std::size_t i = 0; i < 5; ++i) {
    double d = 0, s = 0;
    std::string pm;
    ASSERT_TRUE(dist >> d >> pm >> s) << txt;
    EXPECT_EQ(pm, "+-");
    EXPECT_NEAR(in.at("distortion")[i].get<double>(), d, 0.5e-4 + 1e-12) << i;
    EXPECT_NEAR(in.at("distortion")[i].get<double>(), k.distortion[i], 1e-12) << i;
    EXPECT_NEAR(sd.at("distortion")[i].get<double>(), s, 0.5e-6 + 1e-12) << i;
  }

  // Per view: the text's names in its order, each error within the text's rounding.
  const nlohmann::json& per_view = j.at("per_view");
  ASSERT_EQ(per_view.size(), 13u);
  const std::string tail = txt.substr(txt.find("per view (px):"));
  std::vector<double> errors;
  for (const nlohmann::json& e : per_view) {
    const std::string name = e.at("name");
    const double err = e.at("error_px");
    errors.push_back(err);
    EXPECT_NEAR(err, number_after(tail, "\n  " + name + " "), 0.5e-4 + 1e-12) << name;
  }
  EXPECT_EQ(per_view.front().at("name"), "left01.jpg");
  EXPECT_EQ(per_view.back().at("name"), "left14.jpg");
  // The RMS over the views is the root of the mean squared per-view error (54 points each).
  double sum2 = 0.0;
  for (double e : errors) sum2 += e * e;
  EXPECT_NEAR(std::sqrt(sum2 / errors.size()), rms, 1e-6);
  EXPECT_TRUE(j.at("dropped").empty());
  EXPECT_TRUE(j.at("warnings").empty());
  EXPECT_EQ(j.at("calibration_file"), out().string());
  EXPECT_TRUE(j.at("camera_info_file").is_null());
}

// A view whose corners are warped by up to 2 px (a ripple no lens model fits) is dropped: both
// reports name it with its error; report.json also lists a missed view and the few-views warning.
TEST_F(CalibrateIntrinsics, ReportJsonNamesDroppedAndMissedViews) {
  TempDir d;
  const fs::path imgs = d.path() / "imgs";
  fs::create_directory(imgs);
  for (const char* n : {"left01.jpg", "left02.jpg", "left03.jpg", "left04.jpg", "left06.jpg", "left07.jpg"})
    fs::copy_file(kLeft / n, imgs / n);
  const cv::Mat src = cv::imread((kLeft / "left05.jpg").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(src.empty());
  cv::Mat mx(src.size(), CV_32F), my(src.size(), CV_32F);
  for (int y = 0; y < src.rows; ++y)
    for (int x = 0; x < src.cols; ++x) {
      mx.at<float>(y, x) = static_cast<float>(x + 2.0 * std::sin(2.0 * std::numbers::pi * y / 70.0));
      my.at<float>(y, x) = static_cast<float>(y + 2.0 * std::sin(2.0 * std::numbers::pi * x / 70.0));
    }
  cv::Mat rippled;
  cv::remap(src, rippled, mx, my, cv::INTER_CUBIC, cv::BORDER_REPLICATE);
  ASSERT_TRUE(cv::imwrite((imgs / "left05.png").string(), rippled));
  ASSERT_TRUE(cv::imwrite((imgs / "blank.png").string(), cv::Mat(src.size(), CV_8UC3, cv::Scalar::all(128))));
  const fs::path out = d.path() / "out.yaml", rep = d.path() / "rep";
  const RunResult r = run(intrinsics_args(imgs, out, "--report " + quote(rep)));
  ASSERT_EQ(r.exit_code, 0) << "stdout: " << r.out << "\nstderr: " << r.err;
  const nlohmann::json j = nlohmann::json::parse(read_text(rep / "report.json"));
  const std::string txt = read_text(rep / "report.txt");
  EXPECT_EQ(txt, r.out);
  EXPECT_EQ(j.at("views_with_board"), 7);
  EXPECT_EQ(j.at("views_without_board"), nlohmann::json::array({"blank.png"}));
  EXPECT_NE(txt.find("views: 7 with the board, 1 without (blank.png)"), std::string::npos) << txt;
  ASSERT_EQ(j.at("dropped").size(), 1u) << txt;
  EXPECT_EQ(j.at("dropped")[0].at("name"), "left05.png");
  const double err = j.at("dropped")[0].at("error_px");
  EXPECT_NEAR(err, number_after(txt, "dropped left05.png ("), 0.005 + 1e-9) << txt;
  EXPECT_GT(err, 0.5);
  EXPECT_EQ(j.at("per_view").size(), 6u);
  for (const nlohmann::json& v : j.at("per_view")) EXPECT_NE(v.at("name"), "left05.png");
  ASSERT_EQ(j.at("warnings").size(), 1u);
  EXPECT_NE(txt.find("warning: " + j.at("warnings")[0].get<std::string>()), std::string::npos) << txt;
}

// The report is one set: when one of its files cannot be replaced (a folder is in the way of
// report.json), none is written, and no temporary is left.
// Every output is checked before any view is read, and all are committed together: a --report or
// --camera-info that cannot be written leaves no camera.yaml either.
TEST_F(CalibrateIntrinsics, OutputsAreCheckedFirstAndWrittenAsOneSet) {
  TempDir d;
  const fs::path out = d.path() / "out.yaml", rep = d.path() / "rep";
  fs::create_directories(rep / "report.json");
  RunResult r = run(intrinsics_args(kLeft, out, "--report " + quote(rep)));
  expect_bad_input(r, out, {"--report", "report.json", "in the way"});
  EXPECT_EQ(entries(rep), std::vector<std::string>{"report.json"});
  EXPECT_TRUE(entries(rep / "report.json").empty());

  r = run(intrinsics_args(kLeft, out, "--camera-info " + quote(d.path() / "none" / "info.yaml")));
  expect_bad_input(r, out, {"--camera-info", "none", "does not exist"});
  write_text(d.path() / "file", "x");
  r = run(intrinsics_args(kLeft, out, "--report " + quote(d.path() / "file" / "rep")));
  expect_bad_input(r, out, {"--report", "is not a folder"});
  r = run(intrinsics_args(kLeft, d.path() / "none" / "out.yaml"));
  expect_bad_input(r, d.path() / "none" / "out.yaml", {"--out", "does not exist"});
  EXPECT_EQ(entries(d.path()), (std::vector<std::string>{"file", "rep"}));
}

// The left set as a video (MJPG, one view per frame): the same views, named by frame; the progress
// line is drawn on a terminal only.
TEST_F(CalibrateIntrinsics, VideoOfTheViewsWithAProgressLineOnATerminal) {
  TempDir d;
  const fs::path video = d.path() / "left.avi";
  {
    cv::VideoWriter w(video.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 5.0,
                      cv::Size(640, 480));
    if (!w.isOpened())
      w.open(video.string(), cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 5.0,
             cv::Size(640, 480));
    ASSERT_TRUE(w.isOpened()) << "no MJPG writer";
    for (int i = 1; i <= 14; ++i) {
      if (i == 10) continue;  // upstream has no left10
      const cv::Mat img =
          cv::imread((kLeft / ((i < 10 ? "left0" : "left") + std::to_string(i) + ".jpg")).string(), cv::IMREAD_COLOR);
      ASSERT_FALSE(img.empty());
      w.write(img);
    }
  }
  const fs::path out = d.path() / "out.yaml";
  const std::string args =
      "calibrate intrinsics --video " + quote(video) + " --every 1 --board chessboard:9x6:1.0 --out ";
  const RunResult r = run(args + quote(out));
  ASSERT_EQ(r.exit_code, 0) << "stdout: " << r.out << "\nstderr: " << r.err;
  EXPECT_TRUE(r.err.empty()) << "a progress line on a pipe: " << r.err;
  EXPECT_NE(r.out.find("views: 13 with the board, 0 without"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\n  frame 0 "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\n  frame 12 "), std::string::npos) << r.out;
  const cal::CalibrationFile f = cal::load_calibration_yaml(out);
  EXPECT_NEAR(f.intrinsics.fx, 532.81, 3.0);  // JPEG twice over: about the stills' result

  // On a terminal, with --every 2 (frames 0, 2, ..., 12 used), the progress line counts all 13 frames.
  const fs::path out2 = d.path() / "out2.yaml";
  int code = -1;
  const std::optional<std::string> terminal =
      run_on_a_terminal({"calibrate", "intrinsics", "--video", video.string(), "--every", "2", "--board",
                         "chessboard:9x6:1.0", "--out", out2.string()},
                        code);
  if (!terminal) GTEST_SKIP() << "no pseudo-terminal (forkpty failed): the progress line is not checked";
  const std::string& tty = *terminal;
  ASSERT_EQ(code, 0) << tty;
  EXPECT_NE(tty.find("calibrate left.avi: "), std::string::npos) << tty;
  EXPECT_NE(tty.find("/13 frames ("), std::string::npos) << tty;
  EXPECT_NE(tty.find(" left"), std::string::npos) << tty;
  EXPECT_NE(tty.find("13/13 frames (100 %)"), std::string::npos) << tty;
  EXPECT_TRUE(fs::is_regular_file(out2));
}

// The live path: the left set played by a GStreamer pipeline at 30 fps (each view for three
// frames, so that the board is still in it), read as --camera: views are kept when still and new.
TEST_F(CalibrateIntrinsics, LiveSourceThroughAGStreamerPipeline) {
  TempDir d;
  int n = 0;
  for (int i = 1; i <= 14; ++i) {
    if (i == 10) continue;  // upstream has no left10
    const fs::path view = kLeft / ((i < 10 ? "left0" : "left") + std::to_string(i) + ".jpg");
    for (int repeat = 0; repeat < 3; ++repeat) {
      char name[32];
      std::snprintf(name, sizeof name, "view_%03d.jpg", n++);
      fs::create_symlink(view, d.path() / name);
    }
  }
  const std::string pipeline = "multifilesrc location=" + (d.path() / "view_%03d.jpg").string() +
                               " index=0 stop-index=" + std::to_string(n - 1) +
                               " caps=image/jpeg,framerate=30/1 ! jpegdec ! videoconvert ! video/x-raw,format=BGR ! "
                               "appsink sync=true";
  const fs::path out = d.path() / "live.yaml";
  const RunResult r = run("calibrate intrinsics --camera " + quote(pipeline) +
                          " --views 8 --board chessboard:9x6:1.0 --out " + quote(out));
  ASSERT_EQ(r.exit_code, 0) << "stdout: " << r.out << "\nstderr: " << r.err;
  EXPECT_NE(r.err.find("view 8/8 captured"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("views: 8 with the board, 0 without"), std::string::npos) << r.out;
  const cal::CalibrationFile f = cal::load_calibration_yaml(out);
  EXPECT_NEAR(f.intrinsics.fx, 532.81, 10.0);  // 8 of the 13 views
}

TEST_F(CalibrateIntrinsics, RationalModelWritesEightCoefficients) {
  TempDir d;
  const fs::path out = d.path() / "rational.yaml";
  const RunResult r = run(intrinsics_args(kLeft, out, "--model rational"));
  ASSERT_EQ(r.exit_code, 0) << "stdout: " << r.out << "\nstderr: " << r.err;
  const cal::CalibrationFile f = cal::load_calibration_yaml(out);
  EXPECT_EQ(f.intrinsics.model, cal::DistortionModel::Rational);
  EXPECT_EQ(f.intrinsics.distortion.size(), 8u);
  EXPECT_FALSE(f.camera_from_world.has_value());
  // More parameters fit at least about as well; the focal length stays near the plumb_bob one.
  EXPECT_GT(f.avg_reprojection_error, 0.0);
  EXPECT_LT(f.avg_reprojection_error, 0.25);
  EXPECT_NEAR(f.intrinsics.fx, 532.8, 10.0);
  EXPECT_NEAR(f.intrinsics.fy, 532.9, 10.0);
}

TEST_F(CalibrateIntrinsics, CameraInfoExportMatchesTheCalibrationFile) {
  TempDir d;
  const fs::path out = d.path() / "camera.yaml", info = d.path() / "camera_info.yaml";
  const RunResult r = run(intrinsics_args(kLeft, out, "--camera-info " + quote(info)));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const cal::Intrinsics ros = cal::load_camera_info(info);
  const cal::CalibrationFile f = cal::load_calibration_yaml(out);
  EXPECT_NEAR(ros.fx, f.intrinsics.fx, 1e-9);
  EXPECT_NEAR(ros.cy, f.intrinsics.cy, 1e-9);
  ASSERT_EQ(ros.distortion.size(), f.intrinsics.distortion.size());
  for (std::size_t i = 0; i < ros.distortion.size(); ++i) EXPECT_NEAR(ros.distortion[i], f.intrinsics.distortion[i], 1e-12);
}

// ---- 2. intrinsics on bad input --------------------------------------------------------------

TEST(CalibrateIntrinsicsBadInput, NoBoardInAnyImage) {
  TempDir d;
  const fs::path imgs = d.path() / "blank";
  fs::create_directory(imgs);
  for (int i = 0; i < 4; ++i)
    ASSERT_TRUE(cv::imwrite((imgs / ("blank" + std::to_string(i) + ".png")).string(),
                            cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(40 * i + 60))));
  const fs::path out = d.path() / "out.yaml";
  expect_bad_input(run(intrinsics_args(imgs, out)), out, {"no view", "chessboard:9x6:1.0"});
}

TEST(CalibrateIntrinsicsBadInput, TooFewViews) {
  if (!fs::is_regular_file(kLeft / "left01.jpg")) GTEST_SKIP() << "the OpenCV left chessboard set is not at " << kLeft;
  TempDir d;
  const fs::path imgs = d.path() / "three";
  fs::create_directory(imgs);
  for (const char* n : {"left01.jpg", "left03.jpg", "left05.jpg"}) fs::copy_file(kLeft / n, imgs / n);
  const fs::path out = d.path() / "out.yaml";
  expect_bad_input(run(intrinsics_args(imgs, out)), out, {"3 views", "at least 5"});
}

TEST(CalibrateIntrinsicsBadInput, MixedImageSizes) {
  TempDir d;
  const fs::path imgs = d.path() / "mixed";
  fs::create_directory(imgs);
  ASSERT_TRUE(cv::imwrite((imgs / "a.png").string(), cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(128))));
  ASSERT_TRUE(cv::imwrite((imgs / "b.png").string(), cv::Mat(240, 320, CV_8UC3, cv::Scalar::all(128))));
  const fs::path out = d.path() / "out.yaml";
  expect_bad_input(run(intrinsics_args(imgs, out)), out, {"different sizes", "b.png", "320x240", "640x480"});
}

TEST(CalibrateIntrinsicsBadInput, UnreadableImage) {
  TempDir d;
  const fs::path imgs = d.path() / "garbage";
  fs::create_directory(imgs);
  ASSERT_TRUE(cv::imwrite((imgs / "a.png").string(), cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(128))));
  write_text(imgs / "b.png", "this is not a PNG at all \x01\x02\x03 garbage bytes");
  const fs::path out = d.path() / "out.yaml";
  expect_bad_input(run(intrinsics_args(imgs, out)), out, {"b.png", "not a readable image"});
}

TEST(CalibrateIntrinsicsBadInput, MissingFolder) {
  TempDir d;
  const fs::path out = d.path() / "out.yaml";
  expect_bad_input(run(intrinsics_args(d.path() / "no_such_folder", out)), out,
                   {"--images", "Directory does not exist", "no_such_folder"});
}

TEST(CalibrateIntrinsicsBadInput, BadBoardString) {
  TempDir d;
  const fs::path out = d.path() / "out.yaml";
  const RunResult r = run("calibrate intrinsics --images " + quote(kSource) + " --board chessboard:9by6:1.0 --out " +
                          quote(out));
  expect_bad_input(r, out, {"--board", "9by6"});
}

TEST(CalibrateIntrinsicsBadInput, TwoSourcesAtOnce) {
  TempDir d;
  const fs::path imgs = d.path() / "imgs";
  fs::create_directory(imgs);
  write_text(d.path() / "v.mp4", "");  // it exists: the count, not the file, is what is wrong
  const fs::path out = d.path() / "out.yaml";
  const RunResult r = run(intrinsics_args(imgs, out, "--video " + quote(d.path() / "v.mp4")));
  expect_bad_input(r, out, {"Exactly 1 option", "--images", "--video", "2 were given"});
}

TEST(CalibrateIntrinsicsBadInput, NoSource) {
  TempDir d;
  const fs::path out = d.path() / "out.yaml";
  expect_bad_input(run("calibrate intrinsics --board chessboard:9x6:1.0 --out " + quote(out)), out,
                   {"Exactly 1 option", "--images", "--video", "--camera"});
}

TEST(CalibrateIntrinsicsBadInput, MissingVideo) {
  TempDir d;
  const fs::path out = d.path() / "out.yaml";
  const RunResult r = run("calibrate intrinsics --video " + quote(d.path() / "no_such.mp4") +
                          " --board chessboard:9x6:1.0 --out " + quote(out));
  expect_bad_input(r, out, {"--video", "File does not exist", "no_such.mp4"});
}

TEST(CalibrateIntrinsicsBadInput, NegativeCameraIndex) {
  TempDir d;
  const fs::path out = d.path() / "out.yaml";
  expect_bad_input(run("calibrate intrinsics --camera -1 --board chessboard:9x6:1.0 --out " + quote(out)), out,
                   {"--camera", "-1"});
}

TEST(CalibrateIntrinsicsBadInput, UnknownLensModel) {
  TempDir d;
  const fs::path imgs = d.path() / "imgs";
  fs::create_directory(imgs);
  const fs::path out = d.path() / "out.yaml";
  expect_bad_input(run(intrinsics_args(imgs, out, "--model pinhole")), out, {"--model", "pinhole", "fisheye"});
}

// ---- 3. floor on a synthetic doors frame -----------------------------------------------------

// One PNG frame of the doors scenario, rendered once for the floor and check tests (the folder is
// removed at exit).
const fs::path& doors() {
  static const std::unique_ptr<TempDir> dir = std::make_unique<TempDir>();
  static const fs::path p = dir->path() / "doors";
  static const RunResult r = run("synth " + quote(kDoors) + " --out " + quote(p) + " --duration 0.05 --format png");
  EXPECT_EQ(r.exit_code, 0) << "synth failed\nstdout: " << r.out << "\nstderr: " << r.err;
  return p;
}
fs::path frame() { return doors() / "frames" / "frame_000000.png"; }
fs::path truth() { return doors() / "camera.yaml"; }

std::string floor_args(const fs::path& image, const fs::path& calib, const std::string& source, const fs::path& out) {
  return "calibrate floor --image " + quote(image) + " --calib " + quote(calib) + " " + source + " --out " + quote(out);
}

TEST(CalibrateFloor, FromFloorTagsRecoversTheTrueCamera) {
  ASSERT_TRUE(fs::is_regular_file(frame()));
  ASSERT_TRUE(fs::is_regular_file(truth()));
  TempDir d;
  const fs::path out = d.path() / "floor.yaml";
  const RunResult r = run(floor_args(frame(), truth(), "--floor-tags " + quote(kFloorTags), out));
  ASSERT_EQ(r.exit_code, 0) << "stdout: " << r.out << "\nstderr: " << r.err;
  const cal::CameraModel want = cal::load_camera_yaml(truth());
  const cal::CameraModel got = cal::load_camera_yaml(out);
  EXPECT_EQ(got.intrinsics().width, want.intrinsics().width);
  EXPECT_EQ(got.intrinsics().height, want.intrinsics().height);
  EXPECT_DOUBLE_EQ(got.intrinsics().fx, want.intrinsics().fx);
  const double moved_mm = 1000.0 * (got.position() - want.position()).norm();
  EXPECT_LT(moved_mm, 3.0) << "camera at " << got.position().transpose() << ", truth " << want.position().transpose();
  EXPECT_LT(angle_deg(got.camera_from_world().linear(), want.camera_from_world().linear()), 0.1);
  // stdout: the floor error in mm (a few mm at most on a clean synthetic frame), all 6 tags used.
  const double rms_mm = number_after(r.out, "on the floor ");
  EXPECT_TRUE(rms_mm >= 0.0 && rms_mm < 5.0) << r.out;
  EXPECT_NE(r.out.find(" mm RMS"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("floor pose from 24 points"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("tags not seen"), std::string::npos) << r.out;
}

TEST(CalibrateFloor, FromPointPairsRecoversTheTrueCamera) {
  ASSERT_TRUE(fs::is_regular_file(truth()));
  const cal::CameraModel want = cal::load_camera_yaml(truth());
  TempDir d;
  // Floor points spread over the arena, projected (with the lens distortion) by the true camera.
  std::ostringstream yaml;
  yaml << std::setprecision(17) << "points:\n";
  int n = 0;
  for (double x : {0.6, 1.8, 3.0, 4.2, 5.4}) {
    for (double y : {0.7, 2.0, 3.3}) {
      const auto px = want.project(Vector3d(x, y, 0.0));
      ASSERT_TRUE(px.has_value());
      ASSERT_TRUE(px->x() >= 0 && px->x() < want.intrinsics().width && px->y() >= 0 && px->y() < want.intrinsics().height)
          << "(" << x << ", " << y << ") -> " << px->transpose();
      yaml << "  - {pixel: [" << px->x() << ", " << px->y() << "], floor: [" << x << ", " << y << "]}\n";
      ++n;
    }
  }
  ASSERT_GE(n, 6);
  write_text(d.path() / "pairs.yaml", yaml.str());
  const fs::path out = d.path() / "floor.yaml";
  const RunResult r = run(floor_args(frame(), truth(), "--points " + quote(d.path() / "pairs.yaml"), out));
  ASSERT_EQ(r.exit_code, 0) << "stdout: " << r.out << "\nstderr: " << r.err;
  const cal::CameraModel got = cal::load_camera_yaml(out);
  EXPECT_LT(1000.0 * (got.position() - want.position()).norm(), 1.0)
      << "camera at " << got.position().transpose() << ", truth " << want.position().transpose();
  EXPECT_LT(angle_deg(got.camera_from_world().linear(), want.camera_from_world().linear()), 0.01);
  EXPECT_NE(r.out.find("floor pose from " + std::to_string(n) + " points"), std::string::npos) << r.out;
  EXPECT_LT(number_after(r.out, "on the floor "), 0.5) << r.out;
}

// Point pairs need no image: --image and --camera may both be left out.
TEST(CalibrateFloor, FromPointPairsWithoutAnImage) {
  ASSERT_TRUE(fs::is_regular_file(truth()));
  const cal::CameraModel want = cal::load_camera_yaml(truth());
  TempDir d;
  std::ostringstream yaml;
  yaml << std::setprecision(17) << "points:\n";
  for (const auto& [x, y] :
       std::vector<std::pair<double, double>>{{0.6, 0.7}, {5.4, 0.7}, {5.4, 3.3}, {0.6, 3.3}, {3.0, 2.0}}) {
    const auto px = want.project(Vector3d(x, y, 0.0));
    ASSERT_TRUE(px.has_value());
    yaml << "  - {pixel: [" << px->x() << ", " << px->y() << "], floor: [" << x << ", " << y << "]}\n";
  }
  write_text(d.path() / "pairs.yaml", yaml.str());
  const fs::path out = d.path() / "floor.yaml";
  const RunResult r = run("calibrate floor --calib " + quote(truth()) + " --points " + quote(d.path() / "pairs.yaml") +
                          " --out " + quote(out));
  ASSERT_EQ(r.exit_code, 0) << "stdout: " << r.out << "\nstderr: " << r.err;
  EXPECT_LT(1000.0 * (cal::load_camera_yaml(out).position() - want.position()).norm(), 1.0);
}

// ---- 4. floor on bad input -------------------------------------------------------------------

TEST(CalibrateFloorBadInput, BothFloorTagsAndPoints) {
  TempDir d;
  write_text(d.path() / "pairs.yaml", "points: []\n");
  const fs::path out = d.path() / "out.yaml";
  expect_bad_input(
      run(floor_args(frame(), truth(),
                     "--floor-tags " + quote(kFloorTags) + " --points " + quote(d.path() / "pairs.yaml"), out)),
      out, {"Exactly 1 option", "--floor-tags", "--points", "2 were given"});
}

TEST(CalibrateFloorBadInput, NeitherFloorTagsNorPoints) {
  TempDir d;
  const fs::path out = d.path() / "out.yaml";
  expect_bad_input(run(floor_args(frame(), truth(), "", out)), out, {"Exactly 1 option", "--floor-tags", "--points"});
}

TEST(CalibrateFloorBadInput, FloorTagsWithoutAnImage) {
  TempDir d;
  const fs::path out = d.path() / "out.yaml";
  expect_bad_input(
      run("calibrate floor --calib " + quote(truth()) + " --floor-tags " + quote(kFloorTags) + " --out " + quote(out)),
      out, {"exactly one of", "--image", "--camera"});
}

TEST(CalibrateFloorBadInput, BothImageAndCamera) {
  TempDir d;
  const fs::path out = d.path() / "out.yaml";
  expect_bad_input(run(floor_args(frame(), truth(), "--camera 0 --floor-tags " + quote(kFloorTags), out)), out,
                   {"at most 1", "--image", "--camera"});
}

TEST(CalibrateFloorBadInput, MissingImage) {
  TempDir d;
  const fs::path out = d.path() / "out.yaml";
  expect_bad_input(run(floor_args(d.path() / "no_such.png", truth(), "--floor-tags " + quote(kFloorTags), out)), out,
                   {"--image", "File does not exist", "no_such.png"});
}

TEST(CalibrateFloorBadInput, FloorTagsNotSeen) {
  TempDir d;
  std::string yaml = "family: tag36h11\ntags:\n";
  for (int id = 500; id <= 505; ++id)
    yaml += "  - {id: " + std::to_string(id) + ", x: " + std::to_string(0.3 + 0.9 * (id - 500)) +
            ", y: 0.3, yaw_deg: 90, size: 0.15}\n";
  write_text(d.path() / "absent.yaml", yaml);
  const fs::path out = d.path() / "floor.yaml";
  expect_bad_input(run(floor_args(frame(), truth(), "--floor-tags " + quote(d.path() / "absent.yaml"), out)), out,
                   {"none of the floor tags", "absent.yaml"});
}

TEST(CalibrateFloorBadInput, ImageOfTheWrongSize) {
  TempDir d;
  const cv::Mat img = cv::imread(frame().string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  cv::Mat half;
  cv::resize(img, half, cv::Size(img.cols / 2, img.rows / 2));
  ASSERT_TRUE(cv::imwrite((d.path() / "half.png").string(), half));
  const fs::path out = d.path() / "floor.yaml";
  const std::string half_size = std::to_string(half.cols) + "x" + std::to_string(half.rows);
  const std::string full_size = std::to_string(img.cols) + "x" + std::to_string(img.rows);
  expect_bad_input(run(floor_args(d.path() / "half.png", truth(), "--floor-tags " + quote(kFloorTags), out)), out,
                   {half_size, full_size});
}

TEST(CalibrateFloorBadInput, FloorTagsWithAnUnknownKey) {
  TempDir d;
  write_text(d.path() / "floor.yaml", read_text(kFloorTags) + "colour: red\n");
  const fs::path out = d.path() / "out.yaml";
  expect_bad_input(run(floor_args(frame(), truth(), "--floor-tags " + quote(d.path() / "floor.yaml"), out)), out,
                   {"colour", "unknown key"});
}

TEST(CalibrateFloorBadInput, FewerThanFourPointPairs) {
  TempDir d;
  write_text(d.path() / "pairs.yaml",
             "points:\n"
             "  - {pixel: [100, 100], floor: [0.5, 3.5]}\n"
             "  - {pixel: [1100, 100], floor: [5.5, 3.5]}\n"
             "  - {pixel: [640, 600], floor: [3.0, 0.5]}\n");
  const fs::path out = d.path() / "out.yaml";
  expect_bad_input(run(floor_args(frame(), truth(), "--points " + quote(d.path() / "pairs.yaml"), out)), out,
                   {"at least 4 points", "got 3"});
}

TEST(CalibrateFloorBadInput, MissingCalibFile) {
  TempDir d;
  const fs::path out = d.path() / "out.yaml";
  expect_bad_input(run(floor_args(frame(), d.path() / "no_such_camera.yaml", "--floor-tags " + quote(kFloorTags), out)),
                   out, {"--calib", "File does not exist", "no_such_camera.yaml"});
}

TEST(CalibrateFloorBadInput, CalibFileWithoutIntrinsics) {
  TempDir d;
  write_text(d.path() / "pose_only.yaml",
             "%YAML:1.0\n---\n"
             "camera_from_world_rotation: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
             "   data: [ 1., 0., 0., 0., -1., 0., 0., 0., -1. ]\n"
             "camera_from_world_translation: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n"
             "   data: [ -3., 2., 2.6 ]\n");
  const fs::path out = d.path() / "out.yaml";
  expect_bad_input(run(floor_args(frame(), d.path() / "pose_only.yaml", "--floor-tags " + quote(kFloorTags), out)), out,
                   {"pose_only.yaml", "image_width", "is required"});
}

// ---- 5. check --------------------------------------------------------------------------------

std::string check_args(const fs::path& calib) {
  return "calibrate check --calib " + quote(calib) + " --image " + quote(frame()) + " --floor-tags " + quote(kFloorTags);
}

TEST(CalibrateCheck, TheTrueCalibrationHolds) {
  const RunResult r = run(check_args(truth()));
  ASSERT_EQ(r.exit_code, 0) << "stdout: " << r.out << "\nstderr: " << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_EQ(r.out.rfind("calibration holds", 0), 0u) << r.out;
  const double mm = number_after(r.out, "floor error ");
  EXPECT_TRUE(mm >= 0.0 && mm < 5.0) << r.out;
  EXPECT_NE(r.out.find(" mm RMS"), std::string::npos) << r.out;
}

// A tolerance that is not a positive number is bad input (it used to read as "the camera has moved",
// exit 1).
TEST(CalibrateCheck, AToleranceThatIsNotPositiveIsBadInput) {
  for (const char* t : {"-1", "0", "nan", "five"}) {
    const RunResult r = run(check_args(truth()) + " --tolerance-mm " + t);
    EXPECT_EQ(r.exit_code, 2) << t << "\nstdout: " << r.out << "\nstderr: " << r.err;
    expect_one_error_line(r);
    EXPECT_NE(r.err.find("--tolerance-mm"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(t), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

TEST(CalibrateCheck, ExactlyOneOfImageAndCamera) {
  const RunResult none = run("calibrate check --calib " + quote(truth()) + " --floor-tags " + quote(kFloorTags));
  EXPECT_EQ(none.exit_code, 2) << none.err;
  expect_one_error_line(none);
  EXPECT_NE(none.err.find("Exactly 1 option from [--image,--camera]"), std::string::npos) << none.err;
  const RunResult both = run(check_args(truth()) + " --camera 0");
  EXPECT_EQ(both.exit_code, 2) << both.err;
  expect_one_error_line(both);
  EXPECT_NE(both.err.find("--image,--camera"), std::string::npos) << both.err;
}

TEST(CalibrateCheck, AMovedCameraFails) {
  TempDir d;
  const cal::CameraModel want = cal::load_camera_yaml(truth());
  Eigen::Isometry3d T = want.camera_from_world();
  // The camera looks straight down (R = diag(1, -1, -1)): t.x + 0.03 moves its centre 3 cm along
  // floor -x, so every back-projected floor point is off by 30 mm.
  T.translation().x() += 0.03;
  const fs::path moved = d.path() / "moved.yaml";
  cal::save_camera_yaml(cal::CameraModel(want.intrinsics(), T), moved);
  const RunResult r = run(check_args(moved));
  EXPECT_EQ(r.exit_code, 1) << "stdout: " << r.out << "\nstderr: " << r.err;
  expect_one_error_line(r);
  EXPECT_EQ(r.out.rfind("the camera has moved", 0), 0u) << r.out;
  const double mm = number_after(r.out, "floor error ");
  EXPECT_TRUE(mm > 20.0 && mm < 40.0) << r.out;
  EXPECT_NE(r.out.find(" mm RMS"), std::string::npos) << r.out;
  // The re-fit says how far it moved: about 30 mm.
  const double refit_mm = number_after(r.out, "the camera is ");
  EXPECT_NEAR(refit_mm, 30.0, 5.0) << r.out;
}

}  // namespace
