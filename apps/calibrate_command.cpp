#include "calibrate_command.hpp"

#include "arguments.hpp"
#include "video_arguments.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <memory>
#include <optional>
#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "smbc/core/input_error.hpp"
#include "smbc/core/atomic_file.hpp"
#include "smbc/core/input_file.hpp"
#include "smbc/core/progress.hpp"
#include "smbc/calibration/floor_pose.hpp"
#include "smbc/calibration/intrinsics.hpp"
#include "smbc/calibration/tag_family.hpp"
#include "smbc/calibration/tag_detector.hpp"
#include "smbc/calibration/view_selection.hpp"

namespace smbc::apps {

using core::AtomicFile;
using core::make_output_dir;

namespace fs = std::filesystem;

namespace {

struct Source {
  std::string images, video, image;
  CameraArgs camera;
};

bool is_image(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e == ".png" || e == ".jpg" || e == ".jpeg" || e == ".bmp" || e == ".tif" || e == ".tiff" || e == ".pgm";
}

// Checked as a file and on its header's size before it is decoded (core/input_file.hpp).
cv::Mat read_image(const fs::path& p, const char* arg) {
  std::string bytes;
  try {
    bytes = core::read_input_file(p, core::kMaxImageFileBytes);
  } catch (const core::InputError& e) {
    core::fail_argument(arg, "'" + p.string() + "': " + e.problem());
  }
  const core::ImageSize header = core::image_header_size(bytes);
  if (const auto big = core::image_size_problem(header.width, header.height))
    core::fail_argument(arg, "'" + p.string() + "' " + *big);
  cv::Mat img;
  try {
    img = cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8U, bytes.data()), cv::IMREAD_COLOR);
  } catch (const cv::Exception&) {
    img.release();
  }
  if (img.empty()) core::fail_argument(arg, "'" + p.string() + "' is not a readable image");
  if (const auto big = core::image_size_problem(img.cols, img.rows)) core::fail_argument(arg, "'" + p.string() + "' " + *big);
  return img;
}

// One frame from a live source (a device's first frames are dropped: auto exposure settles).
cv::Mat grab(const CameraArgs& camera) {
  const auto source = open_camera(camera);
  io::Frame f;
  cv::Mat last;
  for (int i = 0; i < (source->spec().kind == io::SourceKind::Device ? 10 : 1) && source->read(f); ++i) last = f.image;
  return last;
}

// ---- intrinsics ------------------------------------------------------------------------------

struct IntrinsicsOptions {
  Source src;
  std::string board, out, model = "plumb_bob", report, camera_info;
  int every = 15;     // video: one frame in `every`
  int views = 20;     // camera: views to collect
  bool show = false;  // camera: a window with the detection and the coverage so far
};

// report.json: the numbers of report.txt, unrounded, for scripts (the 1-sigma deviations read 0 for
// fisheye, where OpenCV gives none, as in the text).
nlohmann::ordered_json report_json(const IntrinsicsOptions& o, const calibration::IntrinsicsResult& r, std::size_t seen,
                                   const std::vector<std::string>& missed, const std::vector<std::string>& warnings) {
  const calibration::Intrinsics& k = r.intrinsics;
  nlohmann::ordered_json j;
  j["board"] = o.board;
  j["model"] = std::string(calibration::kDistortionModelNames.name(k.model));
  j["image_width"] = k.width;
  j["image_height"] = k.height;
  j["views_with_board"] = seen;
  j["views_without_board"] = missed;
  j["rms_px"] = r.rms;
  j["intrinsics"] = {{"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy}, {"distortion", k.distortion}};
  j["std_dev"] = {
      {"fx", r.std_fx}, {"fy", r.std_fy}, {"cx", r.std_cx}, {"cy", r.std_cy}, {"distortion", r.std_distortion}};
  j["per_view"] = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < r.used.size(); ++i)
    j["per_view"].push_back({{"name", r.used[i]}, {"error_px", r.view_errors[i]}});
  j["dropped"] = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < r.dropped_names.size(); ++i)
    j["dropped"].push_back({{"name", r.dropped_names[i]}, {"error_px", r.dropped_errors[i]}});
  j["warnings"] = warnings;
  j["calibration_file"] = o.out;
  j["camera_info_file"] = o.camera_info.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(o.camera_info);
  return j;
}

const std::vector<std::string> kReportFiles = {"report.txt", "report.json", "coverage.png", "undistorted.png"};

