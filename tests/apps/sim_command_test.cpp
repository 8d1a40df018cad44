// End-to-end tests of `smbc sim`: they run the built executable (SMBC_EXE) on the shipped
// scenarios, each in a fresh temporary output folder, and check
//   1. the outputs: log.csv (header, rows, numbers), summary.json (keys and their agreement
//      with the log), trajectory.png (a PNG of some size);
//   2. the options: --controller, --start, --goal, --seed;
//   3. bad input: exit code 2 and one line "smbc: error: ..." naming what is wrong, and no
//      outputs at all after a failed run (no partial set, no temporary files);
//   4. the closed loop: the default controller reaches every paper scenario's goal without a
//      collision, and the summed potential field stalls in the trap.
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
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace smbc::test;

namespace fs = std::filesystem;

const fs::path kSource = SMBC_SOURCE_DIR;
const fs::path kExe = SMBC_EXE;
const fs::path kScenarios = kSource / "datasets" / "scenarios";

constexpr const char* kHeader =
    "t,robot,x,y,yaw,v,omega,v_R,v_L,v_ref,phi_ref,dphi_oa,dphi_dtg,A,B,f_obs,min_range,clearance";

std::string sim_args(const std::string& scenario, const fs::path& out, const std::string& extra = "") {
  return "sim " + quote((kScenarios / scenario).string()) + " --out " + quote(out.string()) +
         (extra.empty() ? "" : " " + extra);
}

void expect_no_outputs(const fs::path& dir) {
  for (const char* f : {"log.csv", "summary.json", "trajectory.png"})
    EXPECT_FALSE(fs::exists(dir / f)) << (dir / f) << " exists after a failed run";
  expect_no_temp_files(dir);
}

enum Col { T, ROBOT, X, Y, YAW, V, OMEGA, V_R, V_L, V_REF, PHI_REF, DPHI_OA, DPHI_DTG, A, B, F_OBS, MIN_RANGE, CLEARANCE };
constexpr std::size_t kColumns = 18;

nlohmann::json read_json(const fs::path& p) {
  const std::string text = read_text(p);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    ADD_FAILURE() << p << " is not JSON: " << e.what();
    return {};
  }
}

// ---------------------------------------------------------------------------------------------
// (a) The outputs of one run.

