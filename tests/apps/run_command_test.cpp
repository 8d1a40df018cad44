// smbc run end to end: on the sample recording (commands against the controller on the true
// poses), live through a GStreamer pipeline that plays the sample at its real rate (stopped by
// SIGINT: the last command on every sink is zero), its window driven by keys and a click in a
// private X server, closed loop against `smbc sim --serve`, and bad input (one line, exit 2, no
// outputs).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <pty.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <map>
#include <thread>
#include <nlohmann/json.hpp>
#include <opencv2/videoio.hpp>

#include "closed_loop.hpp"
#include "mosquitto_broker.hpp"
#include "smbc/calibration/camera_model.hpp"
#include "smbc/control/controller.hpp"
#include "smbc/control/plant.hpp"
#include "smbc/core/angle.hpp"
#include "smbc/io/receivers.hpp"
#include "smbc/sim/range_sensor.hpp"
#include "smbc/sim/scenario.hpp"
#include "test_support.hpp"

namespace {

using namespace smbc;
using test::Child;
using test::quote;
using test::spawn;
using test::UdpListener;
using test::TempDir;
namespace fs = std::filesystem;

const fs::path kSample = fs::path(SMBC_SOURCE_DIR) / "datasets/samples/doors";

std::string sample_args(const fs::path& out) {
  return "run --video " + quote((kSample / "doors.mp4").string()) + " --calib " +
         quote((kSample / "camera.yaml").string()) + " --config " + quote((kSample / "robots.yaml").string()) +
         " --out " + quote(out.string());
}

// One run on the sample, shared by the tests that read its outputs.
class RunOnSample : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    // No overlay here (the live run below checks it): encoding 301 frames of H.264 would double
    // the run's time.
    result_ = new test::RunResult(test::run(sample_args(dir_->path() / "out") + " --no-overlay --send " +
                                            quote("csv:" + (dir_->path() / "commands.csv").string()) +
                                            " --send jsonl:-"));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete dir_;
  }
  static fs::path out() { return dir_->path() / "out"; }
  static TempDir* dir_;
  static test::RunResult* result_;
};
TempDir* RunOnSample::dir_ = nullptr;
test::RunResult* RunOnSample::result_ = nullptr;

TEST_F(RunOnSample, WritesTheWholeOutputSet) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  EXPECT_EQ(test::join(test::entries(out())), "log.csv, summary.json");
  const auto summary = nlohmann::json::parse(test::read_text(out() / "summary.json"));
  const test::Table gt = test::read_table(kSample / "groundtruth.csv");
  EXPECT_EQ(summary["frames"].get<std::size_t>(), gt.rows.size());
  EXPECT_EQ(summary["end"], "end_of_input");
  EXPECT_FALSE(summary["interrupted"].get<bool>());
  EXPECT_GE(summary["robots"][0]["detection_rate"].get<double>(), 0.99);
  EXPECT_GT(summary["latency_ms"]["p50"].get<double>(), 0.0);
  EXPECT_LE(summary["latency_ms"]["p50"].get<double>(), summary["latency_ms"]["p99"].get<double>());
  const test::Table log = test::read_table(out() / "log.csv");
  EXPECT_EQ(log.rows.size(), gt.rows.size());
}

// Every sink's last command is zero (the end of the file), and the sinks carry what the log says.
TEST_F(RunOnSample, TheLastCommandOnEverySinkIsZero) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const test::Table csv = test::read_table(dir_->path() / "commands.csv");
  const test::Table log = test::read_table(out() / "log.csv");
  ASSERT_EQ(csv.rows.size(), log.rows.size() + 1);
  const std::size_t last = csv.rows.size() - 1;
  EXPECT_EQ(csv.cell(last, "status"), "stopped");
  EXPECT_EQ(csv.number(last, "v_R"), 0.0);
  EXPECT_EQ(csv.number(last, "v_L"), 0.0);
  for (std::size_t i = 0; i < log.rows.size(); ++i) EXPECT_EQ(csv.number(i, "v_R"), log.number(i, "v_R")) << i;
  std::vector<nlohmann::json> lines;
  std::stringstream ss(result_->out);
  for (std::string line; std::getline(ss, line);) lines.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(lines.size(), csv.rows.size());
  EXPECT_EQ(lines.back()["status"], "stopped");
  EXPECT_EQ(lines.back()["v_L"].get<double>(), 0.0);
  EXPECT_EQ(lines.back()["robot"], "agent");
}

