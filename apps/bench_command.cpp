// smbc bench barn: the BARN challenge's task on its 50 test worlds (sim/barn.hpp); smbc bench suite:
// seeded suites of our own (sim/suites.hpp). Every world a simulator run on all cores
// (sim/batch.hpp), scored as the challenge scores it. Everything the command reads (maps, path
// lengths, --config, the options) is checked before the first run; the outputs are committed
// together, also when SIGINT or SIGTERM cut the batch short.
#include "bench_command.hpp"

#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <numbers>
#include <regex>
#include <sstream>

#include "arguments.hpp"
#include "interrupt.hpp"
#include "smbc/core/angle.hpp"
#include "smbc/core/atomic_file.hpp"
#include "smbc/core/format.hpp"
#include "smbc/core/progress.hpp"
#include "smbc/sim/barn.hpp"
#include "smbc/sim/batch.hpp"
#include "smbc/sim/suites.hpp"
#include "smbc/sim/trajectory_plot.hpp"

namespace smbc::apps {

namespace {

namespace fs = std::filesystem;

// What both benchmarks take.
struct BenchOptions {
  std::string controller = "smc";
  std::string config;  // controller: and robot: over the defaults
  unsigned jobs = 0;
  std::string out;
  std::string figures = "none";  // none, failed, all: trajectory figures in OUT/figures
};

struct BarnOptions : BenchOptions {
  std::string maps;
  std::vector<int> worlds;
  std::string path_lengths;  // empty: MAPS/../paths/path_lengths.csv
  double robot_radius = 0.25;
  std::string sensor = "ring";
  double v_max = 0.5;
  bool radius_given = false, v_max_given = false;
};

struct SuiteOptions : BenchOptions {
  std::string suite;
  int count = 20;
  std::int64_t seed = 1;
};

// --sensor: "ring" (360 rays over the full circle, 3 m), "lidar270" (the challenge Jackal's 720
// beams over 270 degrees, cut to the same 3 m) or FOV_DEG:RAYS:RANGE_M.
sim::RangeSensorParams parse_sensor(const std::string& spec, std::string& problem) {
  sim::RangeSensorParams s;
  s.max_range = 3.0;
  if (spec == "ring") {
    s.rays = 360;
    s.fov = 2.0 * std::numbers::pi;
    return s;
  }
  if (spec == "lidar270") {
    s.rays = 720;
    s.fov = core::deg_to_rad(270.0);
    return s;
  }
  static const std::regex form(R"(([0-9.]+):([0-9]+):([0-9.]+))");
  std::smatch m;
  double fov_deg = 0.0;
  if (!std::regex_match(spec, m, form) || !detail::parse_finite(m[1], fov_deg) ||
      !detail::parse_finite(m[3], s.max_range)) {
    problem = "must be ring, lidar270 or FOV_DEG:RAYS:RANGE_M (e.g. 270:720:3), got '" + core::quoted_value(spec) + "'";
    return s;
  }
  s.fov = core::deg_to_rad(fov_deg);
  s.rays = m[2].length() > 6 ? core::kMaxRays + 1 : std::stoi(m[2]);
  try {
    sim::validate(s);
  } catch (const core::InputError& e) {
    problem = e.what();
  }
  if (fov_deg <= 0.0 || fov_deg > 360.0) problem = "the field of view must be in (0, 360] degrees, got " + m[1].str();
  return s;
}

// The headline robot of the issue: a Jackal-sized disc (axle 0.43 m, wheels up to 1 m/s).
sim::Scenario barn_base(const BarnOptions& o, const sim::RangeSensorParams& sensor) {
  sim::Scenario base;
  base.dt = 0.02;
  base.sensor = sensor;
  base.controller.kind = *control::parse_controller_kind(o.controller);
  base.controller.velocity.v_max = o.v_max;
  // OA's distance addition starts 0.15 m beyond the body (0.4 m at the headline radius, the default).
  base.controller.oa.d_safe = o.robot_radius + 0.15;
  sim::RobotSpec robot;
  robot.config.axle_length = 0.43;
  robot.config.wheel_radius = 0.098;
  robot.config.body_radius = o.robot_radius;
  robot.config.max_wheel_speed = 1.0;
  robot.config.max_wheel_accel = 2.0;
  base.robots = {robot};
  return base;
}

// The headline defaults, then --config's maps, then the options given on the command line.
sim::Scenario barn_setup(const BarnOptions& o, const sim::RangeSensorParams& sensor) {
  sim::Scenario base = barn_base(o, sensor);
  if (o.config.empty()) {
    control::validate(base.controller, base.robots.front().config);  // the options' ranges keep it valid
    return base;
  }
  control::RobotConfig& robot = base.robots.front().config;
  sim::read_tuning_file(o.config, base.controller, robot);
  if (o.radius_given) robot.body_radius = o.robot_radius;
  if (o.v_max_given) base.controller.velocity.v_max = o.v_max;
  try {
    control::validate(base.controller, robot);
  } catch (const core::InputError& e) {
    core::fail_input(e.key() + ": " + e.problem() + " (with --config " + o.config + " and the options given)");
  }
  return base;
}

std::string world_file_name(int world) {
  std::ostringstream name;
  name << "barn_" << std::setw(3) << std::setfill('0') << world << ".map";
  return name.str();
}

// Every barn_NNN.map in the folder, by number.
std::vector<int> all_worlds(const fs::path& dir) {
  static const std::regex form(R"(barn_([0-9]{1,6})\.map)");
  std::vector<int> worlds;
  for (const auto& entry : fs::directory_iterator(dir)) {
    std::smatch m;
    const std::string name = entry.path().filename().string();
    if (std::regex_match(name, m, form)) worlds.push_back(std::stoi(m[1]));
  }
  std::sort(worlds.begin(), worlds.end());
  if (worlds.empty()) core::fail_argument("--maps", "'" + dir.string() + "' holds no barn_NNN.map file");
  return worlds;
}

// One episode of a benchmark: a world, its reference and, once run, the outcome of all its robots.
struct Row {
  std::string world;
  double optimal_time_s = 0.0;  // t_opt of the metric
  double shortest_m = 0.0;      // m, the reference path (mean over robots)
  bool reached = false;         // every robot
  bool collided = false;        // any robot
  double time_s = 0.0;          // s, the last robot's
  double path_length_m = 0.0;   // m, mean over robots
  bool success() const { return reached && !collided; }
  bool timeout() const { return !reached && !collided; }
  double metric() const { return sim::barn_metric(success(), time_s, optimal_time_s); }
};

Row with_result(Row row, const sim::SimResult& res) {
  row.reached = res.all_reached();
  row.collided = res.any_collision();
  for (const sim::RobotResult& r : res.robots) {
    row.time_s = std::max(row.time_s, r.time_s);
    row.path_length_m += r.path_length_m / static_cast<double>(res.robots.size());
  }
  return row;
}

std::string results_csv(const std::vector<Row>& rows) {
  std::ostringstream csv;
  csv << "world,success,collided,timeout,time_s,path_length_m,metric\n";
  for (const Row& r : rows)
    csv << r.world << ',' << r.success() << ',' << r.collided << ',' << r.timeout() << ','
        << core::format_number(r.time_s, 6) << ',' << core::format_number(r.path_length_m, 6) << ','
        << core::format_number(r.metric(), 6) << '\n';
  return csv.str();
}

// Rates, mean time over successes, mean metric and mean path ratio (path / reference, successes) of rows.
nlohmann::json rates(const std::vector<const Row*>& rows) {
  nlohmann::json j;
  const double n = static_cast<double>(rows.size());
  int success = 0, collided = 0, timeout = 0;
  double time_sum = 0.0, metric_sum = 0.0, ratio_sum = 0.0;
  for (const Row* r : rows) {
    success += r->success();
    collided += r->collided;
    timeout += r->timeout();
    metric_sum += r->metric();
    if (r->success()) {
      time_sum += r->time_s;
      ratio_sum += r->path_length_m / r->shortest_m;
    }
  }
  const auto per = [&](double v, double count) { return count > 0 ? nlohmann::json(v / count) : nlohmann::json(); };
  j["episodes"] = rows.size();
  j["success_rate"] = per(success, n);
  j["collision_rate"] = per(collided, n);
  j["timeout_rate"] = per(timeout, n);
  j["mean_time_s"] = per(time_sum, success);
  j["mean_metric"] = per(metric_sum, n);
  j["mean_path_ratio"] = per(ratio_sum, success);
  return j;
}

nlohmann::json robot_json(const sim::Scenario& sc) {
  const control::RobotConfig& rc = sc.robots.front().config;
  return {{"body_radius_m", rc.body_radius},         {"axle_length_m", rc.axle_length},
          {"max_wheel_speed_mps", rc.max_wheel_speed}, {"max_wheel_accel_mps2", rc.max_wheel_accel},
          {"v_max_mps", sc.controller.velocity.v_max}};
}

nlohmann::json sensor_json(const sim::RangeSensorParams& s) {
  return {{"rays", s.rays},
          {"fov_deg", core::rad_to_deg(std::min(s.fov, 2.0 * std::numbers::pi))},
          {"max_range_m", s.max_range}};
}

// The figure of one world's run: run again alone (a run is deterministic), its paths recorded.
std::vector<uchar> world_figure(const sim::Scenario& sc, const Row& row) {
  std::vector<std::vector<sim::PathSample>> paths(sc.robots.size());
  sim::Simulation sim(sc);
  const sim::SimResult res =
      sim.run([&](const sim::TickRecord& r) { paths[r.robot].push_back({r.pose.position(), r.trace.a}); });
  const std::string outcome = row.success() ? "success" : row.collided ? "collision" : "timeout";
  const std::string caption = sc.name + " | " + std::string(control::to_string(sc.controller.kind)) + " | " +
                              outcome + " | t = " + core::format_number(res.end_time, 4) + " s";
  std::vector<uchar> png;
  cv::imencode(".png", sim::plot_trajectories(sc, paths, res.end_time, caption, 60.0), png);
  return png;
}

// Runs the episodes on all cores and writes results.csv, summary.json (`meta` plus the rates, and
// with `halves` the rates of the even episodes, tuned on, and the odd ones, held out) and the
// figures, all committed together; then the stdout line. SIGINT/SIGTERM: what finished, marked.
void run_and_write(const std::string& label, const std::vector<sim::Scenario>& scenarios, const std::vector<Row>& planned,
                   nlohmann::json meta, bool halves, const BenchOptions& o) {
  const fs::path out(o.out);
  core::check_output_dir(out, {"results.csv", "summary.json"});
  if (o.figures != "none") core::check_output_dir(out / "figures", {});
  InterruptGuard guard;
  core::Progress progress(label, scenarios.size(), "worlds");
  const auto results = sim::run_batch(
      scenarios, o.jobs, [] { return InterruptGuard::signal() != 0; }, [&](std::size_t done) { progress.update(done); });
  progress.clear();

  std::vector<Row> rows;
  std::vector<std::size_t> ran;  // index into scenarios of every row
  std::vector<const Row*> all_rows, even, odd;
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (!results[i]) continue;
    rows.push_back(with_result(planned[i], *results[i]));
    ran.push_back(i);
  }
  for (std::size_t r = 0; r < rows.size(); ++r) {
    all_rows.push_back(&rows[r]);
    (ran[r] % 2 == 0 ? even : odd).push_back(&rows[r]);
  }
  const int signal = InterruptGuard::signal();
  nlohmann::json summary = std::move(meta);
  summary["controller"] = control::to_string(scenarios.front().controller.kind);  // --config's type wins
  summary["worlds_planned"] = planned.size();
  summary["worlds_run"] = rows.size();
  summary["interrupted"] = signal != 0;
  summary.update(rates(all_rows));
  if (halves) {
    summary["tune"] = rates(even);
    summary["held_out"] = rates(odd);
  }