void run_intrinsics(const IntrinsicsOptions& o) {
  // --images / --video / --camera (exactly one), --model: checked by CLI11. Every output can be
  // written, checked before any view is read: they are committed together at the end.
  core::check_output_file(o.out, "--out");
  if (!o.camera_info.empty()) core::check_output_file(o.camera_info, "--camera-info");
  if (!o.report.empty()) core::check_output_dir(o.report, kReportFiles, "--report");
  calibration::BoardSpec board;
  try {
    board = calibration::parse_board(o.board);
  } catch (const std::invalid_argument& e) {
    core::fail_argument("--board", e.what());
  }
  calibration::IntrinsicsParams params;
  params.model = calibration::kDistortionModelNames.parse(o.model).value();

  std::vector<calibration::BoardView> views;
  std::vector<std::string> missed;
  cv::Size size;
  cv::Mat first;
  auto add = [&](const cv::Mat& img, const std::string& name) {
    if (size.area() == 0) {
      size = img.size();
      first = img.clone();
    } else if (img.size() != size) {
      core::fail_input("images of different sizes: '" + name + "' is " + std::to_string(img.cols) + "x" +
                       std::to_string(img.rows) + ", the first was " + std::to_string(size.width) + "x" +
                       std::to_string(size.height));
    }
    calibration::BoardView v;
    if (calibration::detect_board(img, board, v)) {
      v.name = name;
      views.push_back(std::move(v));
    } else {
      missed.push_back(name);
    }
  };
  if (!o.src.images.empty()) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(o.src.images))
      if (e.is_regular_file() && is_image(e.path())) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    if (files.empty()) core::fail_argument("--images", "no images in '" + o.src.images + "'");
    for (const auto& f : files) {
      add(read_image(f, "--images"), f.filename().string());
    }
  } else if (!o.src.video.empty()) {
    io::FrameSource video(io::parse_source(o.src.video, "--video"), {}, "--video");
    // The container's frame count is an estimate (0 when unknown: no progress line then).
    const std::uint64_t count = video.frame_count();
    std::optional<core::Progress> progress;
    if (count > 0) progress.emplace("calibrate " + fs::path(o.src.video).filename().string(), count, "frames");
    io::Frame f;
    for (int i = 0; video.read(f); ++i) {
      if (i % o.every == 0) add(f.image, "frame " + std::to_string(i));
      if (progress) progress->update(static_cast<std::size_t>(i) + 1);
    }
  } else {
    // A live camera: the library's selector keeps a view when the board is still and has moved since
    // the last kept one.
    const auto source = open_camera(o.src.camera);
    calibration::ViewSelectionParams selection;
    selection.views = o.views;
    calibration::ViewSelector selector(selection);
    io::Frame frame;
    for (int i = 0; !selector.done() && source->read(frame); ++i) {
      const cv::Mat& f = frame.image;
      calibration::BoardView v;
      const bool seen = calibration::detect_board(f, board, v);
      if (o.show) {
        // The live frame over the coverage so far, the board's points in green when seen.
        cv::Mat shown;
        cv::addWeighted(f, 0.6, views.empty() ? cv::Mat::zeros(f.size(), f.type()) : calibration::coverage_image(views, f.size()),
                        0.4, 0.0, shown);
        for (const auto& p : v.image_points) cv::circle(shown, p, 3, cv::Scalar(0, 255, 0), cv::FILLED);
        cv::putText(shown, std::to_string(views.size()) + "/" + std::to_string(o.views) + " views (Esc: stop)",
                    cv::Point(10, 30), cv::FONT_HERSHEY_SIMPLEX, 0.8, cv::Scalar(255, 255, 255), 2);
        cv::imshow("smbc calibrate", shown);
        if (cv::waitKey(1) == 27) break;
      }
      if (!seen) {
        selector.missed();
        continue;
      }
      if (selector.offer(v, f.cols)) {
        v.name = "frame " + std::to_string(i);
        if (size.area() == 0) {
          size = f.size();
          first = f.clone();
        }
        views.push_back(std::move(v));
        std::cerr << "view " << views.size() << "/" << o.views << " captured\n";
      }
    }
  }
  if (views.empty()) core::fail_input("the board (" + o.board + ") was found in no view");

  calibration::IntrinsicsResult r;
  try {
    r = calibration::calibrate_intrinsics(views, size, params);
  } catch (const std::exception& e) {  // too few views, inconsistent views: the input's fault
    core::fail_input(e.what());
  }

  const std::string few_views = "fewer than 10 views; the standard deviations above say how far to trust it";
  std::vector<std::string> warnings;  // report.json's; the text says the same in its own places
  if (r.intrinsics.model == calibration::DistortionModel::Fisheye)
    warnings.push_back("OpenCV's fisheye calibration gives no standard deviations: they read 0");
  if (r.used.size() < 10) warnings.push_back(few_views);

  std::ostringstream rep;
  rep << std::fixed << std::setprecision(4);
  rep << "views: " << views.size() << " with the board, " << missed.size() << " without";
  if (!missed.empty()) {
    rep << " (";
    for (std::size_t i = 0; i < missed.size(); ++i) rep << (i ? ", " : "") << missed[i];
    rep << ")";
  }
  rep << "\nused: " << r.used.size() << ", dropped for their error: " << r.dropped.size();
  for (const auto& d : r.dropped) rep << "\n  dropped " << d;
  rep << "\nRMS reprojection error: " << r.rms << " px\n";
  const auto& k = r.intrinsics;
  rep << "fx " << k.fx << " +- " << r.std_fx << "  fy " << k.fy << " +- " << r.std_fy << "  cx " << k.cx << " +- "
      << r.std_cx << "  cy " << k.cy << " +- " << r.std_cy << " (px, 1 sigma"
      << (k.model == calibration::DistortionModel::Fisheye ? "; OpenCV's fisheye calibration gives none: 0" : "")
      << ")\ndistortion:";
  for (std::size_t i = 0; i < k.distortion.size(); ++i)
    rep << " " << k.distortion[i] << (i < r.std_distortion.size() ? " +- " + std::to_string(r.std_distortion[i]) : "");
  rep << "\nper view (px):";
  for (std::size_t i = 0; i < r.used.size(); ++i) rep << "\n  " << r.used[i] << " " << r.view_errors[i];
  if (r.used.size() < 10) rep << "\nwarning: " << few_views;
  rep << "\nwrote " << o.out << (o.camera_info.empty() ? "" : " and " + o.camera_info) << "\n";
  // The set appears whole or not at all: every file is written, then all are committed together.
  std::vector<std::unique_ptr<AtomicFile>> files;
  auto add_file = [&](const fs::path& path, const std::string& bytes) {
    files.push_back(std::make_unique<AtomicFile>(path));
    files.back()->stream().write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  };
  add_file(o.out, calibration::calibration_yaml_text({r.intrinsics, std::nullopt, r.rms}));
  if (!o.camera_info.empty()) add_file(o.camera_info, calibration::camera_info_text(r.intrinsics));
  if (!o.report.empty()) {
    make_output_dir(o.report, "--report");
    auto png = [](const cv::Mat& img) {
      std::vector<uchar> buf;
      cv::imencode(".png", img, buf);
      return std::string(buf.begin(), buf.end());
    };
    const fs::path dir = o.report;
    add_file(dir / kReportFiles[0], rep.str());
    add_file(dir / kReportFiles[1], report_json(o, r, views.size(), missed, warnings).dump(2) + "\n");
    add_file(dir / kReportFiles[2], png(calibration::coverage_image(views, size)));
    add_file(dir / kReportFiles[3], png(calibration::undistortion_preview(first, r)));
  }
  std::vector<AtomicFile*> all;
  for (auto& f : files) all.push_back(f.get());
  AtomicFile::commit_all(all);
  std::cout << rep.str();
}

