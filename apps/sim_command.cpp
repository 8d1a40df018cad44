#include "sim_command.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <iomanip>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "arguments.hpp"
#include "camera_loop.hpp"
#include "interrupt.hpp"
#include "serve_loop.hpp"
#include "smbc/core/angle.hpp"
#include "smbc/core/atomic_file.hpp"
#include "smbc/core/progress.hpp"
#include "smbc/sim/simulation.hpp"
#include "smbc/sim/sweep.hpp"
#include "smbc/sim/tick_log.hpp"
#include "smbc/sim/visibility.hpp"
#include "smbc/sim/trajectory_plot.hpp"

namespace smbc::apps {

using core::AtomicFile;
using core::make_output_dir;

namespace {

struct SimOptions {
  std::string scenario;
  std::string controller;
  std::string config;  // controller: and robot: maps over the scenario's, empty: none
  std::string out = "out/sim";
  std::vector<double> start;
  std::vector<double> goal;
  std::optional<std::int64_t> seed;
  bool camera = false;
  CameraLoopParams camera_params;
  ServeParams serve;  // pipeline empty: not serving
};

// A run's result, and the signal that ended it (0: it ended by itself), read once.
struct RunOutcome {
  sim::SimResult result;
  int signal = 0;
};

RunOutcome run_and_write(const sim::Scenario& sc, const std::filesystem::path& dir,
                             const std::optional<CameraLoopParams>& camera = std::nullopt,
                             const std::optional<ServeParams>& serve = std::nullopt);
std::string run_line(const sim::Scenario& sc, const RunOutcome& run, const std::filesystem::path& dir);

// The whole scenario, its vision: map included though only --camera runs the pipeline: a file
// with a bad key is refused whatever the command does with it.
void check_scenario(const sim::Scenario& sc) {
  sim::validate_scenario(sc);
  pipeline_params(sc, CameraLoopParams{});
}

// --config: a tuning file's controller: and robot: maps over the scenario's, for every robot.
void apply_config(sim::Scenario& sc, const std::string& config) {
  if (!config.empty())
    for (sim::RobotSpec& r : sc.robots) sim::read_tuning_file(config, sc.controller, r.config);
}

// The options' counts and ranges are CLI11's (add_sim_command); what is left is to apply them.
void run_sim(const SimOptions& o) {
  sim::Scenario sc = sim::load_scenario(o.scenario);
  apply_config(sc, o.config);
  apply_controller_arg(sc, o.controller);
  if (!o.start.empty()) {
    sc.robots[0].start = {o.start[0], o.start[1], core::wrap_angle(core::deg_to_rad(o.start[2]))};
    sc.robots[0].start_from.argument = "--start";
  }
  if (!o.goal.empty()) {
    sc.robots[0].goal = {o.goal[0], o.goal[1]};
    sc.robots[0].goal_from.argument = "--goal";
  }
  if (o.seed) sc.seed = static_cast<std::uint64_t>(*o.seed);
  check_scenario(sc);
  std::optional<ServeParams> serve;
  if (!o.serve.pipeline.empty()) {
    serve = o.serve;
    serve->fps = o.camera_params.fps;
  }
  InterruptGuard guard;
  const RunOutcome run =
      run_and_write(sc, o.out, o.camera ? std::optional<CameraLoopParams>(o.camera_params) : std::nullopt, serve);
  std::cout << run_line(sc, run, o.out);
  if (run.signal) throw Interrupted(run.signal);
}

// The columns log.csv gains with the camera in the loop: the estimate the tick's command came from.
const std::vector<std::string> kEstimateColumns{"est_t", "est_status", "est_x", "est_y", "est_yaw", "est_error_m",
                                                "est_yaw_error_deg"};

std::vector<std::string> estimate_cells(const RobotEstimate& e) {
  auto num = [](double v) { return std::isfinite(v) ? core::format_number(v, 9) : std::string(); };
  const bool lost = e.status == vision::TrackStatus::Lost;
  return {num(e.t),
          std::string(vision::kTrackStatusNames.name(e.status)),
          lost ? "" : num(e.pose.x),
          lost ? "" : num(e.pose.y),
          lost ? "" : num(e.pose.yaw),
          num(e.error_m),
          num(core::rad_to_deg(e.yaw_error_rad))};
}

// Runs a validated scenario and writes log.csv, summary.json and trajectory.png into dir, all
// three complete or none of them. With `camera`, the robots are driven by the vision pipeline on
// rendered frames (camera_loop.hpp).
RunOutcome run_and_write(const sim::Scenario& sc, const std::filesystem::path& dir,
                             const std::optional<CameraLoopParams>& camera, const std::optional<ServeParams>& serve) {
  // Bad input is refused before any output.
  std::unique_ptr<CameraLoop> loop;
  std::unique_ptr<ServeLoop> table;
  if (camera) loop = std::make_unique<CameraLoop>(sc, *camera);
  if (serve) table = std::make_unique<ServeLoop>(sc, *serve);
  if (loop || table)
    if (const auto problem = sim::camera_coverage_problem(sc, loop ? loop->camera() : table->camera()))
      std::cerr << "smbc: warning: " << sc.source << ": " << *problem << "; a robot out of view is lost and stops\n";
  core::check_output_targets(dir, {"log.csv", "summary.json", "trajectory.png"});
  make_output_dir(dir);
  AtomicFile log(dir / "log.csv");
  std::ostream& csv = log.stream();
  sim::write_tick_header(csv, loop ? kEstimateColumns : std::vector<std::string>{});
  std::vector<std::vector<sim::PathSample>> paths(sc.robots.size());
  sim::Simulation simulation(sc);
  if (loop) simulation.set_command_source([&](const sim::Simulation& s, auto& out) { (*loop)(s, out); });
  if (table) simulation.set_command_source([&](const sim::Simulation& s, auto& out) { (*table)(s, out); });
  const auto on_tick = [&](const sim::TickRecord& r) {
    if (loop)
      sim::write_tick_row(csv, r, estimate_cells(loop->estimates()[r.robot]));
    else
      sim::write_tick_row(csv, r);
    paths[r.robot].push_back({r.pose.position(), r.trace.a});
  };
  // SIGINT or SIGTERM (with an InterruptGuard installed): the tick in progress ends the run, and
  // its outputs are written as for any other end, marked interrupted.
  while (!InterruptGuard::signal() && simulation.step(on_tick)) {
  }
  const sim::SimResult& res = simulation.result();
  const int signal = InterruptGuard::signal();
  const bool interrupted = signal != 0;
  for (std::size_t i = 0; i < sc.robots.size(); ++i)
    paths[i].push_back({simulation.robots()[i].pose().position(), 0.0});

  nlohmann::json summary;
  summary["scenario"] = sc.name;
  summary["controller"] = std::string(control::to_string(sc.controller.kind));
  summary["seed"] = sc.seed;
  summary["dt_s"] = sc.dt;
  summary["end_time_s"] = res.end_time;
  summary["interrupted"] = interrupted;
  summary["all_reached"] = res.all_reached();
  summary["any_collision"] = res.any_collision();
  if (loop) summary["camera"] = loop->summary();
  if (table) summary["serve"] = table->summary();
  summary["robots"] = nlohmann::json::array();
  for (std::size_t i = 0; i < res.robots.size(); ++i) {
    const auto& r = res.robots[i];
    summary["robots"].push_back({{"name", sc.robots[i].name},
                                 {"reached", r.reached},
                                 {"collided", r.collided},
                                 {"time_s", r.time_s},
                                 {"path_length_m", r.path_length_m},
                                 {"min_clearance_m", r.min_clearance_m}});
  }
  AtomicFile sum(dir / "summary.json");
  sum.stream() << summary.dump(2) << "\n";

  // No key to the path's colours: the figure's colour bar for A is one.
  const std::string caption = sc.name + " | " + std::string(control::to_string(sc.controller.kind)) + " | " +
                              (res.all_reached() ? "reached" : "not reached") +
                              (res.any_collision() ? ", collision" : "") +
                              " | t = " + std::to_string(res.end_time).substr(0, 5) + " s" +
                              (interrupted ? " | interrupted" : "");
  const cv::Mat fig = sim::plot_trajectories(sc, paths, res.end_time, caption);
  std::vector<uchar> png;
  if (!cv::imencode(".png", fig, png)) throw std::runtime_error("cannot encode the trajectory figure");
  AtomicFile fig_file(dir / "trajectory.png");
  fig_file.stream().write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));

