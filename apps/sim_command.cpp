#include "sim_command.hpp"

#include <array>
#include <cmath>
#include <sstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "arguments.hpp"
#include "smbc/core/input_error.hpp"
#include "smbc/core/atomic_file.hpp"
#include "smbc/core/angle.hpp"
#include "smbc/sim/simulation.hpp"
#include "smbc/sim/trajectory_plot.hpp"

namespace smbc::apps {

using core::AtomicFile;
using core::make_output_dir;

namespace {

struct SimOptions {
  std::string scenario;
  std::string controller;
  std::string out = "out/sim";
  std::vector<double> start;
  std::vector<double> goal;
  std::optional<std::int64_t> seed;
};

void write_csv_row(std::ostream& o, const sim::TickRecord& r) {
  const auto& tr = r.trace;
  o << r.t << ',' << r.robot << ',' << r.pose.x << ',' << r.pose.y << ',' << r.pose.yaw << ',' << r.velocity.v << ','
    << r.velocity.omega << ',' << r.command.right << ',' << r.command.left << ',' << tr.v_ref << ',' << tr.phi_ref
    << ',' << tr.dphi_oa << ',' << tr.dphi_dtg << ',' << tr.a << ',' << tr.b << ',' << tr.f_obs << ','
    << tr.min_range << ',' << r.clearance << '\n';
}

sim::SimResult run_and_write(const sim::Scenario& sc, const std::filesystem::path& dir);

void run_sim(const SimOptions& o) {
  sim::Scenario sc = sim::load_scenario(o.scenario);
  apply_controller_arg(sc, o.controller);
  if (!o.start.empty()) {
    if (o.start.size() != 3 || !std::isfinite(o.start[0]) || !std::isfinite(o.start[1]) || !std::isfinite(o.start[2]))
      core::fail_argument("--start", "expected x,y,yaw_deg (three finite numbers)");
    sc.robots[0].start = {o.start[0], o.start[1], core::wrap_angle(core::deg_to_rad(o.start[2]))};
    sc.robots[0].start_from.argument = "--start";
  }
  if (!o.goal.empty()) {
    if (o.goal.size() != 2 || !std::isfinite(o.goal[0]) || !std::isfinite(o.goal[1]))
      core::fail_argument("--goal", "expected x,y (two finite numbers)");
    sc.robots[0].goal = {o.goal[0], o.goal[1]};
    sc.robots[0].goal_from.argument = "--goal";
  }
  if (o.seed) {
    if (*o.seed < 0) core::fail_argument("--seed", "must not be negative");
    sc.seed = static_cast<std::uint64_t>(*o.seed);
  }
  sim::validate_scenario(sc);
  run_and_write(sc, o.out);
}

// Runs a validated scenario and writes log.csv, summary.json and trajectory.png into dir, all
// three complete or none of them.
sim::SimResult run_and_write(const sim::Scenario& sc, const std::filesystem::path& dir) {
  make_output_dir(dir);
  AtomicFile log(dir / "log.csv");
  std::ostream& csv = log.stream();
  csv << std::setprecision(9);
  csv << "t,robot,x,y,yaw,v,omega,v_R,v_L,v_ref,phi_ref,dphi_oa,dphi_dtg,A,B,f_obs,min_range,clearance\n";
  std::vector<std::vector<sim::PathSample>> paths(sc.robots.size());
  sim::Simulation simulation(sc);
  const sim::SimResult res = simulation.run([&](const sim::TickRecord& r) {
    write_csv_row(csv, r);
    paths[r.robot].push_back({r.pose.position(), r.trace.a});
  });
  for (std::size_t i = 0; i < sc.robots.size(); ++i)
    paths[i].push_back({simulation.robots()[i].pose().position(), 0.0});

  nlohmann::json summary;
  summary["scenario"] = sc.name;
  summary["controller"] = std::string(control::to_string(sc.controller.kind));
  summary["seed"] = sc.seed;
  summary["dt_s"] = sc.dt;
  summary["end_time_s"] = res.end_time;
  summary["all_reached"] = res.all_reached();
  summary["any_collision"] = res.any_collision();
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

  std::string caption = sc.name + " | " + std::string(control::to_string(sc.controller.kind)) + " | " +
                        (res.all_reached() ? "reached" : "not reached") +
                        (res.any_collision() ? ", collision" : "") + " | t = " + std::to_string(res.end_time).substr(0, 5) +
                        " s | path: green DTG, magenta OA";
  const cv::Mat fig = sim::plot_trajectories(sc, paths, res.end_time, caption);
  std::vector<uchar> png;
  if (!cv::imencode(".png", fig, png)) throw std::runtime_error("cannot encode the trajectory figure");
  AtomicFile fig_file(dir / "trajectory.png");
  fig_file.stream().write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));