// ---- floor and check -------------------------------------------------------------------------

struct FloorOptions {
  Source src;
  std::string calib, floor_tags, points, out;
  double tolerance_mm = 5.0;
};

calibration::CalibrationFile read_calibration(const std::string& file) {
  try {
    return calibration::load_calibration_yaml(file);
  } catch (const std::runtime_error& e) {
    core::fail_input(e.what());
  }
}

// The floor image, which must be of the calibration's size. CLI11 allows at most one of --image,
// --camera (check: exactly one); floor with --points needs neither, so "none" is checked here.
cv::Mat floor_image(const Source& s, const calibration::Intrinsics& k, const std::string& calib) {
  if (s.image.empty() && s.camera.source.empty()) core::fail_input("give exactly one of --image, --camera");
  cv::Mat img = !s.camera.source.empty() ? grab(s.camera) : read_image(s.image, "--image");
  if (img.cols != k.width || img.rows != k.height)
    core::fail_input("the image is " + std::to_string(img.cols) + "x" + std::to_string(img.rows) + " but " + calib +
                     " is for " + std::to_string(k.width) + "x" + std::to_string(k.height));
  return img;
}

// A fit whose failure is the input's fault (too few points, all on a line).
template <class Fit>
calibration::FloorFit fit_or_usage(Fit&& fit) {
  try {
    return fit();
  } catch (const std::runtime_error& e) {
    core::fail_input(e.what());
  }
}