  core::make_output_dir(out);
  std::vector<std::unique_ptr<core::AtomicFile>> files;
  if (o.figures != "none" && !signal) {
    core::make_output_dir(out / "figures");
    for (std::size_t r = 0; r < rows.size(); ++r) {
      if (o.figures == "failed" && rows[r].success()) continue;
      const std::vector<uchar> png = world_figure(scenarios[ran[r]], rows[r]);
      files.push_back(std::make_unique<core::AtomicFile>(out / "figures" / ("world_" + rows[r].world + ".png")));
      files.back()->stream().write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
    }
  }
  files.push_back(std::make_unique<core::AtomicFile>(out / "results.csv"));
  files.back()->stream() << results_csv(rows);
  files.push_back(std::make_unique<core::AtomicFile>(out / "summary.json"));
  files.back()->stream() << summary.dump(2) << '\n';
  std::vector<core::AtomicFile*> all;
  for (const auto& f : files) all.push_back(f.get());
  core::AtomicFile::commit_all(all);
  const auto rate = [&](const char* key) {
    return summary[key].is_null() ? std::string("-") : core::format_number(summary[key].get<double>(), 3);
  };
  std::cout << label << ": " << rows.size() << "/" << planned.size() << " worlds, success " << rate("success_rate")
            << ", collision " << rate("collision_rate") << ", timeout " << rate("timeout_rate") << ", metric "
            << rate("mean_metric") << " (" << (out / "results.csv").string() << ")\n";
  if (signal) throw Interrupted(signal);
}

void run_barn(const BarnOptions& o) {
  std::string problem;
  const sim::RangeSensorParams sensor = parse_sensor(o.sensor, problem);
  if (!problem.empty()) core::fail_argument("--sensor", problem);
  const sim::Scenario base = barn_setup(o, sensor);
  const fs::path maps(o.maps);
  const std::vector<int> worlds = o.worlds.empty() ? all_worlds(maps) : o.worlds;
  const fs::path lengths_file = o.path_lengths.empty() ? maps.parent_path() / "paths" / "path_lengths.csv"
                                                       : fs::path(o.path_lengths);
  if (o.path_lengths.empty() && !fs::exists(lengths_file))
    core::fail_argument("--path-lengths", "not given, and '" + lengths_file.string() +
                                              "' (beside the maps, as the dataset has it) does not exist");
  const std::map<int, double> lengths = sim::read_barn_path_lengths(lengths_file);

  std::vector<sim::Scenario> scenarios;
  std::vector<Row> planned;
  for (int w : worlds) {
    const fs::path file = maps / world_file_name(w);
    if (!fs::exists(file)) core::fail_argument("--worlds", "world " + std::to_string(w) + ": no file '" + file.string() + "'");
    const auto length = lengths.find(w);
    if (length == lengths.end())
      core::fail_file(lengths_file.string(), "lists no path length for world " + std::to_string(w));
    scenarios.push_back(sim::barn_scenario(base, sim::read_moving_ai_map(file), std::to_string(w)));
    scenarios.back().source = file.string();
    sim::validate_scenario(scenarios.back());
    Row row;
    row.world = std::to_string(w);
    row.optimal_time_s = length->second / 2.0;  // t_opt at the metric's 2 m/s
    row.shortest_m = length->second;
    planned.push_back(row);
  }
  nlohmann::json meta;
  meta["benchmark"] = "barn";
  meta["robot"] = robot_json(base);
  meta["sensor"] = sensor_json(base.sensor);
  meta["sensor"]["spec"] = o.sensor;
  meta["task"] = {{"duration_s", sim::BarnTask{}.duration}, {"success_radius_m", sim::BarnTask{}.success_radius}};
  run_and_write("bench barn", scenarios, planned, std::move(meta), false, o);
}

// Seeded suites of our own (sim/suites.hpp): the paper's robot, the controller and --config's maps.
void run_suite(const SuiteOptions& o) {
  // The generators use the defaults: --config is read once over them, before any episode is drawn.
  control::ControllerParams controller;
  controller.kind = *control::parse_controller_kind(o.controller);
  control::RobotConfig robot;
  if (!o.config.empty()) sim::read_tuning_file(o.config, controller, robot);
  const sim::Suite suite = *sim::kSuiteNames.parse(o.suite);
  auto episodes = sim::make_suite(suite, o.count, static_cast<std::uint64_t>(o.seed));
  std::vector<sim::Scenario> scenarios;
  std::vector<Row> planned;
  for (sim::SuiteEpisode& e : episodes) {
    sim::Scenario& sc = e.scenario;
    sc.controller = controller;
    for (sim::RobotSpec& r : sc.robots) r.config = robot;
    sc.source = o.suite + " suite";
    sim::validate_scenario(sc);
    Row row;
    row.world = std::to_string(planned.size());
    row.shortest_m = e.shortest_m;
    row.optimal_time_s = e.shortest_m / sc.controller.velocity.v_max;
    planned.push_back(row);
    scenarios.push_back(std::move(sc));
  }
  nlohmann::json meta;
  meta["benchmark"] = "suite " + o.suite;
  meta["count"] = o.count;
  meta["seed"] = o.seed;
  meta["robot"] = robot_json(scenarios.front());
  meta["sensor"] = sensor_json(scenarios.front().sensor);
  run_and_write("bench suite " + o.suite, scenarios, planned, std::move(meta), true, o);
}

// The options both benchmarks have.
void add_common_options(CLI::App* sub, BenchOptions& o) {
  sub->add_option("--controller", o.controller, "Controller")
      ->check(CLI::IsMember(control::kControllerKindNames.all()))
      ->capture_default_str();
  sub->add_option("--config", o.config,
                  "YAML with controller: and robot: maps (the scenario file's keys) over the defaults")
      ->check(CLI::ExistingFile);
  sub->add_option("--figures", o.figures, "Trajectory figures in OUT/figures: none, failed or all")
      ->check(CLI::IsMember({"none", "failed", "all"}))
      ->capture_default_str();
  sub->add_option("--jobs", o.jobs, "Worlds run at once (default: one per core)")->check(CLI::Range(1u, 256u));
  sub->add_option("--out", o.out, "Output folder: results.csv, summary.json")->capture_default_str();
}

}  // namespace

