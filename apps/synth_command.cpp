#include "synth_command.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <regex>
#include <sstream>
#include <yaml-cpp/yaml.h>

#include "arguments.hpp"
#include "camera_loop.hpp"
#include "frame_sink.hpp"
#include "interrupt.hpp"
#include "video_arguments.hpp"
#include "smbc/calibration/tag_family.hpp"
#include "smbc/calibration/tag_page.hpp"
#include "smbc/core/atomic_file.hpp"
#include "smbc/core/format.hpp"
#include "smbc/core/input_error.hpp"
#include "smbc/core/progress.hpp"
#include "smbc/sim/frame_clock.hpp"
#include "smbc/sim/renderer.hpp"
#include "smbc/sim/simulation.hpp"
#include "smbc/sim/visibility.hpp"
#include "smbc/vision/pipeline_config.hpp"

namespace smbc::apps {

using core::AtomicFile;
using core::make_output_dir;

namespace fs = std::filesystem;

namespace {

// At most this many frames from one synth run (about 55 min at 30 fps; as PNG at 720p some
// 150 GB), checked before the first.
constexpr std::uint64_t kMaxFrames = 100000;

struct SynthOptions {
  std::string scenario;
  std::string out;
  double fps = 30.0;
  std::string size;
  std::string format = "mp4";
  std::string controller;
  double duration = 0.0;
};

// The scenario file again, with the files it names (maps, floor_tags, camera.file) made relative
// to the output folder, so that the copy beside the frames still loads.
std::string relocated_scenario(const fs::path& file, const fs::path& out_dir) {
  YAML::Node root = YAML::LoadFile(file.string());
  const fs::path from = fs::absolute(file).parent_path(), to = fs::absolute(out_dir);
  auto absolute = [&](YAML::Node n) {
    if (n && n.IsScalar() && fs::path(n.Scalar()).is_relative())
      n = (from / n.Scalar()).lexically_normal().lexically_relative(to.lexically_normal()).string();
  };
  if (root["maps"] && root["maps"].IsSequence())
    for (std::size_t i = 0; i < root["maps"].size(); ++i) absolute(root["maps"][i]);
  absolute(root["floor_tags"]);
  if (root["camera"] && root["camera"].IsMap()) absolute(root["camera"]["file"]);
  YAML::Emitter out;
  out << root;
  return "# " + file.filename().string() + " as smbc synth ran it; its file names are relative to this folder\n" +
         out.c_str() + "\n";
}

// The options' ranges are CLI11's (add_synth_commands).
void run_synth(const SynthOptions& o) {
  sim::Scenario sc = sim::load_scenario(o.scenario);
  apply_controller_arg(sc, o.controller);
  if (o.duration > 0.0) {
    sc.duration = o.duration;
    if (sc.duration < sc.dt || sc.duration / sc.dt > sim::kMaxTicks + 0.5)
      core::fail_argument("--duration", "must be from dt (" + core::format_number(sc.dt) + " s) to " +
                                            core::format_number(sim::kMaxTicks) + " ticks of it, got " +
                                            core::format_number(o.duration) + " s");
  }
  sim::validate_scenario(sc);
  const sim::FrameClock clock{o.fps, sc.dt, sc.duration};
  if (sim::frame_count(clock) > kMaxFrames)
    core::fail_argument("--fps", "a synth run is at most " + std::to_string(kMaxFrames) + " frames (--fps x --duration); " +
                                     core::format_number(sc.duration) + " s at " + core::format_number(o.fps) +
                                     " fps is " + std::to_string(sim::frame_count(clock)) + " (see --duration)");
  const std::optional<cv::Size> size = o.size.empty() ? std::nullopt : std::optional<cv::Size>(parse_size(o.size));
  const calibration::CameraModel camera = sim::scenario_camera(sc, size);
  const sim::Renderer renderer(camera, sc.render);
  if (const auto problem = sim::camera_coverage_problem(sc, camera))
    std::cerr << "smbc: warning: " << sc.source << ": " << *problem
              << "; groundtruth.csv's visible column says which tags are in view\n";

  const fs::path dir(o.out);
  std::vector<std::string> targets{"groundtruth.csv", "scenario.yaml", "robots.yaml", "camera.yaml"};
  if (o.format == "mp4") targets.push_back(core::file_name_of(sc.name) + ".mp4");  // frames/ is a folder
  core::check_output_targets(dir, targets);
  make_output_dir(dir);
  InterruptGuard guard;
  const cv::Size image(camera.intrinsics().width, camera.intrinsics().height);
  FrameSink frames(dir, core::file_name_of(sc.name), o.format, o.fps, image);
  AtomicFile gt(dir / "groundtruth.csv");
  // The pose and corners are at t_pose, the middle of the frame's exposure [t - exposure, t]: what a
  // blurred frame shows. visible: the fraction of the tag in the image and not hidden.
  gt.stream() << std::setprecision(10)
              << "frame,t,robot,tag_id,x,y,yaw,c0_u,c0_v,c1_u,c1_v,c2_u,c2_v,c3_u,c3_v,t_pose,visible\n";

  sim::Simulation simulation(sc);
  std::vector<sim::RobotState> states(sc.robots.size());
  for (std::size_t i = 0; i < sc.robots.size(); ++i) {
    states[i].radius = sc.robots[i].config.body_radius;
    states[i].look = sc.robots[i].look;
  }
  std::uint64_t frame = 0;
  {
    core::Progress progress("synth " + sc.name, sim::frame_count(clock), "frames");
    progress.update(0);
    // The frames due before the next tick, from the plants carried forward (sim/frame_clock.hpp).
    auto render_due = [&] {
      while (true) {
        const double tf = sim::frame_time(frame, clock.fps);
        if (!sim::frame_due(clock, tf, simulation.time())) return;
        sim::carry_forward(simulation, tf - simulation.time(), states);
        frames.write(renderer.render(sc.world, tf, states, frame), frame);
        const double t_pose = tf - sc.render.exposure / 2.0;
        for (std::size_t i = 0; i < states.size(); ++i) {
          sim::RobotState at_mid = states[i];
          at_mid.pose = sim::carried_pose(simulation.robots()[i], t_pose - simulation.time());
          const auto c = renderer.tag_corners_px(at_mid);
          const auto& p = at_mid.pose;
          gt.stream() << frame << ',' << tf << ',' << i << ',' << states[i].look.tag.id << ',' << p.x << ',' << p.y
                      << ',' << p.yaw;
          for (const auto& q : c) gt.stream() << ',' << q.x() << ',' << q.y();
          gt.stream() << ',' << t_pose << ',' << sim::tag_visible_fraction(camera, sc.world, tf, states, i) << '\n';
        }
        progress.update(++frame);
      }
    };
    render_due();
    // Ends when every robot has stopped, at the duration, or at SIGINT or SIGTERM after the tick in
    // progress and its frames: the outputs are then written for the frames made.
    while (!InterruptGuard::signal() && simulation.step()) render_due();
  }  // ~Progress clears its line before anything is printed
  const int signal = InterruptGuard::signal();  // read once: what is written says the same

  AtomicFile camera_file(dir / "camera.yaml");
  camera_file.stream() << calibration::calibration_yaml_text({camera.intrinsics(), camera.camera_from_world()});
  AtomicFile world(dir / "scenario.yaml");
  world.stream() << relocated_scenario(o.scenario, dir);
  AtomicFile robots(dir / "robots.yaml");
  // The obstacle colours the pipeline needs to run on these frames (smbc run), unless the
  // scenario's vision: map gives its own (checked first: it is written as it is). A world whose
  // obstacles the camera cannot tell from the floor gets no classes: robots.yaml must be given some.
  YAML::Node vision(YAML::NodeType::Map);
  if (sc.vision) {
    vision::PipelineParams checked;
    vision::read_pipeline_params(sc.vision, "vision", sc.source, checked);
    vision = YAML::Clone(sc.vision);
  }
  if (!vision["obstacles"] || !vision["obstacles"]["classes"]) try {
      vision["obstacles"]["classes"] = vision::colour_classes_yaml(world_colour_classes(sc.world));
    } catch (const core::InputError&) {
    }
  robots.stream() << sim::robots_yaml(sc, vision);
  AtomicFile::commit_all({&gt, &world, &robots, &camera_file});
  frames.commit();
  std::cout << sc.name << ": " << frame << " frames of " << image.width << "x" << image.height << " at " << o.fps
            << " fps" << (signal ? ", interrupted at t = " + core::format_number(simulation.time()) + " s" : "")
            << " -> " << frames.target().string() << "\n";
  if (signal) throw Interrupted(signal);
}

struct TagsOptions {
  std::string family = "tag36h11";
  std::string ids = "0-9";
  double size_mm = 80.0;
  int dpi = 300;
  std::string out;
};

// --ids: ranges and lists such as "0-9" or "1,4,7"; on bad syntax, what has been read so far and
// the problem in `problem`. Whether the family has the ids is for run_tags, which knows the family.
std::vector<int> parse_ids(const std::string& s, std::string& problem) {
  std::vector<int> ids;
  std::stringstream ss(s);
  std::string part;
  std::smatch m;
  while (std::getline(ss, part, ',')) {
    if (std::regex_match(part, m, std::regex(R"((\d{1,6})-(\d{1,6}))"))) {
      const int a = std::stoi(m[1]), b = std::stoi(m[2]);
      if (b < a) {
        problem = "range '" + part + "' runs backwards";
        return ids;
      }
      for (int i = a; i <= b; ++i) ids.push_back(i);
    } else if (std::regex_match(part, std::regex(R"(\d{1,6})"))) {
      ids.push_back(std::stoi(part));
    } else {
      problem = "expected ids like 0-9 or 1,4,7, got '" + part + "'";
      return ids;
    }
  }
  if (ids.empty()) problem = "no ids given";
  std::vector<int> sorted = ids;
  std::sort(sorted.begin(), sorted.end());
  if (const auto twice = std::adjacent_find(sorted.begin(), sorted.end()); twice != sorted.end())
    problem = "id " + std::to_string(*twice) + " is given twice";
  return ids;
}

// One PNG per id (calibration/tag_page.hpp draws the page), all written or none.
void run_tags(const TagsOptions& o) {
  std::string problem;
  const std::vector<int> ids = parse_ids(o.ids, problem);
  if (!problem.empty()) core::fail_argument("--ids", problem);  // add_synth_commands checked it already
  int codes = 0;
  try {
    codes = calibration::tag_family_size(o.family);  // a family of tag_families(): --family checked it
  } catch (const std::invalid_argument& e) {
    core::fail_argument("--family", e.what());
  }
  for (int id : ids)
    if (id >= codes)
      core::fail_argument("--ids",
                          o.family + " has ids 0.." + std::to_string(codes - 1) + ", got " + std::to_string(id));
  // Every page of a family has one size: checked once, before any is drawn.
  const cv::Size2d page = calibration::tag_page_size({o.family, ids.front(), o.size_mm, o.dpi});
  if (page.area() > calibration::kMaxTagPagePixels)
    core::fail_argument("--size-mm", "a page of " + core::format_number(o.size_mm) + " mm at --dpi " +
                                         std::to_string(o.dpi) + " is " + core::format_number(page.width, 7) + " x " +
                                         core::format_number(page.height, 7) + " px; at most " +
                                         core::format_number(calibration::kMaxTagPagePixels) +
                                         " px are drawn (a smaller --size-mm or --dpi)");
  std::vector<std::string> names;
  for (int id : ids) {
    std::ostringstream name;
    name << o.family << "_" << std::setw(5) << std::setfill('0') << id << ".png";
    names.push_back(name.str());
  }
  core::check_output_targets(o.out, names);
  make_output_dir(o.out);
  std::vector<std::unique_ptr<AtomicFile>> files;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const int id = ids[i];
    const cv::Mat page = calibration::tag_page({o.family, id, o.size_mm, o.dpi});
    std::vector<uchar> png;
    if (!cv::imencode(".png", page, png))
      throw std::runtime_error("cannot encode the page of tag " + std::to_string(id));
    files.push_back(std::make_unique<AtomicFile>(fs::path(o.out) / names[i]));
    files.back()->stream().write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  }
  std::vector<AtomicFile*> all;
  for (auto& f : files) all.push_back(f.get());
  AtomicFile::commit_all(all);
  std::cout << ids.size() << " " << o.family << " tags of " << o.size_mm << " mm at " << o.dpi << " dpi -> " << o.out
            << "\n";
}

}  // namespace