  AtomicFile::commit_all({&log, &sum, &fig_file});
  return {res, signal};
}

// What a run says on stdout: "doors [smc]: all reached, no collision, t = 32.98 s -> out/sim".
std::string run_line(const sim::Scenario& sc, const RunOutcome& run, const std::filesystem::path& dir) {
  const sim::SimResult& res = run.result;
  std::ostringstream o;
  o << sc.name << " [" << control::to_string(sc.controller.kind)
    << "]: " << (res.all_reached() ? "all reached" : "not all reached")
    << (res.any_collision() ? ", collision" : ", no collision") << ", t = " << res.end_time << " s"
    << (run.signal ? ", interrupted" : "") << " -> " << dir.string() << "\n";
  return o.str();
}

std::string cell(const sim::SimResult& r) {
  const auto& x = r.robots.front();
  std::ostringstream o;
  o << std::fixed << std::setprecision(1);
  if (r.any_collision()) {
    o << "collision at " << x.time_s << " s";
  } else if (r.all_reached()) {
    o << "reached, " << x.time_s << " s, " << x.path_length_m << " m, clearance " << std::setprecision(2)
      << x.min_clearance_m << " m";
  } else {
    o << "not reached in " << r.end_time << " s (" << std::setprecision(2) << (x.min_clearance_m) << " m clearance)";
  }
  return o.str();
}