void add_bench_command(CLI::App& app) {
  CLI::App* bench = app.add_subcommand("bench", "Navigation benchmarks: many worlds, scored");
  bench->require_subcommand(1);
  auto o = std::make_shared<BarnOptions>();
  CLI::App* barn = bench->add_subcommand(
      "barn", "The BARN challenge's 50 test worlds: start to goal in 100 s, any contact a failure");
  barn->add_option("--maps", o->maps, "Folder of barn_NNN.map files (MovingAI), e.g. shared/data/barn/maps_filled")
      ->required()
      ->check(CLI::ExistingDirectory);
  barn->add_option("--worlds", o->worlds, "World numbers, comma-separated (default: every map in --maps)")
      ->delimiter(',')
      ->check(CLI::Range(0, 999999));
  barn->add_option("--path-lengths", o->path_lengths,
                   "The reference path lengths for the metric (default: MAPS/../paths/path_lengths.csv)")
      ->check(CLI::ExistingFile);
  barn->add_option("--robot-radius", o->robot_radius, "Radius of the robot's disc (m)")
      ->check(number_in(0.01, 1.0))
      ->capture_default_str();
  barn->add_option("--v-max", o->v_max, "Cruise speed (m/s)")->check(number_in(0.0, 1.0, true))->capture_default_str();
  barn->add_option("--sensor", o->sensor, "ring, lidar270, or FOV_DEG:RAYS:RANGE_M")
      ->check(parsed_by(parse_sensor, "SENSOR"))
      ->capture_default_str();
  o->out = "out/barn";
  add_common_options(barn, *o);
  barn->callback([o, barn] {
    o->radius_given = barn->count("--robot-radius") > 0;
    o->v_max_given = barn->count("--v-max") > 0;
    run_barn(*o);
  });

  auto so = std::make_shared<SuiteOptions>();
  CLI::App* suite = bench->add_subcommand("suite", "A seeded suite of our own: random, rooms, moving or swaps");
  suite->add_option("name", so->suite, "random, rooms, moving or swaps")
      ->required()
      ->check(CLI::IsMember(sim::kSuiteNames.all()));
  suite->add_option("--count", so->count, "Episodes")->check(CLI::Range(1, 10000))->capture_default_str();
  suite->add_option("--seed", so->seed, "Seed of the generator (episode k draws from (seed, k))")
      ->check(CLI::Range(std::int64_t{0}, std::numeric_limits<std::int64_t>::max(), "NONNEGATIVE"))
      ->capture_default_str();
  so->out = "out/suite";
  add_common_options(suite, *so);
  suite->callback([so] { run_suite(*so); });
}

}  // namespace smbc::apps