void add_synth_commands(CLI::App& app) {
  auto o = std::make_shared<SynthOptions>();
  CLI::App* sub = app.add_subcommand("synth", "Render a scenario as an overhead camera sees it, with ground truth");
  add_scenario_argument(sub, "scenario", o->scenario, "Scenario YAML file");
  sub->add_option("--out", o->out, "Output folder")->required();
  sub->add_option("--fps", o->fps, "Frames per second")->capture_default_str()->check(number_in(0.0, 240.0, true));
  sub->add_option("--size", o->size, "Image size WIDTHxHEIGHT (default: the scenario's camera)")
      ->check(parsed_by([](const std::string& s, std::string& problem) { parse_size(s, problem); }, "WIDTHxHEIGHT"));
  sub->add_option("--format", o->format, "mp4: one video file; png: one PNG per frame")
      ->capture_default_str()
      ->check(CLI::IsMember({"mp4", "png"}));
  add_controller_option(sub, o->controller);
  sub->add_option("--duration", o->duration, "Seconds to render (default: the scenario's duration)")
      ->check(number_at_least(0.0));
  sub->callback([o] { run_synth(*o); });

  auto t = std::make_shared<TagsOptions>();
  CLI::App* tags = app.add_subcommand("tags", "Write printable AprilTag images");
  tags->add_option("--family", t->family, "libapriltag family")
      ->capture_default_str()
      ->check(CLI::IsMember(calibration::tag_families()));
  tags->add_option("--ids", t->ids, "Ids: ranges and lists, e.g. 0-9 or 1,4,7")
      ->capture_default_str()
      ->check(parsed_by([](const std::string& s, std::string& problem) { parse_ids(s, problem); }, "IDS"));
  tags->add_option("--size-mm", t->size_mm, "Printed edge of the tag's square (black border for tag36h11), mm")
      ->capture_default_str()
      ->check(number_in(0.0, 2000.0, true));
  tags->add_option("--dpi", t->dpi, "Printer resolution the image is made for")
      ->capture_default_str()
      ->check(CLI::Range(50, 2400));
  tags->add_option("--out", t->out, "Output folder")->required();
  tags->callback([t] { run_tags(*t); });
}

}  // namespace smbc::apps