// A sweep's cell: "arrived without collision / runs", and how many of the runs collided (sim/sweep.hpp).
std::string sweep_cell(const sim::SweepCounts& c) {
  return std::to_string(c.arrived_clean) + "/" + std::to_string(c.runs) +
         (c.collided ? ", " + std::to_string(c.collided) + " collided" : "");
}

struct CompareOptions {
  std::vector<std::string> files;
  std::string out = "out/compare";
  std::string config;  // controller: and robot: maps over every scenario's, empty: none
  bool perturb = false;
  bool noisy = false;
  int noise_seeds = 2;  // with noisy: seeds 1..noise_seeds per start
};

void run_compare(const CompareOptions& o) {
  const std::array kinds{control::ControllerKind::Smc, control::ControllerKind::PaperLiteral,
                         control::ControllerKind::PotentialField};
  std::vector<sim::Scenario> scenarios;
  for (const auto& f : o.files) {  // all valid before any run
    sim::Scenario& sc = scenarios.emplace_back(sim::load_scenario(f));
    apply_config(sc, o.config);
    check_scenario(sc);
  }
  // Run folders from the names, kept inside --out and unique: a second "doors" is "doors-2".
  std::vector<std::string> folders;
  for (const auto& sc : scenarios) {
    const std::string stem = core::file_name_of(sc.name);
    std::string name = stem;
    for (int k = 2; std::find(folders.begin(), folders.end(), name) != folders.end(); ++k)
      name = stem + "-" + std::to_string(k);
    folders.push_back(name);
  }
  sim::SweepParams sweep_params;
  sweep_params.noise = o.noisy;
  sweep_params.noise_seeds.clear();
  for (int k = 1; k <= o.noise_seeds; ++k) sweep_params.noise_seeds.push_back(static_cast<std::uint64_t>(k));
  const std::size_t runs_each = o.perturb ? sim::sweep_size(sweep_params) : 1;
  // SIGINT or SIGTERM: a single run in progress is written, marked interrupted; a sweep (--perturb)
  // stops after its variant in progress, its cell the counts so far, marked interrupted; the rest
  // are "not run" in the table, which is written as for any other end.
  InterruptGuard guard;
  int stopped_by = 0;  // the signal that ended a run
  std::ostringstream table;
  table << "| scenario |";
  for (auto k : kinds) table << " " << control::to_string(k) << " |";
  table << "\n|---|---|---|---|\n";
  {
    core::Progress progress("compare", scenarios.size() * kinds.size() * runs_each, "runs");
    std::size_t done = 0;
    progress.update(done);
    for (std::size_t s = 0; s < scenarios.size(); ++s) {
      const sim::Scenario& base = scenarios[s];
      table << "| " << base.name << " |";
      for (auto k : kinds) {
        sim::Scenario sc = base;
        sc.controller.kind = k;
        if (stopped_by) {
          table << " not run |";
        } else if (o.perturb) {
          const std::size_t before = done;
          const sim::SweepCounts counts = sim::sweep(
              sc, sweep_params,
              [&](const sim::SweepCounts& c) { progress.update(before + static_cast<std::size_t>(c.runs + c.skipped)); },
              [] { return InterruptGuard::signal() != 0; });
          done = before + runs_each;
          stopped_by = InterruptGuard::signal();
          table << " " << sweep_cell(counts) << (stopped_by ? " (interrupted)" : "") << " |";
        } else {
          const auto dir = std::filesystem::path(o.out) / (folders[s] + "-" + std::string(control::to_string(k)));
          const RunOutcome run = run_and_write(sc, dir);
          progress.clear();
          std::cout << run_line(sc, run, dir) << std::flush;
          progress.update(++done);
          table << " " << (run.signal ? std::string("interrupted") : cell(run.result)) << " |";
          stopped_by = run.signal;
        }
      }
      table << "\n";
    }
  }  // ~Progress clears its line before the table is printed
  make_output_dir(o.out);
  AtomicFile md(std::filesystem::path(o.out) / "table.md");
  md.stream() << table.str();
  md.commit();
  std::cout << table.str();
  if (stopped_by) throw Interrupted(stopped_by);
}

}  // namespace

