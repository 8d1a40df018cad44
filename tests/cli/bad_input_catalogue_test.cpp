// The bad-input catalogue: every subcommand given bad arguments and bad files, one case each.
// Each case asserts the README's contract: exit 2, one line on stderr ("smbc: error: ..."), which
// names the file and the key or the argument, and the case's folder (where its outputs would go)
// unchanged: no file written, none removed, none changed.
//
// The command line runs in a forked child (smbc::apps::run_cli), not a new process: starting the
// executable costs about 0.3 s of dynamic linking, which 150 cases would pay 150 times.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "cli.hpp"
#include "test_support.hpp"

namespace smbc::test {
namespace {

const fs::path kSource = SMBC_SOURCE_DIR;
const std::string kSample = (kSource / "datasets" / "samples" / "doors").string();

struct Case {
  std::string name;
  std::vector<std::string> args;                            // {d}: the case's folder; {sample}: the sample
  // Written in {d} first; "fifo:NAME" makes a FIFO, "NAME/" a folder.
  std::vector<std::pair<std::string, std::string>> files;
  std::vector<std::string> says;                            // each in the error line, after substitution
};

std::string substitute(std::string s, const fs::path& d) {
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"{d}", d.string()}, {"{sample}", kSample}}) {
    for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
      s.replace(at, from.size(), to);
  }
  return s;
}

// Every entry under dir: its relative path and its bytes ("<folder>", "<fifo>" for those).
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> all;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = fs::relative(e.path(), dir).string();
    if (e.is_directory())
      all[rel] = "<folder>";
    else if (e.is_fifo())
      all[rel] = "<fifo>";
    else
      all[rel] = read_text(e.path());
  }
  return all;
}

struct Outcome {
  int exit_code = -1;  // -1: killed by a signal (the signal in `signal`)
  int signal = 0;
  std::string err;
};

Outcome run_in_child(const std::vector<std::string>& args, const fs::path& err_file) {
  std::vector<std::string> words = {"smbc"};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int err = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    const int null = ::open("/dev/null", O_RDWR);
    ::dup2(err, STDERR_FILENO);
    ::dup2(null, STDOUT_FILENO);
    ::dup2(null, STDIN_FILENO);
    ::alarm(60);  // a case that does not end is a failure, not a hung suite
    const int code = smbc::apps::run_cli(static_cast<int>(words.size()), argv.data());
    std::cout.flush();
    std::cerr.flush();
    std::fflush(nullptr);
    ::_exit(code);
  }
  Outcome o;
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFEXITED(status)) o.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) o.signal = WTERMSIG(status);
  o.err = read_text(err_file);
  return o;
}

// ---- the cases --------------------------------------------------------------------------------

const std::string kArena = "arena: {xmin: 0, ymin: 0, xmax: 4, ymax: 4}\n";
const std::string kRobot = "robots:\n  - {name: a, start: {x: 0.5, y: 0.5, yaw_deg: 0}, goal: {x: 3, y: 3}}\n";
// A scenario with `extra` keys.
std::string scenario(const std::string& extra) { return kArena + extra + kRobot; }
const std::string kMapYaml = "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n";
const std::string kPgm = "P5\n4 4\n255\n" + std::string(16, '\xff');
// A scenario whose robot has the tag `tag`.
std::string tagged(const std::string& tag) {
  return kArena + "robots:\n  - {name: a, start: {x: 0.5, y: 0.5, yaw_deg: 0}, goal: {x: 3, y: 3}, tag: " + tag + "}\n";
}

// sim on one scenario file s.yaml holding `text`.
Case sim_file(std::string name, const std::string& text, std::vector<std::string> says,
              std::vector<std::pair<std::string, std::string>> more = {}) {
  more.insert(more.begin(), {"s.yaml", text});
  says.insert(says.begin(), "s.yaml");
  return {std::move(name), {"sim", "{d}/s.yaml", "--out", "{d}/out"}, std::move(more), std::move(says)};
}

// sim on a scenario whose map is m.yaml holding `map_yaml` (m.pgm a 4x4 free image).
Case map_file(std::string name, const std::string& map_yaml, std::vector<std::string> says,
              std::vector<std::pair<std::string, std::string>> more = {}) {
  more.insert(more.begin(), {{"s.yaml", scenario("maps: [m.yaml]\n")}, {"m.yaml", map_yaml}, {"m.pgm", kPgm}});
  says.insert(says.begin(), {"s.yaml", "'maps[0]'", "m.yaml"});
  return {std::move(name), {"sim", "{d}/s.yaml", "--out", "{d}/out"}, std::move(more), std::move(says)};
}

Case sim_args(std::string name, std::vector<std::string> extra, std::vector<std::string> says) {
  std::vector<std::string> args = {"sim", "{d}/s.yaml", "--out", "{d}/out"};
  args.insert(args.end(), extra.begin(), extra.end());
  return {std::move(name), std::move(args), {{"s.yaml", scenario("")}}, std::move(says)};
}

std::vector<std::string> run_base() {
  return {"run", "--video", "{sample}/doors.mp4", "--calib", "{sample}/camera.yaml", "--config",
          "{sample}/robots.yaml", "--out", "{d}/out", "--no-window", "--no-overlay"};
}
// run_base() with the arguments at the given places replaced, and `extra` after them.
std::vector<std::string> run_base_with(const std::vector<std::pair<std::size_t, std::string>>& replaced,
                                       const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = run_base();
  for (const auto& [at, value] : replaced) args.at(at) = value;
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}
Case run_args(std::string name, std::vector<std::string> extra, std::vector<std::string> says,
              std::vector<std::pair<std::string, std::string>> files = {}) {
  return {std::move(name), run_base_with({}, extra), std::move(files), std::move(says)};
}
// run with the config r.yaml holding `text`.
Case run_config(std::string name, const std::string& text, std::vector<std::string> says) {
  says.insert(says.begin(), "r.yaml");
  return {std::move(name), run_base_with({{6, "{d}/r.yaml"}}), {{"r.yaml", text}}, std::move(says)};
}
// run with the video v.mp4 holding `bytes`.
Case run_video(std::string name, const std::string& bytes, std::vector<std::string> says) {
  return {std::move(name), run_base_with({{2, "{d}/v.mp4"}}), {{"v.mp4", bytes}}, std::move(says)};
}