// The commands against the controller's on the true poses: the same controller stepped at the
// frames' times on the ground truth's poses with exact ranges on the sample's world. The sliding-
// mode motion controller switches its wheel speeds between their limits (chattering) on pose
// differences as small as the pipeline's (0.6 mm, 0.35 degrees), so single ticks' wheel speeds do
// not compare; what does: the behaviours' output (phi_ref, v_ref, smooth in the pose and the
// ranges) and the wheel speeds averaged over 10 frames (the equivalent control of sliding-mode
// theory, what moves the robot).
TEST_F(RunOnSample, CommandsFollowTheControllerOnTheTruePoses) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const sim::Scenario sc = sim::load_scenario(kSample / "scenario.yaml");
  const test::Table gt = test::read_table(kSample / "groundtruth.csv");
  const test::Table log = test::read_table(out() / "log.csv");
  ASSERT_EQ(log.rows.size(), gt.rows.size());
  control::Controller ctl(sc.controller, sc.robots[0].config);
  sim::RangeSensorParams exact;
  static_cast<core::RayLayout&>(exact) = sc.sensor;
  std::mt19937_64 unused;
  std::vector<double> phi_errors, v_errors, truth_right, truth_left, run_right, run_left;
  double prev_t = 0.0;
  control::Pose2 prev_pose;
  for (std::size_t i = 0; i < gt.rows.size(); ++i) {
    const double t = gt.number(i, "t_pose");
    const auto scan = sim::sense(sc.world, t, {gt.number(i, "x"), gt.number(i, "y"), gt.number(i, "yaw")}, exact, {}, unused);
    control::ControlInput in;
    in.t = t;
    in.dt = i == 0 ? 1.0 / 30.0 : t - prev_t;
    in.pose = {gt.number(i, "x"), gt.number(i, "y"), gt.number(i, "yaw")};
    in.goal = sc.robots[0].goal;
    in.ranges = scan;
    // As the pipeline does on a recording: the robot's own motion since the last frame.
    if (i > 0)
      in.applied = control::wheel_speeds_between(prev_pose, in.pose, t - prev_t, sc.robots[0].config);
    const auto truth = ctl.step(in);
    prev_t = t;
    prev_pose = in.pose;
    ASSERT_EQ(log.cell(i, "status"), "tracked") << "frame " << i;
    phi_errors.push_back(std::abs(core::wrap_angle(truth.trace.phi_ref - log.number(i, "phi_ref"))));
    v_errors.push_back(std::abs(truth.trace.v_ref - log.number(i, "v_ref")));
    truth_right.push_back(truth.wheels.right);
    truth_left.push_back(truth.wheels.left);
    run_right.push_back(log.number(i, "v_R"));
    run_left.push_back(log.number(i, "v_L"));
  }
  std::vector<double> wheel_errors;
  const std::size_t window = 10;
  for (std::size_t i = 0; i + window <= truth_right.size(); ++i) {
    double dr = 0.0, dl = 0.0;
    for (std::size_t k = i; k < i + window; ++k) {
      dr += truth_right[k] - run_right[k];
      dl += truth_left[k] - run_left[k];
    }
    wheel_errors.push_back(std::max(std::abs(dr), std::abs(dl)) / window);
  }
  auto stats = [](const char* what, std::vector<double>& e, double p50_max, double p95_max) {
    std::sort(e.begin(), e.end());
    const double p50 = e[e.size() / 2], p95 = e[e.size() * 95 / 100];
    std::cerr << what << ": median " << p50 << ", p95 " << p95 << ", max " << e.back() << "\n";
    EXPECT_LE(p50, p50_max) << what;
    EXPECT_LE(p95, p95_max) << what;
  };
  stats("phi_ref (rad)", phi_errors, 0.02, 0.25);
  stats("v_ref (m/s)", v_errors, 0.005, 0.02);
  stats("wheel speeds over 10 frames (m/s)", wheel_errors, 0.05, 0.1);
}