TEST(SimCommand, DoorsWritesLogSummaryAndPlot) {
  ASSERT_TRUE(fs::exists(kExe)) << kExe;
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  const RunResult r = run(sim_args("doors.yaml", out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("doors"), std::string::npos) << r.out;

  // log.csv
  ASSERT_TRUE(fs::is_regular_file(out / "log.csv"));
  const Csv csv = read_csv(out / "log.csv");
  EXPECT_EQ(csv.header, kHeader);
  ASSERT_GT(csv.rows.size(), 100u);
  for (const auto& row : csv.rows) ASSERT_EQ(row.size(), kColumns);
  // The first row is the scenario's start: (0.5, 2.0), yaw 0, at rest, t = 0.
  EXPECT_DOUBLE_EQ(csv.rows.front()[T], 0.0);
  EXPECT_DOUBLE_EQ(csv.rows.front()[X], 0.5);
  EXPECT_DOUBLE_EQ(csv.rows.front()[Y], 2.0);
  EXPECT_DOUBLE_EQ(csv.rows.front()[YAW], 0.0);
  EXPECT_DOUBLE_EQ(csv.rows.front()[V], 0.0);
  double path = 0.0, min_clearance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    const auto& row = csv.rows[i];
    EXPECT_EQ(row[ROBOT], 0.0);
    if (i > 0) {
      // One row per tick of dt = 0.02 s: t_i = 0.02 i.
      EXPECT_NEAR(row[T], 0.02 * static_cast<double>(i), 1e-6);
      path += std::hypot(row[X] - csv.rows[i - 1][X], row[Y] - csv.rows[i - 1][Y]);
    }
    // Inside the 6 x 4 m arena, wheels within max_wheel_speed = 0.4 m/s, weights in [0, 1].
    EXPECT_GT(row[X], 0.0);
    EXPECT_LT(row[X], 6.0);
    EXPECT_GT(row[Y], 0.0);
    EXPECT_LT(row[Y], 4.0);
    EXPECT_LE(std::abs(row[V_R]), 0.4 + 1e-9);
    EXPECT_LE(std::abs(row[V_L]), 0.4 + 1e-9);
    EXPECT_LE(row[V_REF], 0.3 + 1e-9);  // controller.v_max
    EXPECT_GE(row[A], 0.0);
    EXPECT_LE(row[A], 1.0);
    EXPECT_GE(row[B], 0.0);
    EXPECT_LE(row[B], 1.0);
    EXPECT_GE(row[F_OBS], 0.0);
    EXPECT_GE(row[MIN_RANGE], 0.0);
    min_clearance = std::min(min_clearance, row[CLEARANCE]);
  }
  // The last observation is within reach of the goal (5.5, 2.0).
  EXPECT_LT(std::hypot(csv.rows.back()[X] - 5.5, csv.rows.back()[Y] - 2.0), 0.1);

  // summary.json
  ASSERT_TRUE(fs::is_regular_file(out / "summary.json"));
  const nlohmann::json s = read_json(out / "summary.json");
  ASSERT_TRUE(s.is_object());
  ASSERT_TRUE(s.contains("all_reached"));
  ASSERT_TRUE(s.contains("any_collision"));
  EXPECT_EQ(s["all_reached"], true);
  EXPECT_EQ(s["any_collision"], false);
  EXPECT_EQ(s.value("scenario", ""), "doors");
  EXPECT_EQ(s.value("controller", ""), "smc");
  EXPECT_EQ(s.value("seed", -1), 1);
  ASSERT_TRUE(s.contains("robots"));
  ASSERT_TRUE(s["robots"].is_array());
  ASSERT_EQ(s["robots"].size(), 1u);
  const nlohmann::json& r0 = s["robots"][0];
  for (const char* key : {"reached", "collided", "time_s", "path_length_m", "min_clearance_m"})
    ASSERT_TRUE(r0.contains(key)) << key;
  EXPECT_EQ(r0["reached"], true);
  EXPECT_EQ(r0["collided"], false);
  const double time_s = r0["time_s"].get<double>();
  const double path_m = r0["path_length_m"].get<double>();
  const double min_clear_m = r0["min_clearance_m"].get<double>();
  // Arrival is the time of the last observation.
  EXPECT_NEAR(time_s, csv.rows.back()[T], 1e-6);
  // The path through the logged poses, plus at most one last step (v <= 0.4 m/s, 0.02 s).
  EXPECT_GE(path_m, path - 1e-6);
  EXPECT_LE(path_m, path + 0.4 * 0.02 + 1e-6);
  // The straight line is 5 m; the doors make it longer.
  EXPECT_GT(path_m, 5.0);
  // The smallest clearance is the smallest logged one, and positive (no collision).
  EXPECT_NEAR(min_clear_m, min_clearance, 1e-6);
  EXPECT_GT(min_clear_m, 0.0);

  // trajectory.png
  ASSERT_TRUE(fs::is_regular_file(out / "trajectory.png"));
  const std::string png = read_text(out / "trajectory.png");
  EXPECT_GT(png.size(), 10u * 1024u);
  ASSERT_GE(png.size(), 24u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  const auto be32 = [&](std::size_t at) {
    return (static_cast<std::uint32_t>(static_cast<unsigned char>(png[at])) << 24) |
           (static_cast<std::uint32_t>(static_cast<unsigned char>(png[at + 1])) << 16) |
           (static_cast<std::uint32_t>(static_cast<unsigned char>(png[at + 2])) << 8) |
           static_cast<std::uint32_t>(static_cast<unsigned char>(png[at + 3]));
  };
  EXPECT_GT(be32(16), 100u);  // width
  EXPECT_GT(be32(20), 100u);  // height

  // A successful run leaves no temporary files behind.
  expect_no_temp_files(out);
  EXPECT_EQ(entries(out).size(), 3u) << join(entries(out));
}

// Camera in the loop: a small arena filmed straight down, one box in the way. The robot reaches its
// goal driven only by the pipeline; log.csv gains the estimate's columns and summary.json the
// camera's scores.
TEST(SimCommand, CameraInTheLoopDrivesTheRobotFromRenderedFrames) {
  TempDir tmp;
  const fs::path scen = tmp.path() / "small.yaml";
  write_text(scen,
             "name: small\n"
             "duration: 12\n"
             "arena: {xmin: 0, ymin: 0, xmax: 2.4, ymax: 2.0}\n"
             "camera: {height: 1.75, hfov_deg: 80, width: 800, height_px: 600, target: [1.2, 1.0]}\n"
             "obstacles:\n"
             "  - {type: box, x: 1.2, y: 0.85, size_x: 0.15, size_y: 0.2}\n"
             "vision: {latency: 0.07, tags: {min_decision_margin: 30}}  # --latency wins over the file\n"
             "robots:\n"
             "  - name: a\n"
             "    start: {x: 0.4, y: 1.0, yaw_deg: 0}\n"
             "    goal: {x: 2.0, y: 1.0}\n");
  const fs::path out = tmp.path() / "out";
  const RunResult r = run("sim " + quote(scen.string()) + " --camera --latency 0.05 --out " + quote(out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const nlohmann::json s = read_json(out / "summary.json");
  EXPECT_TRUE(s["all_reached"].get<bool>());
  EXPECT_FALSE(s["any_collision"].get<bool>());
  const auto& c = s["camera"];
  EXPECT_EQ(c["latency_s"].get<double>(), 0.05);
  EXPECT_GT(c["frames"].get<int>(), 30);
  EXPECT_LT(c["pose_rmse_m"].get<double>(), 1e-3);
  EXPECT_LT(c["yaw_rmse_deg"].get<double>(), 0.5);
  EXPECT_GE(c["detection_rate"].get<double>(), 0.99);
  // Half the rays within a 1 cm cell of the exact sensor; rays that graze the box's edges differ
  // more (the grid marks every cell an edge touches), so p95 is not bounded here.
  EXPECT_LT(c["range_error_p50_m"].get<double>(), 0.02);
  EXPECT_GT(c["range_readings"].get<int>(), 0);

  std::ifstream log(out / "log.csv");
  std::string line;
  std::getline(log, line);
  EXPECT_EQ(line, std::string(kHeader) + ",est_t,est_status,est_x,est_y,est_yaw,est_error_m,est_yaw_error_deg");
  int tracked = 0, rows = 0;
  while (std::getline(log, line)) {
    ++rows;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    if (line.back() == ',') cells.emplace_back();
    ASSERT_EQ(cells.size(), kColumns + 7) << line;
    const std::string& status = cells[kColumns + 1];
    ASSERT_TRUE(status == "tracked" || status == "predicted" || status == "lost") << line;
    if (status == "tracked") {
      ++tracked;
      EXPECT_LT(std::stod(cells[kColumns + 5]), 3e-3) << line;  // est_error_m
    }
    // Before the first frame's command the wheels are zero.
    EXPECT_TRUE(rows > 1 || std::stod(cells[V_R]) == 0.0) << line;
  }
  EXPECT_GT(tracked, rows * 9 / 10);
}

TEST(SimCommand, ABadVisionKeyIsRefusedBeforeAnyOutput) {
  TempDir tmp;
  const fs::path scen = tmp.path() / "bad.yaml";
  write_text(scen,
             "name: bad\n"
             "arena: {xmin: 0, ymin: 0, xmax: 2, ymax: 2}\n"
             "vision: {tags: {max_hamming: 3}}\n"
             "robots:\n"
             "  - {name: a, start: {x: 0.5, y: 1.0, yaw_deg: 0}, goal: {x: 1.5, y: 1.0}}\n");
  const fs::path out = tmp.path() / "out";
  const RunResult r = run("sim " + quote(scen.string()) + " --camera --out " + quote(out.string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "smbc: error: " + scen.string() + ": key 'vision.tags.max_hamming': must be 0, 1 or 2, got 3\n");
  expect_no_outputs(out);
}

TEST(SimCommand, CameraOptionsNeedTheCamera) {
  TempDir tmp;
  const RunResult r = run(sim_args("doors.yaml", tmp.path() / "out", "--latency 0.1"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--latency"), std::string::npos) << r.err;
}

// --config's controller: map applies over the scenario's (half the cruise speed: a slower arrival),
// --controller wins over a type in it, and a bad key is an error naming the file and the key.
TEST(SimCommand, ConfigAppliesOverTheScenario) {
  TempDir tmp;
  const auto time_of = [](const fs::path& dir) {
    return nlohmann::json::parse(read_text(dir / "summary.json"))["robots"][0]["time_s"].get<double>();
  };
  const auto controller_of = [](const fs::path& dir) {
    return nlohmann::json::parse(read_text(dir / "summary.json"))["controller"].get<std::string>();
  };
  ASSERT_EQ(run(sim_args("stationary.yaml", tmp.path() / "plain")).exit_code, 0);
  const fs::path slow = tmp.write("slow.yaml", "controller: {type: potential-field, v_max: 0.15}\n");
  const RunResult r = run(sim_args("stationary.yaml", tmp.path() / "slow",
                                   "--controller smc --config " + quote(slow.string())));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(controller_of(tmp.path() / "slow"), "smc");
  EXPECT_GT(time_of(tmp.path() / "slow"), 1.5 * time_of(tmp.path() / "plain"));
  ASSERT_EQ(run(sim_args("stationary.yaml", tmp.path() / "typed", "--config " + quote(slow.string()))).exit_code, 0);
  EXPECT_EQ(controller_of(tmp.path() / "typed"), "potential-field");
  const fs::path wrong = tmp.write("wrong.yaml", "controller: {v_maxx: 0.15}\n");
  const RunResult e = run(sim_args("stationary.yaml", tmp.path() / "bad", "--config " + quote(wrong.string())));
  EXPECT_EQ(e.exit_code, 2);
  expect_one_error_line(e);
  EXPECT_NE(e.err.find("wrong.yaml"), std::string::npos) << e.err;
  EXPECT_NE(e.err.find("v_maxx"), std::string::npos) << e.err;
  expect_no_outputs(tmp.path() / "bad");
}

TEST(SimCommand, SameSeedSameLog) {
  TempDir tmp;
  const RunResult a = run(sim_args("moving.yaml", tmp.path() / "a"));
  const RunResult b = run(sim_args("moving.yaml", tmp.path() / "b"));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(read_text(tmp.path() / "a" / "log.csv"), read_text(tmp.path() / "b" / "log.csv"));
}

TEST(SimCommand, SeedOption) {
  TempDir tmp;
  const RunResult r = run(sim_args("stationary.yaml", tmp.path() / "out", "--seed 7"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_json(tmp.path() / "out" / "summary.json").value("seed", -1), 7);
  const RunResult bad = run(sim_args("stationary.yaml", tmp.path() / "bad", "--seed -1"));
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
  expect_one_error_line(bad);
  EXPECT_NE(bad.err.find("--seed"), std::string::npos) << bad.err;
  expect_no_outputs(tmp.path() / "bad");
}

// ---------------------------------------------------------------------------------------------
// (b) Every controller runs and the summary names it.

TEST(SimCommand, EveryController) {
  for (const char* c : {"smc", "paper-literal", "potential-field"}) {
    SCOPED_TRACE(c);
    TempDir tmp;
    const fs::path out = tmp.path() / "out";
    const RunResult r = run(sim_args("doors.yaml", out, std::string("--controller ") + c));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    const nlohmann::json s = read_json(out / "summary.json");
    EXPECT_EQ(s.value("controller", ""), c);
    EXPECT_TRUE(fs::is_regular_file(out / "log.csv"));
    EXPECT_TRUE(fs::is_regular_file(out / "trajectory.png"));
    EXPECT_GT(read_csv(out / "log.csv").rows.size(), 1u);
  }
}

// ---------------------------------------------------------------------------------------------
// (c) --start and --goal.

TEST(SimCommand, StartAndGoalOverride) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  // doors.yaml starts at (0.5, 2.0, 0 deg) and aims at (5.5, 2.0).
  const RunResult r = run(sim_args("doors.yaml", out, "--start 0.5,1.0,90 --goal 5.5,1.5"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Csv csv = read_csv(out / "log.csv");
  ASSERT_FALSE(csv.rows.empty());
  EXPECT_DOUBLE_EQ(csv.rows.front()[X], 0.5);
  EXPECT_DOUBLE_EQ(csv.rows.front()[Y], 1.0);
  EXPECT_NEAR(csv.rows.front()[YAW], std::numbers::pi / 2.0, 1e-6);  // 90 deg
  const nlohmann::json s = read_json(out / "summary.json");
  EXPECT_EQ(s["all_reached"], true);
  // It stopped at the new goal, 0.5 m from the scenario's.
  EXPECT_LT(std::hypot(csv.rows.back()[X] - 5.5, csv.rows.back()[Y] - 1.5), 0.1);
}

TEST(SimCommand, GoalOutsideTheArena) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  const RunResult r = run(sim_args("doors.yaml", out, "--goal 7,2"));  // the arena is 6 x 4 m
  EXPECT_EQ(r.exit_code, 2);
  expect_one_error_line(r);
  EXPECT_NE(r.err.find("--goal"), std::string::npos) << r.err;
  EXPECT_TRUE(entries(out).empty()) << join(entries(out));
  EXPECT_EQ(entries(tmp.path()).size(), fs::exists(out) ? 1u : 0u) << join(entries(tmp.path()));

  // The same with an existing, empty output folder: it stays empty.
  const fs::path out2 = tmp.path() / "existing";
  fs::create_directory(out2);
  const RunResult r2 = run(sim_args("doors.yaml", out2, "--goal 7,2"));
  EXPECT_EQ(r2.exit_code, 2);
  EXPECT_TRUE(entries(out2).empty()) << join(entries(out2));
}

TEST(SimCommand, StartInsideAnObstacle) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  // doors.yaml has a circle of radius 0.25 m at (3.0, 2.0).
  const RunResult r = run(sim_args("doors.yaml", out, "--start 3.0,2.0,0"));
  EXPECT_EQ(r.exit_code, 2);
  expect_one_error_line(r);
  EXPECT_NE(r.err.find("--start"), std::string::npos) << r.err;
  EXPECT_TRUE(entries(out).empty()) << join(entries(out));
}

// ---------------------------------------------------------------------------------------------
// (d) Bad arguments.

TEST(SimCommand, UnknownController) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  const RunResult r = run(sim_args("doors.yaml", out, "--controller pid"));
  EXPECT_EQ(r.exit_code, 2);
  expect_one_error_line(r);
  EXPECT_NE(r.err.find("--controller"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("pid"), std::string::npos) << r.err;
  EXPECT_TRUE(entries(out).empty()) << join(entries(out));
}

TEST(SimCommand, MissingScenarioFile) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  const fs::path missing = tmp.path() / "no_such_scenario.yaml";
  const RunResult r = run("sim " + quote(missing.string()) + " --out " + quote(out.string()));
  EXPECT_EQ(r.exit_code, 2);
  expect_one_error_line(r);
  EXPECT_NE(r.err.find(missing.string()), std::string::npos) << r.err;
  EXPECT_TRUE(entries(out).empty()) << join(entries(out));
}

TEST(SimCommand, BadScenarioFileNamesFileAndKey) {
  TempDir tmp;
  const fs::path scenario = tmp.path() / "bad.yaml";
  {
    std::string text = read_text(kScenarios / "stationary.yaml");
    text += "colour: red\n";  // an unknown key
    std::ofstream(scenario) << text;
  }
  const fs::path out = tmp.path() / "out";
  const RunResult r = run("sim " + quote(scenario.string()) + " --out " + quote(out.string()));
  EXPECT_EQ(r.exit_code, 2);
  expect_one_error_line(r);
  EXPECT_NE(r.err.find(scenario.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("colour"), std::string::npos) << r.err;
  EXPECT_TRUE(entries(out).empty()) << join(entries(out));
}

TEST(SimCommand, StartWithTwoNumbers) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  const RunResult r = run(sim_args("doors.yaml", out, "--start 1,2"));
  EXPECT_EQ(r.exit_code, 2);
  expect_one_error_line(r);
  EXPECT_NE(r.err.find("--start"), std::string::npos) << r.err;
  EXPECT_TRUE(entries(out).empty()) << join(entries(out));
}

TEST(SimCommand, StartNotFinite) {
  for (const char* start : {"1,2,nan", "inf,2,0"}) {
    SCOPED_TRACE(start);
    TempDir tmp;
    const fs::path out = tmp.path() / "out";
    const RunResult r = run(sim_args("doors.yaml", out, std::string("--start ") + start));
    EXPECT_EQ(r.exit_code, 2);
    expect_one_error_line(r);
    EXPECT_NE(r.err.find("--start"), std::string::npos) << r.err;
    EXPECT_TRUE(entries(out).empty()) << join(entries(out));
  }
}

TEST(SimCommand, GoalNotANumber) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  const RunResult r = run(sim_args("doors.yaml", out, "--goal 5,abc"));
  EXPECT_EQ(r.exit_code, 2);
  expect_one_error_line(r);
  EXPECT_NE(r.err.find("--goal"), std::string::npos) << r.err;
  EXPECT_TRUE(entries(out).empty()) << join(entries(out));
}

TEST(SimCommand, OutUnderARegularFile) {
  TempDir tmp;
  const fs::path file = tmp.path() / "plain_file";
  std::ofstream(file) << "not a folder\n";
  const fs::path out = file / "out";
  const RunResult r = run(sim_args("doors.yaml", out));
  EXPECT_EQ(r.exit_code, 2);
  expect_one_error_line(r);
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(file), "not a folder\n");
  EXPECT_EQ(entries(tmp.path()).size(), 1u) << join(entries(tmp.path()));
}

TEST(SimCommand, NoSubcommandOrUnknownOption) {
  // No subcommand, or an unknown word: one line naming it, the subcommands and --help.
  const RunResult none = run("");
  EXPECT_EQ(none.exit_code, 2);
  expect_one_error_line(none);
  EXPECT_NE(none.err.find("a subcommand is required"), std::string::npos) << none.err;
  const RunResult word = run("frobnicate");
  EXPECT_EQ(word.exit_code, 2);
  expect_one_error_line(word);
  for (const char* says : {"unknown subcommand 'frobnicate'", "sim, compare, synth, tags, calibrate, run", "--help"})
    EXPECT_NE(word.err.find(says), std::string::npos) << word.err;
  const RunResult version = run("--version");
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_EQ(version.out.rfind("smbc ", 0), 0u) << version.out;
  TempDir tmp;
  const RunResult unknown = run(sim_args("doors.yaml", tmp.path() / "out", "--frobnicate"));
  EXPECT_EQ(unknown.exit_code, 2);
  expect_one_error_line(unknown);
  EXPECT_TRUE(entries(tmp.path() / "out").empty());
}

TEST(SimCommand, ControllerNamesAreExact) {
  // --controller takes the names of the controller kinds as they are written, nothing close to them.
  for (const char* c : {"SMC", "paper_literal", "potential"}) {
    SCOPED_TRACE(c);
    TempDir tmp;
    const RunResult r = run(sim_args("doors.yaml", tmp.path() / "out", std::string("--controller ") + c));
    EXPECT_EQ(r.exit_code, 2);
    expect_one_error_line(r);
    EXPECT_NE(r.err.find("--controller"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c), std::string::npos) << r.err;
  }
}

// ---------------------------------------------------------------------------------------------
// (e) No half-written outputs: a run that fails while writing leaves none of its outputs and no
// temporary files. Running as root, a read-only folder would not stop the writes; a folder
// standing where an output file goes does.

class FailedWrite : public ::testing::TestWithParam<const char*> {};

TEST_P(FailedWrite, LeavesNoOutputsAndNoTemporaryFiles) {
  const std::string blocked = GetParam();
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  fs::create_directories(out / blocked);  // a folder where this output file goes
  const RunResult r = run(sim_args("stationary.yaml", out));
  // Found before the run (a target that cannot be replaced is a bad --out): exit 2.
  EXPECT_EQ(r.exit_code, 2) << r.err;
  expect_one_error_line(r);
  EXPECT_NE(r.err.find("--out: '" + (out / blocked).string() + "' is in the way"), std::string::npos) << r.err;
  for (const char* f : {"log.csv", "summary.json", "trajectory.png"}) {
    if (blocked == f) {
      EXPECT_TRUE(fs::is_directory(out / f));  // untouched
      EXPECT_TRUE(fs::is_empty(out / f));
    } else {
      EXPECT_FALSE(fs::exists(out / f)) << (out / f) << " was left behind by a failed run";
    }
  }
  expect_no_temp_files(out);
  EXPECT_EQ(entries(out).size(), 1u) << "left in the output folder: " << join(entries(out));
}

INSTANTIATE_TEST_SUITE_P(SimCommand, FailedWrite, ::testing::Values("log.csv", "summary.json", "trajectory.png"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                           std::string name = info.param;
                           for (char& c : name)
                             if (c == '.') c = '_';
                           return name;
                         });

TEST(SimCommand, FailedConfigRunsLeaveNothing) {
  TempDir tmp;
  const std::vector<std::string> bad = {"--goal 7,2", "--goal 3.0,2.0", "--controller pid", "--start 1,2",
                                        "--start 0,2,0"};
  for (std::size_t i = 0; i < bad.size(); ++i) {
    SCOPED_TRACE(bad[i]);
    const fs::path out = tmp.path() / ("out" + std::to_string(i));
    fs::create_directory(out);
    const RunResult r = run(sim_args("doors.yaml", out, bad[i]));
    EXPECT_EQ(r.exit_code, 2) << r.err;
    expect_no_outputs(out);
    EXPECT_TRUE(entries(out).empty()) << join(entries(out));
  }
}

// ---------------------------------------------------------------------------------------------
// (f) The closed loop on the paper's scenarios.

class PaperScenario : public ::testing::TestWithParam<const char*> {};

TEST_P(PaperScenario, SmcReachesTheGoalWithoutCollision) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  const RunResult r = run(sim_args(std::string(GetParam()) + ".yaml", out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = read_json(out / "summary.json");
  EXPECT_EQ(s.value("controller", ""), "smc");
  EXPECT_EQ(s["all_reached"], true) << s.dump();
  EXPECT_EQ(s["any_collision"], false) << s.dump();
  ASSERT_TRUE(s["robots"].is_array());
  for (const auto& robot : s["robots"]) {
    EXPECT_EQ(robot["reached"], true);
    EXPECT_EQ(robot["collided"], false);
    EXPECT_GT(robot["min_clearance_m"].get<double>(), 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(SimCommand, PaperScenario,
                         ::testing::Values("stationary", "doors", "cluster", "passage", "moving", "spiral", "trap",
                                           "crossing", "rooms-map"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                           std::string name = info.param;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

TEST(SimCommand, PotentialFieldStallsInTheTrap) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  const RunResult r = run(sim_args("trap.yaml", out, "--controller potential-field"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = read_json(out / "summary.json");
  EXPECT_EQ(s.value("controller", ""), "potential-field");
  EXPECT_EQ(s["all_reached"], false) << s.dump();
  ASSERT_EQ(s["robots"].size(), 1u);
  EXPECT_EQ(s["robots"][0]["reached"], false);
  // It stays on the near side of the cup's bottom (x = 3.0); the goal is at x = 4.5.
  const Csv csv = read_csv(out / "log.csv");
  ASSERT_FALSE(csv.rows.empty());
  EXPECT_LT(csv.rows.back()[X], 3.0);
}

// ---------------------------------------------------------------------------------------------
// (g) smbc compare: the table, the run folders, the sweep, and its arguments.

std::string compare_args(const std::vector<std::string>& scenarios, const fs::path& out,
                         const std::string& extra = "") {
  std::string args = "compare";
  for (const auto& s : scenarios) args += " " + quote((kScenarios / s).string());
  return args + " --out " + quote(out.string()) + (extra.empty() ? "" : " " + extra);
}

// SIGINT during a long run (the door scenario with the camera in the loop): the tick in progress
// ends it, the outputs are written whole and marked interrupted, no temp file stays, exit 130.
TEST(SimCommand, SigintWritesTheRunSoFarMarkedInterrupted) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  fs::create_directories(out);
  Child c = spawn(sim_args("doors.yaml", out, "--camera"), tmp.path() / "stdout.txt", tmp.path() / "stderr.txt");
  // The log past its header: ticks have run (the header is about 200 bytes).
  ASSERT_TRUE(wait_for_temp_output(out, 1000)) << read_text(tmp.path() / "stderr.txt");
  ::kill(c.pid(), SIGINT);
  EXPECT_EQ(c.wait_exit(), 130) << read_text(tmp.path() / "stderr.txt");
  EXPECT_EQ(join(entries(out)), "log.csv, summary.json, trajectory.png");
  const auto summary = nlohmann::json::parse(read_text(out / "summary.json"));
  EXPECT_TRUE(summary["interrupted"].get<bool>());
  EXPECT_FALSE(summary["all_reached"].get<bool>());
  const double end = summary["end_time_s"].get<double>();
  EXPECT_GT(end, 0.0);
  EXPECT_LT(end, 30.0);  // the robot needs 33 s
  // The log ends at the last tick, every robot's row there.
  const Table log = read_table(out / "log.csv");
  ASSERT_FALSE(log.rows.empty());
  EXPECT_NEAR(log.number(log.rows.size() - 1, "t"), end, 0.02 + 1e-9);
  EXPECT_NE(read_text(tmp.path() / "stdout.txt").find("interrupted"), std::string::npos);
}

// SIGINT during a compare: the table is written for what ran, the cell in progress marked, the
// rest not run; exit 130. With --perturb the sweep in progress stops after its variant.
TEST(CompareCommand, SigintWritesTheTableSoFar) {
  for (const bool perturb : {false, true}) {
    SCOPED_TRACE(perturb ? "--perturb" : "single runs");
    TempDir tmp;
    const fs::path out = tmp.path() / "out";
    // A sweep of all of them takes about 1 s a scenario: 30 of them outlast the wait below.
    const std::vector<std::string> many(perturb ? 30 : 1, "spiral.yaml");
    std::vector<std::string> files = {"doors.yaml", "passage.yaml"};
    files.insert(files.end(), many.begin(), many.end());
    Child c = spawn(compare_args(files, out) + (perturb ? " --perturb" : ""), tmp.path() / "stdout.txt",
                    tmp.path() / "stderr.txt");
    if (perturb)
      std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // a sweep writes nothing before its end
    else
      ASSERT_TRUE(wait_for_temp_output(out / "doors-smc", 1000)) << read_text(tmp.path() / "stderr.txt");
    ::kill(c.pid(), SIGINT);
    EXPECT_EQ(c.wait_exit(), 130) << read_text(tmp.path() / "stderr.txt");
    const std::string table = read_text(out / "table.md");
    EXPECT_NE(table.find("interrupted"), std::string::npos) << table;
    EXPECT_EQ(table.rfind("| spiral | not run | not run | not run |\n"), table.size() - 41) << table;
    if (!perturb) {
      EXPECT_EQ(join(entries(out / "doors-smc")), "log.csv, summary.json, trajectory.png");
    }
    for (const auto& e : fs::recursive_directory_iterator(out))
      EXPECT_EQ(e.path().filename().string().find(".tmp.smbc"), std::string::npos) << e.path();
  }
}

TEST(CompareCommand, WritesTheTableAndOneRunFolderEach) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  const RunResult r = run(compare_args({"stationary.yaml"}, out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");  // no progress line: stderr is not a terminal
  EXPECT_EQ(entries(out), (std::vector<std::string>{"stationary-paper-literal", "stationary-potential-field",
                                                    "stationary-smc", "table.md"}));
  for (const char* run_dir : {"stationary-smc", "stationary-paper-literal", "stationary-potential-field"}) {
    SCOPED_TRACE(run_dir);
    EXPECT_EQ(entries(out / run_dir), (std::vector<std::string>{"log.csv", "summary.json", "trajectory.png"}));
    EXPECT_EQ(read_csv(out / run_dir / "log.csv").header, kHeader);
  }
  const std::string table = read_text(out / "table.md");
  EXPECT_EQ(table.rfind(
                "| scenario | smc | paper-literal | potential-field |\n|---|---|---|---|\n| stationary | reached, ", 0),
            0u)
      << table;
  // stdout: one line per run, then the table.
  EXPECT_NE(r.out.find("stationary [smc]: all reached, no collision"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.substr(r.out.size() - table.size()), table);
}

// Run folders come from the scenarios' names: kept inside --out whatever the name says, and
// unique when two scenarios share one.
TEST(CompareCommand, RunFoldersStayInsideOutAndAreUnique) {
  TempDir tmp;
  std::string text = read_text(kScenarios / "stationary.yaml");
  const auto at = text.find("name: stationary\n");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 16, "name: ../escaped");
  const fs::path scenario = tmp.write("escaped.yaml", text);
  const fs::path out = tmp.path() / "runs" / "out";
  const RunResult r = run("compare " + quote(scenario.string()) + " " + quote(scenario.string()) + " --out " + quote(out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(join(entries(tmp.path() / "runs")), "out");
  EXPECT_EQ(join(entries(out)), "_._escaped-2-paper-literal, _._escaped-2-potential-field, _._escaped-2-smc, "
                                "_._escaped-paper-literal, _._escaped-potential-field, _._escaped-smc, table.md");
}

TEST(CompareCommand, PerturbCountsArrivalsOverNineStarts) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  const RunResult r = run(compare_args({"stationary.yaml"}, out, "--perturb"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(entries(out), std::vector<std::string>{"table.md"});  // counts only, no run folders
  // README.md's sweep table: the default controller arrives from all nine starts, the others from
  // none, paper-literal colliding in every run, potential-field in none (it stalls).
  EXPECT_EQ(read_text(out / "table.md"),
            "| scenario | smc | paper-literal | potential-field |\n|---|---|---|---|\n| stationary | 9/9 | 0/9, 9 "
            "collided | 0/9 |\n");
}

TEST(CompareCommand, NoiseNeedsPerturb) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  const RunResult r = run(compare_args({"stationary.yaml"}, out, "--noise"));
  EXPECT_EQ(r.exit_code, 2);
  expect_one_error_line(r);
  EXPECT_NE(r.err.find("--noise"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--perturb"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

// --noise-seeds: each of the nine starts runs with seeds 1..N.
TEST(CompareCommand, NoiseSeedsSetHowManyNoisyRunsEachStartHas) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  const RunResult r = run(compare_args({"stationary.yaml"}, out, "--perturb --noise --noise-seeds 3"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string table = read_text(out / "table.md");
  EXPECT_NE(table.find("| stationary | 27/27 | 0/27, 27 collided | 0/27"), std::string::npos) << table;
  const RunResult bad = run(compare_args({"stationary.yaml"}, tmp.path() / "bad", "--perturb --noise-seeds 3"));
  EXPECT_EQ(bad.exit_code, 2);
  expect_one_error_line(bad);
  EXPECT_NE(bad.err.find("--noise-seeds"), std::string::npos) << bad.err;
}

// --config's controller: map applies over every scenario's (half the cruise speed: a slower
// arrival), and a bad key in it is an error naming the file and the key, before any run.
TEST(CompareCommand, ConfigAppliesOverEveryScenario) {
  TempDir tmp;
  const fs::path plain = tmp.path() / "plain", slow = tmp.path() / "slow", bad = tmp.path() / "bad";
  ASSERT_EQ(run(compare_args({"stationary.yaml"}, plain)).exit_code, 0);
  const fs::path config = tmp.write("slow.yaml", "controller: {v_max: 0.15}\n");
  const RunResult r = run(compare_args({"stationary.yaml"}, slow, "--config " + quote(config.string())));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto time_of = [](const fs::path& dir) {
    return nlohmann::json::parse(read_text(dir / "stationary-smc" / "summary.json"))["robots"][0]["time_s"].get<double>();
  };
  EXPECT_GT(time_of(slow), 1.5 * time_of(plain));
  const fs::path wrong = tmp.write("wrong.yaml", "controller: {v_maxx: 0.15}\n");
  const RunResult e = run(compare_args({"stationary.yaml"}, bad, "--config " + quote(wrong.string())));
  EXPECT_EQ(e.exit_code, 2);
  expect_one_error_line(e);
  EXPECT_NE(e.err.find("wrong.yaml"), std::string::npos) << e.err;
  EXPECT_NE(e.err.find("v_maxx"), std::string::npos) << e.err;
  EXPECT_FALSE(fs::exists(bad));
}

TEST(CompareCommand, MissingScenarioFileRunsNothing) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  const RunResult r = run(compare_args({"stationary.yaml", "no_such.yaml"}, out));
  EXPECT_EQ(r.exit_code, 2);
  expect_one_error_line(r);
  EXPECT_NE(r.err.find("no_such.yaml"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out)) << join(entries(out));
}

}  // namespace