  AtomicFile::commit_all({&log, &sum, &fig_file});
  std::cout << sc.name << " [" << control::to_string(sc.controller.kind) << "]: "
            << (res.all_reached() ? "all reached" : "not all reached")
            << (res.any_collision() ? ", collision" : ", no collision") << ", t = " << res.end_time << " s -> "
            << dir.string() << "\n";
  return res;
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

// The robustness sweep of `compare --perturb`: the first robot's start moved by dy in
// {-0.15, 0, 0.15} m and turned by {-40, 0, 40} deg; with `noisy`, sensor noise (1 cm, 5 %
// dropout) and plant noise (5 % wheel slip, 5 mm pose) over seeds 1 and 2. Starts that put the
// body in an obstacle are skipped. Returns "arrived without collision / runs".
std::string sweep(const sim::Scenario& base, bool noisy) {
  int ok = 0, runs = 0;
  for (double dy : {-0.15, 0.0, 0.15}) {
    for (double dyaw : {-40.0, 0.0, 40.0}) {
      for (std::uint64_t seed : noisy ? std::vector<std::uint64_t>{1, 2} : std::vector<std::uint64_t>{1}) {
        sim::Scenario sc = base;
        sc.seed = seed;
        sc.robots[0].start.y += dy;
        sc.robots[0].start.yaw = core::wrap_angle(sc.robots[0].start.yaw + core::deg_to_rad(dyaw));
        if (noisy) {
          sc.sensor.noise_std = 0.01;
          sc.sensor.dropout = 0.05;
          for (auto& r : sc.robots) r.noise = {0.05, 0.005};
        }
        try {
          sim::validate_scenario(sc);
        } catch (const core::InputError&) {
          continue;
        }
        const sim::SimResult r = sim::Simulation(sc).run();
        ok += r.all_reached() && !r.any_collision();
        ++runs;
      }
    }
  }
  return std::to_string(ok) + "/" + std::to_string(runs);
}

void run_compare(const std::vector<std::string>& files, const std::string& out, bool perturb, bool noisy) {
  const std::array kinds{control::ControllerKind::Smc, control::ControllerKind::PaperLiteral,
                         control::ControllerKind::PotentialField};
  std::vector<sim::Scenario> scenarios;
  for (const auto& f : files) scenarios.push_back(sim::load_scenario(f));  // all valid before any run
  std::ostringstream table;
  table << "| scenario |";
  for (auto k : kinds) table << " " << control::to_string(k) << " |";
  table << "\n|---|---|---|---|\n";
  for (const auto& base : scenarios) {
    table << "| " << base.name << " |";
    for (auto k : kinds) {
      sim::Scenario sc = base;
      sc.controller.kind = k;
      if (perturb) {
        table << " " << sweep(sc, noisy) << " |";
      } else {
        const auto dir = std::filesystem::path(out) / (sc.name + "-" + std::string(control::to_string(k)));
        table << " " << cell(run_and_write(sc, dir)) << " |";
      }
    }
    table << "\n";
  }
  make_output_dir(out);
  AtomicFile md(std::filesystem::path(out) / "table.md");
  md.stream() << table.str();
  md.commit();
  std::cout << table.str();
}

}  // namespace

void add_sim_command(CLI::App& app) {
  auto opts = std::make_shared<SimOptions>();
  CLI::App* sub = app.add_subcommand("sim", "Run a scenario in the simulator; write log.csv, summary.json, trajectory.png");
  sub->add_option("scenario", opts->scenario, "Scenario YAML file")->required();
  sub->add_option("--controller", opts->controller, "smc | paper-literal | potential-field (default: the scenario's)");
  sub->add_option("--out", opts->out, "Output folder")->capture_default_str();
  sub->add_option("--start", opts->start, "Start of the first robot: x,y,yaw_deg")->delimiter(',')->expected(3);
  sub->add_option("--goal", opts->goal, "Goal of the first robot: x,y")->delimiter(',')->expected(2);
  sub->add_option("--seed", opts->seed, "Seed for sensor and plant noise");
  sub->callback([opts] { run_sim(*opts); });

  auto files = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>("out/compare");
  CLI::App* cmp = app.add_subcommand("compare", "Run scenarios under all three controllers; write DIR/table.md and one run folder each");
  cmp->add_option("scenarios", *files, "Scenario YAML files")->required();
  cmp->add_option("--out", *out, "Output folder")->capture_default_str();
  auto perturb = std::make_shared<bool>(false);
  auto noisy = std::make_shared<bool>(false);
  cmp->add_flag("--perturb", *perturb, "Instead of one run each, count arrivals over 9 perturbed starts");
  cmp->add_flag("--noise", *noisy, "With --perturb: add sensor and plant noise, two seeds per start");
  cmp->callback([=] {
    if (*noisy && !*perturb) core::fail_argument("--noise", "needs --perturb");
    run_compare(*files, *out, *perturb, *noisy);
  });
}

}  // namespace smbc::apps