void add_sim_command(CLI::App& app) {
  auto opts = std::make_shared<SimOptions>();
  CLI::App* sub =
      app.add_subcommand("sim", "Run a scenario in the simulator; write log.csv, summary.json, trajectory.png");
  add_scenario_argument(sub, "scenario", opts->scenario, "Scenario YAML file");
  add_controller_option(sub, opts->controller);
  sub->add_option("--config", opts->config,
                  "YAML with controller: and robot: maps (the scenario file's keys) over the scenario's; "
                  "--controller wins over a type in it")
      ->check(CLI::ExistingFile);
  sub->add_option("--out", opts->out, "Output folder")->capture_default_str();
  sub->add_option("--start", opts->start, "Start of the first robot: x,y,yaw_deg")
      ->delimiter(',')
      ->expected(3)
      ->check(finite_number());
  sub->add_option("--goal", opts->goal, "Goal of the first robot: x,y")
      ->delimiter(',')
      ->expected(2)
      ->check(finite_number());
  sub->add_option("--seed", opts->seed, "Seed for sensor and plant noise")
      ->check(CLI::Range(std::int64_t{0}, std::numeric_limits<std::int64_t>::max(), "NONNEGATIVE"));
  CLI::Option* camera = sub->add_flag(
      "--camera", opts->camera, "Camera in the loop: drive the robots from the vision pipeline on rendered frames");
  CLI::Option* serve = sub->add_option("--serve", opts->serve.pipeline,
                                       "Stand-in table for smbc run: film in real time into this GStreamer "
                                       "pipeline (from appsrc) and drive the robots from the commands on --listen");
  sub->add_option("--listen", opts->serve.listen, "With --serve: udp://HOST:PORT or mqtt://HOST:PORT/TOPIC")
      ->needs(serve);
  serve->needs("--listen");
  camera->excludes(serve);
  CLI::Option* fps = sub->add_option("--fps", opts->camera_params.fps, "With --camera or --serve: frames per second")
                         ->capture_default_str()
                         ->check(number_in(0.0, 240.0, true));
  sub->add_option("--latency", opts->camera_params.latency,
                  "With --camera: seconds from a frame's capture to its command at the robot "
                  "(default: the scenario's vision.latency, else 0.03)")
      ->check(number_in(0.0, 1.0))
      ->needs(camera);
  sub->callback([opts, fps] {
    if (fps->count() && !opts->camera && opts->serve.pipeline.empty())
      core::fail_argument("--fps", "needs --camera or --serve");
    run_sim(*opts);
  });

  auto c = std::make_shared<CompareOptions>();
  CLI::App* cmp = app.add_subcommand(
      "compare", "Run scenarios under all three controllers; write DIR/table.md and one run folder each");
  add_scenario_argument(cmp, "scenarios", c->files, "Scenario YAML files");
  cmp->add_option("--out", c->out, "Output folder")->capture_default_str();
  cmp->add_option("--config", c->config,
                  "YAML with controller: and robot: maps (the scenario file's keys) over every scenario's; "
                  "a type in it is ignored, the three controllers all run")
      ->check(CLI::ExistingFile);
  CLI::Option* perturb_flag =
      cmp->add_flag("--perturb", c->perturb, "Instead of one run each, count arrivals over 9 perturbed starts");
  CLI::Option* noise_flag =
      cmp->add_flag("--noise", c->noisy, "With --perturb: add sensor and plant noise, seeds 1..--noise-seeds per start")
          ->needs(perturb_flag);
  cmp->add_option("--noise-seeds", c->noise_seeds, "With --noise: how many noise seeds per start")
      ->check(CLI::Range(1, 64))
      ->capture_default_str()
      ->needs(noise_flag);
  cmp->callback([c] { run_compare(*c); });
}

}  // namespace smbc::apps