// The live path: a GStreamer pipeline plays the sample at its real rate (appsink sync), smbc run
// sends to UDP, CSV, a serial line (a pseudo-terminal, with the robot's link template) and MQTT (a
// real broker); SIGINT after about a second: exit 130, zero last on every sink, outputs whole.
TEST(RunLive, GStreamerSourceStopsOnSigintWithZeroOnEverySink) {
  if (!test::mosquitto_available()) GTEST_SKIP() << test::kNoMosquitto;
  TempDir tmp;
  UdpListener udp;
  test::MosquittoBroker broker;
  io::MqttCommandReceiver mqtt("127.0.0.1", broker.port(), "table");
  int master = -1, slave = -1;
  ASSERT_EQ(::openpty(&master, &slave, nullptr, nullptr, nullptr), 0);
  const std::string tty = ::ttyname(slave);
  // The sample's robots.yaml with a serial line for its robot.
  std::string config = test::read_text(kSample / "robots.yaml");
  config += "    link: {template: 'L{v_L:.3f} R{v_R:.3f}\\n', units: m/s}\n";
  const fs::path robots = tmp.write("robots.yaml", config);
  const std::string pipeline = "filesrc location=" + (kSample / "doors.mp4").string() +
                               " ! qtdemux ! avdec_h264 ! videoconvert ! video/x-raw,format=BGR ! appsink sync=true";
  const fs::path csv = tmp.path() / "commands.csv";
  Child c = spawn("run --camera " + quote(pipeline) + " --calib " + quote((kSample / "camera.yaml").string()) +
                      " --config " + quote(robots.string()) + " --out " + quote((tmp.path() / "out").string()) +
                      " --no-window --send udp://127.0.0.1:" + std::to_string(udp.port) + " --send " +
                      quote("csv:" + csv.string()) + " --send " + quote("serial://" + tty + "?baud=115200") +
                      " --send mqtt://127.0.0.1:" + std::to_string(broker.port()) + "/table",
                  tmp.path() / "stdout.txt", tmp.path() / "stderr.txt");
  // About a second of frames at 30 fps, then SIGINT.
  const auto first = udp.receive(10000, 30);
  ASSERT_GE(first.size(), 30u) << test::read_text(tmp.path() / "stderr.txt");
  ::kill(c.pid(), SIGINT);
  EXPECT_EQ(c.wait_exit(), 130) << test::read_text(tmp.path() / "stderr.txt");
  // UDP.
  const auto rest = udp.receive(200);
  ASSERT_FALSE(rest.empty());
  EXPECT_EQ(rest.back()["status"], "stopped");
  EXPECT_EQ(rest.back()["v_R"].get<double>(), 0.0);
  EXPECT_EQ(rest.back()["wheel_L"].get<double>(), 0.0);
  std::size_t moving = 0;
  for (const auto& m : first) moving += m["v_R"].get<double>() != 0.0 ? 1 : 0;
  EXPECT_GT(moving, 0u) << "no command moved the robot";
  // CSV.
  const test::Table cmds = test::read_table(csv);
  ASSERT_FALSE(cmds.rows.empty());
  EXPECT_EQ(cmds.cell(cmds.rows.size() - 1, "status"), "stopped");
  EXPECT_EQ(cmds.number(cmds.rows.size() - 1, "v_L"), 0.0);
  // Serial: a line per frame, the last one zero.
  std::string lines;
  std::array<char, 4096> buf{};
  ::fcntl(master, F_SETFL, O_NONBLOCK);
  for (ssize_t n; (n = ::read(master, buf.data(), buf.size())) > 0;) lines.append(buf.data(), static_cast<std::size_t>(n));
  ::close(master);
  ::close(slave);
  ASSERT_GE(lines.size(), 15u);
  EXPECT_EQ(lines.substr(lines.size() - 15), "\nL0.000 R0.000\n") << lines.substr(lines.size() - 100);
  // MQTT: the robot's topic, the last command zero.
  std::vector<io::RobotCommand> got;
  for (const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
       std::chrono::steady_clock::now() < deadline && (got.empty() || got.back().status != "stopped");) {
    for (auto& m : mqtt.poll()) got.push_back(m);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_FALSE(got.empty());
  EXPECT_EQ(got.back().robot, "agent");
  EXPECT_EQ(got.back().status, "stopped");
  EXPECT_EQ(got.back().v_L, 0.0);
  // The outputs, whole.
  const auto summary = nlohmann::json::parse(test::read_text(tmp.path() / "out/summary.json"));
  EXPECT_TRUE(summary["interrupted"].get<bool>());
  EXPECT_TRUE(summary["live"].get<bool>());
  EXPECT_GE(summary["frames"].get<int>(), 30);
  EXPECT_EQ(test::join(test::entries(tmp.path() / "out")), "log.csv, overlay.mp4, summary.json");
  // The overlay has a frame for every frame processed.
  cv::VideoCapture overlay((tmp.path() / "out/overlay.mp4").string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(overlay.isOpened());
  EXPECT_EQ(static_cast<int>(overlay.get(cv::CAP_PROP_FRAME_COUNT)), summary["frames"].get<int>());
}

// Whether PROGRAM is on the PATH.
bool on_path(const std::string& program) {
  return std::system(("command -v " + program + " >/dev/null 2>&1").c_str()) == 0;
}

// What a shell command prints on stdout (trailing newline dropped).
std::string output_of(const std::string& command) {
  std::string out;
  if (FILE* pipe = ::popen(command.c_str(), "r")) {
    std::array<char, 256> buf{};
    for (std::size_t n; (n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0;) out.append(buf.data(), n);
    ::pclose(pipe);
  }
  while (!out.empty() && out.back() == '\n') out.pop_back();
  return out;
}

// A private X server (Xvfb, no window manager) for a window test; its display name once it is ready.
class VirtualDisplay {
 public:
  VirtualDisplay() {
    const fs::path ready = dir_.path() / "display";
    // -displayfd: Xvfb picks a free display and writes its number once it accepts clients.
    server_ = test::spawn_shell("exec Xvfb -displayfd 1 -screen 0 1600x1000x24 -nolisten tcp >" + quote(ready.string()) +
                                " 2>/dev/null");
    for (int i = 0; i < 500 && name_.empty(); ++i) {
      const std::string n = test::read_text(ready);
      if (!n.empty() && n.back() == '\n') name_ = ":" + n.substr(0, n.size() - 1);
      else std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  const std::string& name() const { return name_; }  // empty: it did not start within 5 s
  // `xdotool ARGS` on this display; what it prints.
  std::string xdotool(const std::string& args) const {
    return output_of("DISPLAY=" + name_ + " timeout 10 xdotool " + args + " 2>/dev/null");
  }

 private:
  TempDir dir_;
  Child server_;
  std::string name_;
};

// The live window, driven as a user does, with keys and a click in a real X server: 2 selects the
// second robot, a click sets its goal on the floor (the first robot's goal stays), space stops all
// and space resumes, q quits (exit 0, zero commands last).
TEST(RunWindow, KeysAndAClickDriveTheRun) {
  if (!on_path("Xvfb") || !on_path("xdotool")) GTEST_SKIP() << "Xvfb or xdotool is not installed; run scripts/setup";
  // Qt's own allocations at exit, and a GUI in real time: not run under the sanitizers.
  if (SMBC_SANITIZED) GTEST_SKIP() << "window test: not run under the sanitizers";
  TempDir tmp;
  VirtualDisplay display;
  ASSERT_FALSE(display.name().empty()) << "Xvfb did not start";
  // The sample's robot and a second one whose tag is not in the video (lost: zero commands).
  std::string config = test::read_text(kSample / "robots.yaml");
  config += R"(  - name: "other"
    goal: {x: 1, y: 3}
    robot: {axle_length: 0.2, wheel_radius: 0.03, body_radius: 0.1, max_wheel_speed: 0.4, max_wheel_accel: 2}
    tag: {family: "tag36h11", id: 9, size: 0.08, offset: [0, 0], yaw_deg: 0}
)";
  const fs::path robots = tmp.write("robots.yaml", config);
  const std::string pipeline = "filesrc location=" + (kSample / "doors.mp4").string() +
                               " ! qtdemux ! avdec_h264 ! videoconvert ! video/x-raw,format=BGR ! appsink sync=true";
  const fs::path csv = tmp.path() / "commands.csv";
  Child c = test::spawn_shell("DISPLAY=" + display.name() + " XDG_RUNTIME_DIR=" + quote(tmp.path().string()) + " exec " +
                              quote(SMBC_EXE) + " run --camera " + quote(pipeline) + " --calib " +
                              quote((kSample / "camera.yaml").string()) + " --config " + quote(robots.string()) +
                              " --no-overlay --out " + quote((tmp.path() / "out").string()) + " --send " +
                              quote("csv:" + csv.string()) + " >/dev/null 2>" + quote((tmp.path() / "stderr.txt").string()));
  const std::string window = display.xdotool("search --sync --name '^smbc run$'");
  ASSERT_FALSE(window.empty()) << "no window: " << test::read_text(tmp.path() / "stderr.txt");
  // Where the floor point (3, 1) is in the image: a click there is a goal at (3, 1).
  const auto camera = calibration::load_camera_yaml(kSample / "camera.yaml");
  const auto px = camera.project(Eigen::Vector3d(3.0, 1.0, 0.0));
  ASSERT_TRUE(px.has_value());
  const auto pause = [] { std::this_thread::sleep_for(std::chrono::milliseconds(500)); };
  pause();
  display.xdotool("key --window " + window + " 2");
  pause();
  display.xdotool("mousemove --window " + window + " " + std::to_string(std::lround(px->x())) + " " +
                  std::to_string(std::lround(px->y())) + " click 1");
  pause();
  display.xdotool("key --window " + window + " space");
  pause();
  display.xdotool("key --window " + window + " space");
  pause();
  display.xdotool("key --window " + window + " q");
  EXPECT_EQ(c.wait_exit(), 0) << test::read_text(tmp.path() / "stderr.txt");

  const auto summary = nlohmann::json::parse(test::read_text(tmp.path() / "out/summary.json"));
  EXPECT_EQ(summary["end"], "quit");
  const auto& agent = summary["robots"][0]["goal"];
  EXPECT_EQ(agent[0].get<double>(), 5.5);
  EXPECT_EQ(agent[1].get<double>(), 2.0);
  const auto& other = summary["robots"][1]["goal"];
  EXPECT_NEAR(other[0].get<double>(), 3.0, 0.015);
  EXPECT_NEAR(other[1].get<double>(), 1.0, 0.015);
  // The log: the other robot's goal moves once; the agent's commands stop in one block of frames
  // and resume after it.
  const test::Table log = test::read_table(tmp.path() / "out/log.csv");
  std::string agent_statuses;  // one letter per frame: s stopped, m moving (a command not zero)
  int goal_changes = 0;
  double last_goal_x = 1.0;
  for (std::size_t r = 0; r < log.rows.size(); ++r) {
    if (log.cell(r, "robot") == "other") {
      goal_changes += log.number(r, "goal_x") != last_goal_x ? 1 : 0;
      last_goal_x = log.number(r, "goal_x");
    } else if (log.cell(r, "command") == "stopped") {
      agent_statuses += 's';
    } else if (log.number(r, "v_R") != 0.0 || log.number(r, "v_L") != 0.0) {
      agent_statuses += 'm';
    }
  }
  EXPECT_EQ(goal_changes, 1);
  const auto first_stop = agent_statuses.find('s');
  ASSERT_NE(first_stop, std::string::npos) << "space did not stop the robots";
  const auto resumed = agent_statuses.find('m', first_stop);
  ASSERT_NE(resumed, std::string::npos) << "space did not resume the robots";
  EXPECT_EQ(agent_statuses.find('s', resumed), std::string::npos) << agent_statuses;
  EXPECT_GE(resumed - first_stop, 5u) << "stopped for about half a second at 30 fps";
  std::cerr << "the click set (" << other[0] << ", " << other[1] << "); stopped for " << resumed - first_stop
            << " frames\n";
  const test::Table cmds = test::read_table(csv);
  ASSERT_FALSE(cmds.rows.empty());
  EXPECT_EQ(cmds.cell(cmds.rows.size() - 1, "status"), "stopped");
  EXPECT_EQ(cmds.number(cmds.rows.size() - 1, "v_R"), 0.0);
}

// A video damaged in the middle plays up to the damage; FFmpeg's own lines about the bad packets
// ("[h264 @ 0x...] Invalid NAL unit size") do not reach stderr.
TEST(RunBadInput, DamagedVideoPlaysWithoutLibraryChatter) {
  TempDir tmp;
  std::string mp4 = test::read_text(kSample / "doors.mp4");
  ASSERT_GT(mp4.size(), 30300u);
  for (std::size_t i = 0; i < 300; ++i) mp4[30000 + i] = static_cast<char>((i * 37) % 256);
  const fs::path video = tmp.write("damaged.mp4", mp4), out = tmp.path() / "out";
  const auto r = test::run("run --video " + quote(video.string()) + " --calib " +
                           quote((kSample / "camera.yaml").string()) + " --config " +
                           quote((kSample / "robots.yaml").string()) + " --no-overlay --out " + quote(out.string()));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find('['), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(out / "summary.json"));
}

}  // namespace