// Correspondences from the floor tags seen in the image; names the listed tags not seen.
std::vector<calibration::FloorCorrespondence> from_floor_tags(const cv::Mat& img, const std::string& file,
                                                              std::vector<int>& missing) {
  calibration::FloorTags tags;
  try {
    tags = calibration::load_floor_tags(file);
  } catch (const std::runtime_error& e) {
    core::fail_input(e.what());
  }
  calibration::TagDetectorParams p;
  p.family = tags.family;
  p.quad_decimate = 1.0;
  std::vector<calibration::TagDetection> dets;
  try {
    dets = calibration::TagDetector(p).detect(img);
  } catch (const std::invalid_argument& e) {
    core::fail_input(file + ": " + e.what());
  }
  std::vector<calibration::FloorCorrespondence> out;
  for (const auto& t : tags.tags) {
    const auto d = std::find_if(dets.begin(), dets.end(), [&](const auto& x) { return x.id == t.id; });
    if (d == dets.end()) {
      missing.push_back(t.id);
      continue;
    }
    const auto c = calibration::tag_corners(t.centre, t.yaw, t.size, 0.0);
    for (int k = 0; k < 4; ++k) out.push_back({d->corners[k], c[k]});
  }
  if (out.empty()) core::fail_input("none of the floor tags listed in " + file + " was seen in the image");
  return out;
}

std::string ids(const std::vector<int>& v) {
  std::string s;
  for (int i : v) s += (s.empty() ? "" : ", ") + std::to_string(i);
  return s;
}

void run_floor(const FloorOptions& o) {
  core::check_output_file(o.out, "--out");
  const calibration::CalibrationFile cal = read_calibration(o.calib);
  std::vector<calibration::FloorCorrespondence> pts;
  std::vector<int> missing;
  if (!o.points.empty()) {
    try {
      pts = calibration::load_point_pairs(o.points);
    } catch (const std::runtime_error& e) {
      core::fail_input(e.what());
    }
  } else {
    pts = from_floor_tags(floor_image(o.src, cal.intrinsics, o.calib), o.floor_tags, missing);
  }
  const calibration::FloorFit fit = fit_or_usage([&] { return calibration::solve_floor_pose(cal.intrinsics, pts); });
  calibration::save_calibration_yaml({cal.intrinsics, fit.camera_from_world, cal.avg_reprojection_error}, o.out);
  const calibration::CameraModel cam(cal.intrinsics, fit.camera_from_world);
  const Eigen::Vector3d c = cam.position();
  std::cout << std::fixed << std::setprecision(2) << "floor pose from " << fit.points << " points"
            << (missing.empty() ? "" : " (tags not seen: " + ids(missing) + ")") << "\nreprojection " << fit.rms_px
            << " px RMS; on the floor " << fit.rms_mm << " mm RMS, " << fit.max_mm << " mm at most\ncamera at ("
            << c.x() << ", " << c.y() << ", " << c.z() << ") m\nwrote " << o.out << "\n";
}

void run_check(const FloorOptions& o) {
  calibration::CameraModel cam = [&] {
    try {
      return calibration::load_camera_yaml(o.calib);
    } catch (const std::runtime_error& e) {
      core::fail_input(e.what());
    }
  }();
  std::vector<int> missing;
  const auto pts = from_floor_tags(floor_image(o.src, cam.intrinsics(), o.calib), o.floor_tags, missing);
  const auto now = fit_or_usage([&] { return calibration::evaluate_floor_pose(cam, pts); });
  const auto refit = fit_or_usage([&] { return calibration::solve_floor_pose(cam.intrinsics(), pts); });
  const Eigen::Vector3d moved = calibration::CameraModel(cam.intrinsics(), refit.camera_from_world).position() - cam.position();
  const double turned = Eigen::AngleAxisd(cam.camera_from_world().linear().transpose() * refit.camera_from_world.linear()).angle() * 180.0 / M_PI;
  const bool ok = now.rms_mm <= o.tolerance_mm;
  std::cout << std::fixed << std::setprecision(1) << (ok ? "calibration holds" : "the camera has moved") << ": floor error "
            << now.rms_mm << " mm RMS, " << now.max_mm << " mm at most (tolerance " << o.tolerance_mm << " mm) over "
            << now.points << " points" << (missing.empty() ? "" : " (tags not seen: " + ids(missing) + ")")
            << "\nre-fitted: the camera is " << 1000.0 * moved.norm() << " mm and " << std::setprecision(2) << turned
            << " deg from the saved pose\n";
  if (!ok) throw std::runtime_error("calibration check failed: recalibrate the floor (smbc calibrate floor)");
}

}  // namespace