std::vector<std::string> tags_args(std::vector<std::string> extra) {
  std::vector<std::string> args = {"tags", "--out", "{d}/out"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

std::vector<std::string> synth_args(std::vector<std::string> extra) {
  std::vector<std::string> args = {"synth", "{d}/s.yaml", "--out", "{d}/out"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

std::vector<std::string> intrinsics_args(std::vector<std::string> extra) {
  std::vector<std::string> args = {"calibrate", "intrinsics", "--board", "chessboard:9x6:0.025", "--out", "{d}/cam.yaml"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

const std::string kIntrinsicsOnly =
    "%YAML:1.0\n---\nimage_width: 1280\nimage_height: 720\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n"
    "   dt: d\n   data: [ 537., 0., 639.5, 0., 537., 359.5, 0., 0., 1. ]\n"
    "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [ 0., 0., 0., 0., 0. ]\n";

// A one-row BARN map and its path length: the start and goal are free (the world has no walls).
const std::string kBarnMap = "type octile\nheight 1\nwidth 3\nmap\n@..\n";
std::vector<std::pair<std::string, std::string>> barn_files() {
  return {{"maps/barn_000.map", kBarnMap}, {"paths/path_lengths.csv", "world,n,len\n0,2,10.0\n"}};
}
Case bench(std::string name, std::vector<std::string> extra, std::vector<std::pair<std::string, std::string>> files,
           std::vector<std::string> says) {
  std::vector<std::string> args = {"bench", "barn", "--out", "{d}/out"};
  if (std::find(extra.begin(), extra.end(), "--maps") == extra.end()) extra.insert(extra.begin(), {"--maps", "{d}/maps"});
  args.insert(args.end(), extra.begin(), extra.end());
  return {std::move(name), std::move(args), std::move(files), std::move(says)};
}

std::vector<Case> catalogue() {
  std::vector<Case> c = {
      // ---- the command line as a whole
      {"NoArguments", {}, {}, {"a subcommand is required", "sim", "--help"}},
      {"UnknownSubcommand", {"frobnicate"}, {}, {"unknown subcommand 'frobnicate'", "synth", "--help"}},
      {"UnknownOption", {"--frobnicate"}, {}, {"unknown option '--frobnicate'", "the subcommands of smbc are"}},
      {"SimWithoutScenario", {"sim"}, {}, {"scenario", "required"}},
      {"SimUnknownOption", {"sim", "{d}/s.yaml", "--nope"}, {{"s.yaml", scenario("")}}, {"--nope"}},
      {"SimScenarioMissing", {"sim", "{d}/none.yaml"}, {}, {"none.yaml"}},
      {"CalibrateWithoutSubcommand", {"calibrate"}, {}, {"a subcommand is required", "intrinsics, floor, check"}},
      {"CalibrateUnknownSubcommand", {"calibrate", "frobnicate"}, {}, {"unknown subcommand 'frobnicate'",
                                                                        "smbc calibrate --help"}},

      // ---- scenario files: timing
      sim_file("DtZero", scenario("dt: 0\n"), {"'dt'", "positive"}),
      sim_file("DtNegative", scenario("dt: -1\n"), {"'dt'"}),
      sim_file("DtNotANumber", scenario("dt: abc\n"), {"'dt'", "'abc'"}),
      sim_file("DtTooSmallForTheDuration", scenario("dt: 1e-9\n"), {"'duration'", "ticks"}),
      sim_file("DurationBelowDt", scenario("dt: 0.1\nduration: 0.05\n"), {"'duration'", "at least dt"}),
      sim_file("DurationHuge", scenario("duration: 1e9\n"), {"'duration'", "ticks"}),
      sim_file("DurationInfinite", scenario("duration: .inf\n"), {"'duration'", "finite"}),
      sim_file("DtGivenTwice", scenario("dt: 0.02\ndt: 0.1\n"), {"'dt'", "twice"}),
      sim_file("UnknownTopKey", scenario("frobnicate: 1\n"), {"frobnicate"}),
      sim_file("SeedNegative", scenario("seed: -1\n"), {"'seed'", "negative"}),
      sim_file("SeedFractional", scenario("seed: 1.5\n"), {"'seed'"}),
      sim_file("NameNotAScalar", scenario("name: [a, b]\n"), {"'name'"}),
      // ---- the arena
      sim_file("ArenaInverted", "arena: {xmin: 3, ymin: 0, xmax: 1, ymax: 4}\n" + kRobot, {"arena.xmax", "greater"}),
      sim_file("ArenaHuge", "arena: {xmin: 0, ymin: 0, xmax: 1e300, ymax: 4}\n" + kRobot, {"'arena.xmax'", "within"}),
      sim_file("ArenaNotAMap", "arena: [0, 0, 4, 4]\n" + kRobot, {"'arena'", "map"}),
      sim_file("ArenaUnknownKey", "arena: {xmin: 0, ymin: 0, xmax: 4, ymax: 4, zmax: 1}\n" + kRobot, {"zmax"}),
      sim_file("ArenaWallsNotBoolean", "arena: {xmin: 0, ymin: 0, xmax: 4, ymax: 4, walls: maybe}\n" + kRobot,
               {"'arena.walls'", "'maybe'"}),
      // ---- obstacles
      sim_file("ObstaclesNotAList", scenario("obstacles: 5\n"), {"'obstacles'", "list"}),
      sim_file("ObstacleUnknownType", scenario("obstacles: [{type: triangle, x: 1, y: 1}]\n"),
               {"'obstacles[0].type'", "'triangle'"}),
      sim_file("CircleNegativeRadius", scenario("obstacles: [{type: circle, x: 2, y: 2, radius: -1}]\n"),
               {"'obstacles[0].radius'"}),
      sim_file("CircleWithoutX", scenario("obstacles: [{type: circle, y: 2, radius: 0.2}]\n"), {"'obstacles[0].x'", "required"}),
      sim_file("BoxZeroSize", scenario("obstacles: [{type: box, x: 2, y: 2, size_x: 0}]\n"), {"'obstacles[0].size_x'"}),
      sim_file("BoxYawNotANumber", scenario("obstacles: [{type: box, x: 2, y: 2, yaw_deg: north}]\n"),
               {"'obstacles[0].yaw_deg'", "'north'"}),
      sim_file("PolygonTwoPoints", scenario("obstacles: [{type: polygon, points: [[0, 0], [1, 0]]}]\n"),
               {"'obstacles[0].points'", "at least 3"}),
      sim_file("PolygonBowTie", scenario("obstacles: [{type: polygon, points: [[2, 2], [3, 3], [3, 2], [2, 3]]}]\n"),
               {"obstacles[0].points", "simple polygon"}),
      sim_file("PolygonFlat", scenario("obstacles: [{type: polygon, points: [[2, 2], [3, 2], [3.5, 2]]}]\n"),
               {"obstacles[0].points", "area"}),
      sim_file("PolygonPointOneNumber", scenario("obstacles: [{type: polygon, points: [[2, 2], [3, 2], [2.5]]}]\n"),
               {"'obstacles[0].points[2]'"}),
      sim_file("PolygonRepeatedPoint",
               scenario("obstacles: [{type: polygon, points: [[2, 2], [3, 2], [3, 2], [2.5, 3]]}]\n"),
               {"obstacles[0].points", "repeat"}),
      sim_file("ObstacleFarAway", scenario("obstacles: [{type: circle, x: 2e6, y: 0, radius: 1}]\n"),
               {"obstacles[0]", "within"}),
      sim_file("ObstacleHeightNegative", scenario("obstacles: [{type: circle, x: 2, y: 2, height: -0.1}]\n"),
               {"'obstacles[0].height'"}),
      sim_file("ObstacleColourOutOfRange", scenario("obstacles: [{type: circle, x: 2, y: 2, rgb: [300, 0, 0]}]\n"),
               {"'obstacles[0].rgb'", "0..255"}),
      sim_file("MovingPolygon",
               scenario("moving_obstacles: [{type: polygon, points: [[0, 0], [1, 0], [0, 1]], path: [[1, 1], [2, 2]]}]\n"),
               {"'moving_obstacles[0].type'", "circle or a box"}),
      sim_file("MovingPathOnePoint", scenario("moving_obstacles: [{type: circle, path: [[2, 0.5]]}]\n"),
               {"'moving_obstacles[0].path'", "at least 2"}),
      sim_file("MovingSpeedZero", scenario("moving_obstacles: [{type: circle, path: [[2, 1], [2, 3]], speed: 0}]\n"),
               {"'moving_obstacles[0].speed'"}),
      sim_file("MovingModeUnknown", scenario("moving_obstacles: [{type: circle, path: [[2, 1], [2, 3]], mode: twirl}]\n"),
               {"'moving_obstacles[0].mode'", "'twirl'"}),
      sim_file("MovingStartTimeNegative",
               scenario("moving_obstacles: [{type: circle, path: [[2, 1], [2, 3]], start_time: -1}]\n"),
               {"'moving_obstacles[0].start_time'"}),
      sim_file("MovingPathFarAway", scenario("moving_obstacles: [{type: circle, path: [[2, 1], [3e6, 3]]}]\n"),
               {"moving_obstacles[0]", "within"}),
      // ---- sensor, robot body, controller
      sim_file("RaysZero", scenario("sensor: {rays: 0}\n"), {"sensor.rays"}),
      sim_file("RaysHuge", scenario("sensor: {rays: 2000000000}\n"), {"sensor.rays", "at most 100000"}),
      sim_file("RaysFractional", scenario("sensor: {rays: 16.5}\n"), {"'sensor.rays'"}),
      sim_file("MaxRangeNegative", scenario("sensor: {max_range: -1}\n"), {"'sensor.max_range'"}),
      sim_file("FovZero", scenario("sensor: {fov_deg: 0}\n"), {"'sensor.fov_deg'"}),
      sim_file("BearingsEmpty", scenario("sensor: {bearings_deg: []}\n"), {"'sensor.bearings_deg'", "non-empty"}),
      sim_file("SensorUnknownKey", scenario("sensor: {lasers: 3}\n"), {"lasers"}),
      sim_file("NoiseNegative", scenario("sensor: {noise_std: -0.1}\n"), {"'sensor.noise_std'"}),
      sim_file("BodyRadiusNegative", scenario("robot: {body_radius: -1}\n"), {"'robot.body_radius'"}),
      sim_file("WheelSpeedNotANumber", scenario("robot: {max_wheel_speed: fast}\n"), {"'robot.max_wheel_speed'", "'fast'"}),
      sim_file("AxleZero", scenario("robot: {axle_length: 0}\n"), {"'robot.axle_length'"}),
      sim_file("RobotUnknownKey", scenario("robot: {wings: 2}\n"), {"wings"}),
      sim_file("ControllerUnknownType", scenario("controller: {type: dwa}\n"), {"'controller.type'", "'dwa'"}),
      sim_file("ControllerVmaxAboveTheWheels", scenario("controller: {v_max: 5}\n"), {"controller.v_max"}),
      sim_file("ControllerUnknownKey", scenario("controller: {k_magic: 1}\n"), {"k_magic"}),
      sim_file("ControllerDFarInsideDSafe", scenario("controller: {d_far: 0.3}\n"), {"controller.d_far", "d_safe"}),
      sim_file("ControllerTurnScaleAboveOne", scenario("controller: {turn_min_scale: 1.5}\n"),
               {"controller.turn_min_scale"}),
      bench("BenchConfigBadKey", {"--config", "{d}/c.yaml"},
            [] { auto f = barn_files(); f.push_back({"c.yaml", "controller: {d_far: 0.2}\n"}); return f; }(),
            {"c.yaml", "controller.d_far"}),
      sim_file("ControllerNegativeGain", scenario("controller: {k_att: -1}\n"), {"controller.k_att"}),
      sim_file("ControllerWeightUnknown", scenario("controller: {weight: cubic}\n"), {"'controller.weight'", "'cubic'"}),
      // ---- robots
      sim_file("RobotsEmpty", kArena + "robots: []\n", {"'robots'"}),
      sim_file("RobotsMissing", kArena, {"'robots'", "required"}),
      sim_file("RobotsNotAList", kArena + "robots: {a: 1}\n", {"'robots'"}),
      sim_file("StartOutsideTheArena",
               kArena + "robots:\n  - {name: a, start: {x: 5, y: 0.5, yaw_deg: 0}, goal: {x: 3, y: 3}}\n",
               {"'robots[0].start'", "outside the arena"}),
      sim_file("GoalOutsideTheArena",
               kArena + "robots:\n  - {name: a, start: {x: 0.5, y: 0.5, yaw_deg: 0}, goal: {x: 3, y: 9}}\n",
               {"'robots[0].goal'", "outside the arena"}),
      sim_file("StartOnAnObstacle", kArena + "obstacles: [{type: circle, x: 0.5, y: 0.5, radius: 0.2}]\n" + kRobot,
               {"'robots[0].start'", "overlaps"}),
      sim_file("GoalInsideAnObstacle", kArena + "obstacles: [{type: circle, x: 3, y: 3, radius: 0.2}]\n" + kRobot,
               {"'robots[0].goal'", "inside an obstacle"}),
      sim_file("TwoRobotsOnOneStart", kArena + kRobot + "  - {name: b, start: {x: 0.55, y: 0.5, yaw_deg: 0}, goal: {x: 3, y: 1}}\n",
               {"'robots[1].start'", "overlaps the start of a"}),
      sim_file("StartYawNotFinite",
               kArena + "robots:\n  - {name: a, start: {x: 0.5, y: 0.5, yaw_deg: .nan}, goal: {x: 3, y: 3}}\n",
               {"'robots[0].start.yaw_deg'", "finite"}),
      sim_file("StartNotAMap", kArena + "robots:\n  - {name: a, start: [0.5, 0.5], goal: {x: 3, y: 3}}\n",
               {"'robots[0].start'", "map"}),
      sim_file("RobotUnknownKeyInList",
               kArena + "robots:\n  - {name: a, start: {x: 0.5, y: 0.5}, goal: {x: 3, y: 3}, colour: red}\n",
               {"colour"}),
      // ---- camera and render
      sim_file("CameraTooWide", scenario("camera: {width: 100000}\n"), {"'camera.width'", "16384"}),
      sim_file("CameraTooManyPixels", scenario("camera: {width: 16000, height_px: 16000}\n"), {"'camera.width'", "at most"}),
      sim_file("CameraUnknownKey", scenario("camera: {zoom: 2}\n"), {"zoom"}),
      sim_file("RenderGridSpacingTiny", scenario("render: {grid_spacing: 1e-7}\n"), {"render.grid_spacing", "0.01"}),
      sim_file("VisionUnknownKey", scenario("vision: {magic: 1}\n"), {"magic"}),
      // ---- the file itself
      sim_file("YamlSyntax", "dt: 0.02\nrobots: [\n  - {start: {x: 1\n", {"not valid YAML", "line"}),
      sim_file("TopIsAList", "- 1\n- 2\n", {"YAML map"}),
      sim_file("EmptyFile", "", {"map"}),
      sim_file("KeyIsAMap", scenario("{a: 1}: 2\n"), {"a key is a map or a list"}),
      sim_file("BinaryBytes", std::string("\x00\x01\x02\xff\xfe robots: \x07", 16), {}),
      {"ScenarioIsAFifo", {"sim", "{d}/s.yaml", "--out", "{d}/out"}, {{"fifo:s.yaml", ""}}, {"s.yaml", "FIFO"}},
      {"ScenarioIsAFolder", {"sim", "{d}", "--out", "{d}/out"}, {}, {"{d}"}},
      // ---- map_server grids
      map_file("MapResolutionNegative", "image: m.pgm\nresolution: -1\norigin: [0, 0, 0]\n", {"'resolution'", "positive"}),
      map_file("MapResolutionDenormal", "image: m.pgm\nresolution: 1e-320\norigin: [0, 0, 0]\n", {"resolution"}),
      map_file("MapOriginTwoItems", "image: m.pgm\nresolution: 0.05\norigin: [0, 0]\n", {"'origin'", "[x, y, yaw]"}),
      map_file("MapOriginFarAway", "image: m.pgm\nresolution: 0.05\norigin: [-1e308, 0, 0.2]\n", {"'origin'", "within"}),
      map_file("MapOriginNotFinite", "image: m.pgm\nresolution: 0.05\norigin: [0, .nan, 0]\n", {"'origin[1]'", "finite"}),
      map_file("MapModeUnknown", kMapYaml + "mode: rare\n", {"'mode'", "trinary, scale or raw"}),
      map_file("MapThresholdAboveOne", kMapYaml + "occupied_thresh: 2\n", {"'occupied_thresh'", "between 0 and 1"}),
      map_file("MapFreeAboveOccupied", kMapYaml + "free_thresh: 0.9\noccupied_thresh: 0.5\n", {"'free_thresh'"}),
      map_file("MapNegateTwo", kMapYaml + "negate: 2\n", {"'negate'", "0 or 1"}),
      map_file("MapUnknownKey", kMapYaml + "colour: red\n", {"colour"}),
      map_file("MapImageMissing", "image: none.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n", {"'image'", "no such file"}),
      map_file("MapImageNotAnImage", "image: junk.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n", {"'image'", "not an image"},
               {{"junk.pgm", "not an image at all"}}),
      map_file("MapImageFifo", "image: f.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n", {"'image'", "FIFO"}, {{"fifo:f.pgm", ""}}),
      map_file("MapImageDevice", "image: /dev/zero\nresolution: 0.05\norigin: [0, 0, 0]\n", {"'image'", "device"}),
      map_file("MapImageHugeHeader", "image: h.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n", {"'image'", "at most"},
               {{"h.pgm", "P5 200000 200000 255\n"}}),
      map_file("MapTurnedTooLarge", "image: h.pgm\nresolution: 0.05\norigin: [0, 0, 0.7]\n", {"'image'"},
               {{"h.pgm", "P5 10000 10001 255\n"}}),
      {"MapFileMissing", {"sim", "{d}/s.yaml", "--out", "{d}/out"}, {{"s.yaml", scenario("maps: [none.yaml]\n")}},
       {"s.yaml", "'maps[0]'", "none.yaml"}},
      // ---- sim arguments and outputs
      sim_args("ControllerArgumentUnknown", {"--controller", "dwa"}, {"--controller", "dwa"}),
      sim_args("SeedArgumentNegative", {"--seed", "-1"}, {"--seed"}),
      sim_args("ConfigArgumentMissing", {"--config", "{d}/none.yaml"}, {"--config", "none.yaml"}),
      {"ConfigArgumentBadKey", {"sim", "{d}/s.yaml", "--config", "{d}/c.yaml", "--out", "{d}/out"},
       {{"s.yaml", scenario("")}, {"c.yaml", "controller: {d_far: 0.2}\n"}}, {"c.yaml", "controller.d_far"}},
      sim_args("StartArgumentTwoNumbers", {"--start", "1", "2"}, {"--start"}),
      sim_args("GoalArgumentNotFinite", {"--goal", "nan", "1"}, {"--goal"}),
      sim_args("StartArgumentOutsideTheArena", {"--start", "9", "1", "0"}, {"--start", "outside the arena"}),
      sim_args("GoalArgumentInTheWall", {"--goal", "4", "4"}, {"--goal"}),
      sim_args("FpsZero", {"--camera", "--fps", "0"}, {"--fps"}),
      sim_args("LatencyAboveOneSecond", {"--camera", "--latency", "2"}, {"--latency"}),
      sim_args("LatencyWithoutCamera", {"--latency", "0.1"}, {"--latency", "--camera"}),
      sim_args("ServeWithoutListen", {"--serve", "appsrc ! fakesink"}, {"--serve", "--listen"}),
      sim_args("CameraAndServe", {"--camera", "--serve", "x", "--listen", "udp://127.0.0.1:9"}, {"--camera", "--serve"}),
      sim_args("ListenBadScheme", {"--serve", "appsrc ! fakesink", "--listen", "tcp://127.0.0.1:9"}, {"--listen"}),
      {"OutIsAFile", {"sim", "{d}/s.yaml", "--out", "{d}/s.yaml"}, {{"s.yaml", scenario("")}}, {"--out", "s.yaml"}},
      {"OutputInTheWay", {"sim", "{d}/s.yaml", "--out", "{d}/o"}, {{"s.yaml", scenario("")}, {"o/summary.json/", ""}},
       {"--out", "summary.json", "in the way"}},
      // ---- compare
      {"CompareLaterScenarioBad", {"compare", "{d}/a.yaml", "{d}/b.yaml", "--out", "{d}/out"},
       {{"a.yaml", scenario("")}, {"b.yaml", scenario("dt: 0\n")}}, {"b.yaml", "'dt'"}},
      {"CompareScenarioMissing", {"compare", "{d}/a.yaml", "{d}/none.yaml", "--out", "{d}/out"}, {{"a.yaml", scenario("")}},
       {"none.yaml"}},
      {"CompareNoiseWithoutPerturb", {"compare", "{d}/a.yaml", "--noise", "--out", "{d}/out"}, {{"a.yaml", scenario("")}},
       {"--noise", "--perturb"}},
      {"CompareOutIsAFile", {"compare", "{d}/a.yaml", "--out", "{d}/a.yaml"}, {{"a.yaml", scenario("")}}, {"--out"}},
      {"CompareDurationHuge", {"compare", "{d}/a.yaml", "--out", "{d}/out"}, {{"a.yaml", scenario("duration: 1e9\n")}},
       {"a.yaml", "'duration'"}},
      {"CompareWithoutScenarios", {"compare", "--out", "{d}/out"}, {}, {"scenarios", "required"}},
      // ---- synth
      {"SynthSizeTooSmall", synth_args({"--size", "10x10"}), {{"s.yaml", scenario("")}}, {"--size"}},
      {"SynthSizeNotASize", synth_args({"--size", "big"}), {{"s.yaml", scenario("")}}, {"--size"}},
      {"SynthSizeTooLarge", synth_args({"--size", "100000x100000"}), {{"s.yaml", scenario("")}}, {"--size"}},
      {"SynthFpsZero", synth_args({"--fps", "0"}), {{"s.yaml", scenario("")}}, {"--fps"}},
      {"SynthFpsTooHigh", synth_args({"--fps", "1000"}), {{"s.yaml", scenario("")}}, {"--fps"}},
      {"SynthFormatUnknown", synth_args({"--format", "gif"}), {{"s.yaml", scenario("")}}, {"--format", "gif"}},
      {"SynthDurationNegative", synth_args({"--duration", "-1"}), {{"s.yaml", scenario("")}}, {"--duration"}},
      {"SynthDurationInfinite", synth_args({"--duration", "inf"}), {{"s.yaml", scenario("")}}, {"--duration"}},
      {"SynthTooManyFrames", synth_args({"--duration", "1e6"}), {{"s.yaml", scenario("")}}, {"--duration"}},
      {"SynthWithoutOut", {"synth", "{d}/s.yaml"}, {{"s.yaml", scenario("")}}, {"--out", "required"}},
      {"SynthSizeWithoutHeight", synth_args({"--size", "640x"}), {{"s.yaml", scenario("")}}, {"--size"}},
      {"SynthSizeTooWide", synth_args({"--size", "9000x100"}), {{"s.yaml", scenario("")}}, {"--size"}},
      {"SynthFpsNegative", synth_args({"--fps", "-5"}), {{"s.yaml", scenario("")}}, {"--fps"}},
      {"SynthFpsNotANumber", synth_args({"--fps", "nan"}), {{"s.yaml", scenario("")}}, {"--fps"}},
      {"SynthDurationNotANumber", synth_args({"--duration", "nan"}), {{"s.yaml", scenario("")}}, {"--duration"}},
      {"SynthControllerUnknown", synth_args({"--controller", "pid"}), {{"s.yaml", scenario("")}}, {"--controller", "pid"}},
      {"SynthIntoAnExistingEmptyFolder", synth_args({"--fps", "0"}), {{"s.yaml", scenario("")}, {"out/", ""}}, {"--fps"}},
      {"SynthCameraTiltedToTheHorizon", synth_args({}), {{"s.yaml", scenario("camera: {height: 2.0, tilt_deg: 90}\n")}},
       {"s.yaml", "tilt"}},
      {"SynthCameraTiltedPastTheHorizon", synth_args({}), {{"s.yaml", scenario("camera: {height: 2.0, tilt_deg: 95}\n")}},
       {"s.yaml", "tilt"}},
      {"SynthCameraDistortionOfFour", synth_args({}), {{"s.yaml", scenario("camera: {distortion: [0, 0, 0, 0]}\n")}},
       {"s.yaml", "camera.distortion"}},
      {"SynthTagLargerThanItsRobot", synth_args({}), {{"s.yaml", tagged("{size: 0.3}")}}, {"s.yaml", "robots[0].tag"}},
      {"SynthTagFamilyUnknown", synth_args({}), {{"s.yaml", tagged("{family: nope}")}}, {"s.yaml", "robots[0].tag", "nope"}},
      {"SynthTagIdBeyondTheFamily", synth_args({}), {{"s.yaml", tagged("{family: tag16h5, id: 30}")}},
       {"s.yaml", "robots[0].tag"}},
      {"SynthOutputInTheWay", synth_args({}), {{"s.yaml", scenario("")}, {"out/camera.yaml/", ""}},
       {"--out", "camera.yaml", "in the way"}},
      {"SynthScenarioBad", synth_args({}), {{"s.yaml", scenario("camera: {width: 100000}\n")}}, {"s.yaml", "'camera.width'"}},
      // ---- tags
      {"TagsRepeatedIds", tags_args({"--ids", "0-3,2-5"}), {}, {"--ids", "2"}},
      {"TagsIdsNotNumbers", tags_args({"--ids", "a-b"}), {}, {"--ids"}},
      {"TagsIdsBackwards", tags_args({"--ids", "5-1"}), {}, {"--ids"}},
      {"TagsIdBeyondTheFamily", tags_args({"--ids", "99999"}), {}, {"--ids", "99999"}},
      {"TagsSizeZero", tags_args({"--size-mm", "0"}), {}, {"--size-mm"}},
      {"TagsSizeTooLarge", tags_args({"--size-mm", "3000"}), {}, {"--size-mm"}},
      {"TagsDpiTooLow", tags_args({"--dpi", "10"}), {}, {"--dpi"}},
      {"TagsPageTooLarge", tags_args({"--size-mm", "2000", "--dpi", "2400"}), {}, {"--size-mm", "--dpi"}},
      {"TagsFamilyUnknown", tags_args({"--family", "tagfoo"}), {}, {"--family", "tagfoo"}},
      {"TagsWithoutOut", {"tags"}, {}, {"--out", "required"}},
      {"TagsIdsBeyondASmallFamily", tags_args({"--family", "tag16h5", "--ids", "0-700"}), {}, {"--ids", "tag16h5"}},
      {"TagsIdJustBeyondASmallFamily", tags_args({"--family", "tag16h5", "--ids", "30"}), {}, {"--ids", "0..29"}},
      {"TagsIdJustBeyondTag36h11", tags_args({"--ids", "587"}), {}, {"--ids", "0..586"}},
      {"TagsIdsEmptyItem", tags_args({"--ids", "1,,2"}), {}, {"--ids"}},
      {"TagsDpiTooHigh", tags_args({"--dpi", "3000"}), {}, {"--dpi"}},
      {"TagsSizeNotANumber", tags_args({"--size-mm", "nan"}), {}, {"--size-mm"}},
      {"TagsSizeJustTooLarge", tags_args({"--size-mm", "2001"}), {}, {"--size-mm"}},
      {"TagsOutputInTheWay", tags_args({"--ids", "0"}), {{"out/tag36h11_00000.png/", ""}}, {"--out", "in the way"}},
      // ---- calibrate intrinsics
      {"IntrinsicsBoardNotABoard", {"calibrate", "intrinsics", "--board", "9by6", "--images", "{d}", "--out", "{d}/c.yaml"},
       {}, {"--board", "9by6"}},
      {"IntrinsicsBoardTooSmall",
       {"calibrate", "intrinsics", "--board", "chessboard:1x1:0.02", "--images", "{d}", "--out", "{d}/c.yaml"}, {},
       {"--board"}},
      {"IntrinsicsBoardHuge",
       {"calibrate", "intrinsics", "--board", "charuco:100000x100000:0.02:0.015", "--images", "{d}", "--out", "{d}/c.yaml"},
       {}, {"--board"}},
      {"IntrinsicsNoSource", intrinsics_args({}), {}, {"--images", "--video", "--camera"}},
      {"IntrinsicsImagesMissing", intrinsics_args({"--images", "{d}/none"}), {}, {"--images", "none"}},
      {"IntrinsicsImagesEmpty", intrinsics_args({"--images", "{d}/imgs"}), {{"imgs/readme.txt", "x"}},
       {"--images", "no images"}},
      {"IntrinsicsImageNotAnImage", intrinsics_args({"--images", "{d}/imgs"}), {{"imgs/a.png", "not a png"}},
       {"--images", "a.png", "not a readable image"}},
      {"IntrinsicsImageHugeHeader", intrinsics_args({"--images", "{d}/imgs"}), {{"imgs/a.pgm", "P5 200000 200000 255\n"}},
       {"--images", "a.pgm", "at most"}},
      {"IntrinsicsModelUnknown", intrinsics_args({"--images", "{d}", "--model", "pinhole"}), {}, {"--model", "pinhole"}},
      {"IntrinsicsCameraNegative", intrinsics_args({"--camera", "-1"}), {}, {"--camera"}},
      {"IntrinsicsVideoMissing", intrinsics_args({"--video", "{d}/none.mp4"}), {}, {"--video", "none.mp4"}},
      {"IntrinsicsVideoFifo", intrinsics_args({"--video", "{d}/v.mp4"}), {{"fifo:v.mp4", ""}}, {"--video", "FIFO"}},
      {"IntrinsicsVideoNotAVideo", intrinsics_args({"--video", "{d}/v.mp4"}), {{"v.mp4", std::string(5000, 'z')}},
       {"--video", "cannot decode"}},
      {"IntrinsicsTwoSources", intrinsics_args({"--images", "{d}", "--video", "{d}/v.mp4"}), {{"v.mp4", "x"}},
       {"--images", "--video"}},
      {"IntrinsicsOutInAMissingFolder",
       {"calibrate", "intrinsics", "--board", "chessboard:9x6:0.025", "--images", "{d}", "--out", "{d}/none/c.yaml"}, {},
       {"--out", "does not exist"}},
      {"IntrinsicsCameraInfoInAMissingFolder", intrinsics_args({"--images", "{d}", "--camera-info", "{d}/none/i.yaml"}), {},
       {"--camera-info", "does not exist"}},
      {"IntrinsicsReportUnderAFile", intrinsics_args({"--images", "{d}", "--report", "{d}/f/r"}), {{"f", "x"}},
       {"--report", "not a folder"}},
      {"IntrinsicsReportFileInTheWay", intrinsics_args({"--images", "{d}", "--report", "{d}/r"}), {{"r/report.txt/", ""}},
       {"--report", "report.txt", "in the way"}},
      {"IntrinsicsEveryZero", intrinsics_args({"--video", "{sample}/doors.mp4", "--every", "0"}), {}, {"--every"}},
      {"IntrinsicsBoardNegativeSquare",
       {"calibrate", "intrinsics", "--board", "chessboard:9x6:-1", "--images", "{d}", "--out", "{d}/c.yaml"}, {},
       {"--board"}},
      // ---- calibrate floor and check
      {"FloorCalibMissing",
       {"calibrate", "floor", "--calib", "{d}/none.yaml", "--points", "{d}/p.yaml", "--out", "{d}/c.yaml"}, {},
       {"--calib", "none.yaml"}},
      {"FloorCalibNotYaml",
       {"calibrate", "floor", "--calib", "{d}/k.yaml", "--points", "{d}/p.yaml", "--out", "{d}/c.yaml"},
       {{"k.yaml", "this: is: not: yaml: ["}, {"p.yaml", "x"}}, {"k.yaml"}},
      {"FloorCalibWithoutMatrix",
       {"calibrate", "floor", "--calib", "{d}/k.yaml", "--points", "{d}/p.yaml", "--out", "{d}/c.yaml"},
       {{"k.yaml", "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"}, {"p.yaml", "x"}}, {"k.yaml", "camera_matrix"}},
      {"FloorCalibNegativeFocal",
       {"calibrate", "floor", "--calib", "{d}/k.yaml", "--points", "{d}/p.yaml", "--out", "{d}/c.yaml"},
       {{"k.yaml", [] {
          std::string k = kIntrinsicsOnly;
          k.replace(k.find("537."), 4, "-53.");
          return k;
        }()},
        {"p.yaml", "x"}},
       {"k.yaml", "camera_matrix", "fx"}},
      {"FloorPointsNotAList",
       {"calibrate", "floor", "--calib", "{d}/k.yaml", "--points", "{d}/p.yaml", "--out", "{d}/c.yaml"},
       {{"k.yaml", kIntrinsicsOnly}, {"p.yaml", "points: 3\n"}}, {"p.yaml", "points"}},
      {"FloorTooFewPoints",
       {"calibrate", "floor", "--calib", "{d}/k.yaml", "--points", "{d}/p.yaml", "--out", "{d}/c.yaml"},
       {{"k.yaml", kIntrinsicsOnly}, {"p.yaml", "points:\n  - {pixel: [1, 2], floor: [0, 0]}\n"}}, {"points"}},
      {"FloorImageNotAnImage",
       {"calibrate", "floor", "--calib", "{d}/k.yaml", "--floor-tags", "{d}/t.yaml", "--image", "{d}/i.png", "--out",
        "{d}/c.yaml"},
       {{"k.yaml", kIntrinsicsOnly}, {"t.yaml", "tags: []\n"}, {"i.png", "x"}}, {"--image", "i.png", "not a readable image"}},
      {"FloorTagsWithoutImage",
       {"calibrate", "floor", "--calib", "{d}/k.yaml", "--floor-tags", "{d}/t.yaml", "--out", "{d}/c.yaml"},
       {{"k.yaml", kIntrinsicsOnly}, {"t.yaml", "tags: []\n"}}, {"--image"}},
      {"FloorOutInAMissingFolder",
       {"calibrate", "floor", "--calib", "{d}/k.yaml", "--points", "{d}/p.yaml", "--out", "{d}/none/c.yaml"},
       {{"k.yaml", kIntrinsicsOnly}, {"p.yaml", "x"}}, {"--out", "does not exist"}},
      {"CheckToleranceNegative",
       {"calibrate", "check", "--calib", "{sample}/camera.yaml", "--floor-tags", "{d}/t.yaml", "--image", "{d}/i.png",
        "--tolerance-mm", "-1"},
       {{"t.yaml", "tags: []\n"}, {"i.png", "x"}}, {"--tolerance-mm"}},
      {"CheckCalibWithoutFloorPose",
       {"calibrate", "check", "--calib", "{d}/k.yaml", "--floor-tags", "{d}/t.yaml", "--image", "{d}/i.png"},
       {{"k.yaml", kIntrinsicsOnly}, {"t.yaml", "tags: []\n"}, {"i.png", "x"}}, {"k.yaml", "floor"}},
      // ---- run: sources
      {"RunWithoutSource",
       {"run", "--calib", "{sample}/camera.yaml", "--config", "{sample}/robots.yaml", "--out", "{d}/out"}, {},
       {"--video", "--camera"}},
      {"RunVideoMissing", run_base_with({{2, "{d}/none.mp4"}}),
       {}, {"--video", "none.mp4"}},
      run_video("RunVideoEmpty", "", {"--video", "v.mp4", "cannot decode"}),
      run_video("RunVideoNoise", std::string(50000, '\x5a'), {"--video", "v.mp4", "cannot decode"}),
      run_video("RunVideoTruncated", "\x00\x00\x00\x20" "ftypisom", {"--video", "v.mp4"}),
      run_video("RunVideoCutAtAThird", [] {
        const std::string mp4 = read_text(kSample + "/doors.mp4");
        return mp4.substr(0, mp4.size() / 3);
      }(), {"--video", "v.mp4"}),
      {"RunVideoFifo", run_base_with({{2, "{d}/v.mp4"}}),
       {{"fifo:v.mp4", ""}}, {"--video", "FIFO"}},
      {"RunCameraNotAVideoDevice", run_base_with({{1, "--camera"}, {2, "/dev/null"}}),
       {}, {"--camera", "/dev/null"}},
      {"RunCameraMissingDevice", run_base_with({{1, "--camera"}, {2, "/dev/video99"}}),
       {}, {"--camera", "/dev/video99"}},
      {"RunVideoAndCamera", run_base_with({}, {"--camera", "0"}),
       {}, {"--video", "--camera"}},
      // ---- run: calibration and config
      {"RunCalibMissing", run_base_with({{4, "{d}/none.yaml"}}),
       {}, {"--calib", "none.yaml"}},
      {"RunCalibWithoutFloorPose", run_base_with({{4, "{d}/k.yaml"}}),
       {{"k.yaml", kIntrinsicsOnly}}, {"k.yaml", "floor"}},
      // Found by the fuzzer: OpenCV's parser hung on it.
      {"RunCalibWithBase64", run_base_with({{4, "{d}/k.yaml"}}),
       {{"k.yaml", [] {
          std::string k = kIntrinsicsOnly;
          k.replace(k.find("[ 0., 0."), 8, "[ 0.,!!binary  0.");
          return k;
        }()}},
       {"k.yaml", "!!binary"}},
      {"RunCalibFifo", run_base_with({{4, "{d}/k.yaml"}}),
       {{"fifo:k.yaml", ""}}, {"k.yaml", "FIFO"}},
      run_config("RunConfigNotYaml", "robots: [\n", {"not valid YAML"}),
      run_config("RunConfigEmpty", "", {"map"}),
      run_config("RunConfigUnknownKey", "frobnicate: 1\nrobots:\n  - {name: a, tag: {id: 1}, goal: {x: 1, y: 1}}\n", {"frobnicate"}),
      run_config("RunConfigNoRobots", "robots: []\n", {"'robots'"}),
      run_config("RunConfigTagIdTwice",
                 "robots:\n  - {name: a, tag: {id: 1}, goal: {x: 1, y: 1}}\n  - {name: b, tag: {id: 1}, goal: {x: 2, y: 1}}\n",
                 {"'robots[1].tag.id'", "tag id 1"}),
      run_config("RunConfigTagIdNegative", "robots:\n  - {name: a, tag: {id: -1}, goal: {x: 1, y: 1}}\n", {"'robots[0].tag'", "-1"}),
      run_config("RunConfigVisionUnknown", "vision: {magic: 1}\nrobots:\n  - {name: a, tag: {id: 1}, goal: {x: 1, y: 1}}\n",
                 {"magic"}),
      run_config("RunConfigHsvOutOfRange",
                 "vision: {obstacles: {classes: [{name: red, hsv_min: [0, 0, 0], hsv_max: [400, 255, 255]}]}}\n"
                 "robots:\n  - {name: a, tag: {id: 1}, goal: {x: 1, y: 1}}\n",
                 {"hsv_max"}),
      run_config("RunConfigGridResolutionTiny",
                 "vision: {grid: {resolution: 1e-9}}\nrobots:\n  - {name: a, tag: {id: 1}, goal: {x: 1, y: 1}}\n",
                 {"vision.grid.resolution"}),
      run_config("RunConfigScanMarginTooLarge",
                 "vision: {scan_margin: 1.5}\nrobots:\n  - {name: a, tag: {id: 1}, goal: {x: 1, y: 1}}\n",
                 {"vision.scan_margin", "[0, 1)"}),
      run_config("RunConfigRoiUpsampleTooLarge",
                 "vision: {roi: {upsample: 8}}\nrobots:\n  - {name: a, tag: {id: 1}, goal: {x: 1, y: 1}}\n",
                 {"vision.roi.upsample", "got 8"}),
      run_config("RunConfigRefineIterationsZero",
                 "vision: {tags: {refine_iterations: 0}}\nrobots:\n  - {name: a, tag: {id: 1}, goal: {x: 1, y: 1}}\n",
                 {"vision.tags.refine_iterations", "got 0"}),
      run_config("RunConfigTemplateUnknownField",
                 "robots:\n  - {name: a, tag: {id: 1}, goal: {x: 1, y: 1}, link: {template: 'L{v_X:.3f}'}}\n",
                 {"'robots[0].link.template'", "v_X"}),
      run_config("RunConfigControllerBad", "controller: {type: dwa}\nrobots:\n  - {name: a, tag: {id: 1}, goal: {x: 1, y: 1}}\n",
                 {"'controller.type'", "'dwa'"}),
      // ---- run: arguments
      run_args("RunGoalUnknownRobot", {"--goal", "nobody:1,2"}, {"--goal", "nobody"}),
      run_args("RunGoalOneNumber", {"--goal", "agent:1"}, {"--goal", "NAME:x,y"}),
      run_args("RunGoalNotFinite", {"--goal", "agent:nan,1"}, {"--goal"}),
      run_args("RunSendUnknownScheme", {"--send", "tcp://x:1"}, {"--send", "tcp"}),
      run_args("RunSendCsvInAMissingFolder", {"--send", "csv:{d}/none/c.csv"}, {"--send", "none"}),
      run_args("RunSendSerialWithoutTemplate", {"--send", "serial://{d}/tty"}, {"--send", "line template"},
               {{"tty", ""}}),
      run_args("RunSendUdpBadPort", {"--send", "udp://127.0.0.1:notaport"}, {"--send", "notaport"}),
      run_args("RunSendUdpPortTooLarge", {"--send", "udp://127.0.0.1:70000"}, {"--send", "70000"}),
      run_args("RunSendMqttWithoutTopic", {"--send", "mqtt://127.0.0.1:1883"}, {"--send", "topic"}),
      // A CSV sink in the new folder, then a sink refused: the folder goes, the CSV with it.
      run_args("RunSinkRefusedAfterACsvInTheNewFolder",
               {"--send", "csv:{d}/out/commands.csv", "--send", "serial://{d}/tty"}, {"--send", "line template"},
               {{"tty", ""}}),
      run_args("RunSendSerialBadBaud", {"--send", "serial:///dev/ttyUSB0?baud=12"}, {"--send", "baud"}),
      run_args("RunLatencyTooLarge", {"--latency", "20"}, {"--latency"}),
      run_args("RunStaleAfterZero", {"--stale-after", "0"}, {"--stale-after"}),
      run_args("RunWatchdogNegative", {"--watchdog", "-1"}, {"--watchdog"}),
      run_args("RunFourccTooLong", {"--fourcc", "ABCDE"}, {"--fourcc"}),
      run_args("RunSizeNotASize", {"--size", "10"}, {"--size"}),
      // No sink has written anything either.
      {"RunOutIsAFile", run_base_with({{8, "{d}/f"}}, {"--send", "csv:{d}/commands.csv"}),
       {{"f", "x"}}, {"--out", "f"}},
      {"RunOutputInTheWay", run_base_with({{8, "{d}/o"}}),
       {{"o/log.csv/", ""}}, {"--out", "log.csv", "in the way"}},
      // ---- bench barn
      bench("BenchMapsMissing", {"--maps", "{d}/none"}, {}, {"--maps", "none"}),
      bench("BenchNoMapInTheFolder", {"--maps", "{d}/empty"}, {{"empty/", ""}}, {"--maps", "barn_NNN.map"}),
      bench("BenchWorldAbsent", {"--worlds", "6"}, barn_files(), {"--worlds", "world 6"}),
      bench("BenchWorldsNotNumbers", {"--worlds", "0,x"}, barn_files(), {"--worlds"}),
      bench("BenchWorldsNegative", {"--worlds", "-6"}, barn_files(), {"--worlds"}),
      bench("BenchMapBad", {}, {{"maps/barn_000.map", "type octile\nheight 2\nwidth 3\nmap\n@..\n.@\n"}, barn_files()[1]},
            {"barn_000.map", "line 6", "2 characters"}),
      bench("BenchPathLengthsAbsent", {}, {{"maps/barn_000.map", kBarnMap}}, {"--path-lengths", "path_lengths.csv"}),
      bench("BenchPathLengthsLackTheWorld", {},
            {{"maps/barn_000.map", kBarnMap}, {"paths/path_lengths.csv", "world,n,len\n6,2,10.0\n"}},
            {"path_lengths.csv", "world 0"}),
      bench("BenchPathLengthBad", {},
            {{"maps/barn_000.map", kBarnMap}, {"paths/path_lengths.csv", "world,n,len\n0,2,-3\n"}},
            {"path_lengths.csv", "line 2"}),
      bench("BenchSensorUnknown", {"--sensor", "laser"}, barn_files(), {"--sensor", "laser"}),
      bench("BenchSensorFovTooWide", {"--sensor", "400:10:3"}, barn_files(), {"--sensor", "400"}),
      bench("BenchSensorNoRays", {"--sensor", "270:0:3"}, barn_files(), {"--sensor", "rays"}),
      bench("BenchRobotRadiusZero", {"--robot-radius", "0"}, barn_files(), {"--robot-radius"}),
      bench("BenchVmaxTooHigh", {"--v-max", "2"}, barn_files(), {"--v-max"}),
      bench("BenchJobsZero", {"--jobs", "0"}, barn_files(), {"--jobs"}),
      bench("BenchControllerUnknown", {"--controller", "dwa"}, barn_files(), {"--controller", "dwa"}),
      bench("BenchOutputInTheWay", {}, [] { auto f = barn_files(); f.push_back({"out/results.csv/", ""}); return f; }(),
            {"--out", "results.csv", "in the way"}),
      bench("BenchFiguresFolderIsAFile", {"--figures", "failed"},
            [] { auto f = barn_files(); f.push_back({"out/figures", "x"}); return f; }(), {"--out", "figures"}),
      {"BenchSuiteUnknown", {"bench", "suite", "mazes", "--out", "{d}/out"}, {}, {"mazes", "random"}},
      {"BenchSuiteCountZero", {"bench", "suite", "random", "--count", "0", "--out", "{d}/out"}, {}, {"--count"}},
      {"BenchSuiteSeedNegative", {"bench", "suite", "random", "--seed", "-1", "--out", "{d}/out"}, {}, {"--seed"}},
      {"BenchSuiteConfigBad", {"bench", "suite", "rooms", "--count", "1", "--config", "{d}/c.yaml", "--out", "{d}/out"},
       {{"c.yaml", "controller: {v_max: 9}\n"}}, {"c.yaml", "controller.v_max"}},
      {"BenchSuiteOutputInTheWay", {"bench", "suite", "rooms", "--count", "1", "--out", "{d}/out"},
       {{"out/summary.json/", ""}}, {"--out", "summary.json", "in the way"}},
      {"BenchWithoutABenchmark", {"bench"}, {}, {"bench", "barn"}},
  };
  return c;
}

class BadInput : public ::testing::TestWithParam<Case> {};

TEST_P(BadInput, OneLineExitTwoAndNothingWritten) {
  const Case& c = GetParam();
  TempDir d, errdir;
  for (const auto& [name, text] : c.files) {
    const bool fifo = name.rfind("fifo:", 0) == 0;
    const fs::path p = d.path() / (fifo ? name.substr(5) : name);
    fs::create_directories(p.parent_path());
    if (fifo)
      ASSERT_EQ(::mkfifo(p.c_str(), 0600), 0) << p;
    else if (name.back() == '/')
      fs::create_directories(p);
    else
      write_text(p, text);
  }
  std::vector<std::string> args;
  for (const auto& a : c.args) args.push_back(substitute(a, d.path()));
  const auto before = snapshot(d.path());
  const Outcome o = run_in_child(args, errdir.path() / "stderr");
  std::string line = "smbc";
  for (const auto& a : args) line += " " + a;
  EXPECT_EQ(o.signal, 0) << line << "\nkilled by signal " << o.signal << "\n" << o.err;
  EXPECT_EQ(o.exit_code, 2) << line << "\n" << o.err;
  EXPECT_EQ(o.err.rfind("smbc: error: ", 0), 0u) << line << "\n" << o.err;
  EXPECT_TRUE(!o.err.empty() && o.err.find('\n') == o.err.size() - 1) << "not one line:\n" << o.err;
  for (const auto& w : c.says) {
    const std::string want = substitute(w, d.path());
    EXPECT_NE(o.err.find(want), std::string::npos) << "'" << want << "' not in: " << o.err;
  }
  // Raw bytes of a binary input are not echoed.
  for (unsigned char ch : o.err) EXPECT_TRUE(ch == '\n' || (ch >= 0x20 && ch < 0x7f)) << "byte " << int(ch) << " in: " << o.err;
  EXPECT_EQ(snapshot(d.path()), before) << line << ": the folder changed";
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadInput, ::testing::ValuesIn(catalogue()),
                         [](const ::testing::TestParamInfo<Case>& i) { return i.param.name; });

TEST(BadInputCatalogue, HoldsAtLeast150Cases) { EXPECT_GE(catalogue().size(), 150u); }

}  // namespace
}  // namespace smbc::test