void add_calibrate_command(CLI::App& app) {
  CLI::App* cal = app.add_subcommand("calibrate", "Camera calibration: intrinsics, the floor pose, and a check");
  cal->require_subcommand(1);
  const std::string boards =
      "chessboard:COLSxROWS:SQUARE_M | charuco:COLSxROWS:SQUARE_M:MARKER_M:DICT | "
      "tag-grid:COLSxROWS:TAG_M:SPACING_M[:FAMILY[:FIRST_ID]]";
  const std::vector<std::string> models = calibration::kDistortionModelNames.all();

  auto io = std::make_shared<IntrinsicsOptions>();
  CLI::App* in = cal->add_subcommand("intrinsics", "Intrinsics and lens distortion from views of a board");
  CLI::Option_group* in_src = in->add_option_group("source", "Where the views come from");
  in_src->add_option("--images", io->src.images, "Folder of images")->check(CLI::ExistingDirectory);
  in_src->add_option("--video", io->src.video, "Video file")->check(CLI::ExistingFile);
  add_camera_options(in, in_src, io->src.camera, "Live source (views are captured when the board is still and new)");
  in_src->require_option(1);
  in->add_option("--board", io->board, boards)->required();
  in->add_option("--out", io->out, "Calibration file to write (OpenCV YAML)")->required();
  in->add_option("--model", io->model, "Lens model")->check(CLI::IsMember(models))->capture_default_str();
  in->add_option("--report", io->report, "Folder for report.txt, report.json, coverage.png, undistorted.png");
  in->add_option("--every", io->every, "Video: use one frame in N")->check(CLI::PositiveNumber)->capture_default_str();
  in->add_option("--views", io->views, "Camera: views to capture")->capture_default_str();
  in->add_flag("--show", io->show, "Camera: a window with the detection and the coverage so far");
  in->add_option("--camera-info", io->camera_info, "Also write the intrinsics as ROS camera_info YAML");
  in->callback([io] { run_intrinsics(*io); });

  auto fo = std::make_shared<FloorOptions>();
  CLI::App* fl = cal->add_subcommand("floor", "The camera's pose over the floor from floor tags or point pairs");
  CLI::Option_group* fl_img = fl->add_option_group("image", "The floor image (needed with --floor-tags)");
  fl_img->add_option("--image", fo->src.image, "Image of the floor")->check(CLI::ExistingFile);
  add_camera_options(fl, fl_img, fo->src.camera, "Live source");
  fl_img->require_option(0, 1);  // --points needs no image
  fl->add_option("--calib", fo->calib, "Calibration file with the intrinsics")->required()->check(CLI::ExistingFile);
  CLI::Option_group* fl_src = fl->add_option_group("correspondences", "Where the floor points come from");
  fl_src->add_option("--floor-tags", fo->floor_tags, "floor.yaml: tags on the floor (id, x, y, yaw_deg, size)")
      ->check(CLI::ExistingFile);
  fl_src->add_option("--points", fo->points, "Pixel/floor point pairs (YAML), instead of tags")
      ->check(CLI::ExistingFile);
  fl_src->require_option(1);
  fl->add_option("--out", fo->out, "Calibration file to write")->required();
  fl->callback([fo] { run_floor(*fo); });

  auto co = std::make_shared<FloorOptions>();
  CLI::App* ck = cal->add_subcommand("check", "Says, in millimetres on the floor, whether the camera has moved");
  ck->add_option("--calib", co->calib, "Saved calibration file")->required()->check(CLI::ExistingFile);
  CLI::Option_group* ck_img = ck->add_option_group("image", "The floor image");
  ck_img->add_option("--image", co->src.image, "Image of the floor")->check(CLI::ExistingFile);
  add_camera_options(ck, ck_img, co->src.camera, "Live source");
  ck_img->require_option(1);
  ck->add_option("--floor-tags", co->floor_tags, "floor.yaml")->required()->check(CLI::ExistingFile);
  ck->add_option("--tolerance-mm", co->tolerance_mm, "Largest RMS floor error that still passes")
      ->check(positive_number())
      ->capture_default_str();
  ck->callback([co] { run_check(*co); });
}

}  // namespace smbc::apps
