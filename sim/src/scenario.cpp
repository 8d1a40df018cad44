#include "smbc/sim/scenario.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "smbc/core/angle.hpp"
#include "smbc/core/format.hpp"
#include "smbc/calibration/tag_family.hpp"
#include "smbc/sim/grid_map.hpp"

namespace smbc::sim {

using control::Vec2;

namespace {

using core::index_key;
using core::read_point;
using core::read_points;

// Shapes: {type: circle, x, y, radius} | {type: box, x, y, width, height, yaw_deg} |
// {type: polygon, points: [[x, y], ...]}. Moving shapes have no x, y: the path places them.
Shape read_shape(core::MapReader& r, bool placed) {
  const std::string type = r.string("type");
  if (type == "polygon") {
    if (!placed) r.fail("type", "moving obstacles must be a circle or a box");
    return Polygon{read_points(r.node("points"), r.file(), r.key_path("points"), 3)};
  }
  if (type != "circle" && type != "box") r.fail("type", "must be circle, box or polygon, got '" + type + "'");
  const Vec2 c = placed ? Vec2(r.number("x"), r.number("y")) : Vec2::Zero();
  if (type == "circle") return Circle{c, r.positive("radius", 0.1)};
  const double w = r.positive("size_x", 0.2), h = r.positive("size_y", 0.2);  // "height" is the vertical extent
  return Box{c, Vec2(w, h), core::deg_to_rad(r.number("yaw_deg", 0.0))};
}

// Colours are written [r, g, b] (0..255) in files, as people write them; stored BGR.
Bgr read_rgb(core::MapReader& r, const char* key, const Bgr& fallback) {
  const YAML::Node n = r.optional_node(key);
  if (!n) return fallback;
  if (!n.IsSequence() || n.size() != 3) r.fail(key, "must be a colour [r, g, b] with values 0..255");
  Bgr c{};
  for (int i = 0; i < 3; ++i) {
    const double v = core::as_number(n[i], r.file(), r.key_path(key) + "[" + std::to_string(i) + "]");
    if (v < 0 || v > 255) r.fail(key, "colour values must be 0..255, got " + std::to_string(v));
    c[2 - i] = v;
  }
  return c;
}

ObstacleLook read_look(core::MapReader& r) {
  ObstacleLook l;
  l.height = r.positive("height", l.height);
  l.colour = read_rgb(r, "rgb", l.colour);
  return l;
}

void read_world(core::MapReader& top, World& w, const std::filesystem::path& dir) {
  const std::string& file = top.file();
  if (YAML::Node a = top.optional_node("arena")) w.arena = read_arena(a, file, w.arena);
  if (YAML::Node obs = top.optional_node("obstacles")) {
    if (!obs.IsSequence()) core::fail_key(file, "obstacles", "must be a list");
    for (std::size_t i = 0; i < obs.size(); ++i) {
      core::MapReader r(obs[i], index_key("obstacles", i), file);
      w.obstacles.push_back(read_shape(r, true));
      w.obstacle_looks.push_back(read_look(r));
      r.done();
    }
  }
  if (YAML::Node mov = top.optional_node("moving_obstacles")) {
    if (!mov.IsSequence()) core::fail_key(file, "moving_obstacles", "must be a list");
    for (std::size_t i = 0; i < mov.size(); ++i) {
      core::MapReader r(mov[i], index_key("moving_obstacles", i), file);
      MovingObstacle m;
      m.shape = read_shape(r, false);
      w.moving_looks.push_back(read_look(r));
      m.path = read_points(r.node("path"), file, r.key_path("path"), 2);
      m.speed = r.positive("speed", m.speed);
      m.start_time = r.non_negative("start_time", 0.0);
      m.mode = r.choice("mode", MovingObstacle::kModeNames, m.mode);
      r.done();
      w.moving.push_back(std::move(m));
    }
  }
  if (YAML::Node ft = top.optional_node("floor_tags")) {
    if (!ft.IsScalar()) core::fail_key(file, "floor_tags", "must name a floor tag file (floor.yaml)");
    const std::filesystem::path p = dir / ft.Scalar();
    try {
      w.floor_tags = calibration::load_floor_tags(p);
      calibration::tag_family_size(w.floor_tags.family);
    } catch (const std::exception& e) {
      core::fail_key(file, "floor_tags", e.what());
    }
  }
  if (YAML::Node maps = top.optional_node("maps")) {
    if (!maps.IsSequence()) core::fail_key(file, "maps", "must be a list of ROS map_server YAML files");
    for (std::size_t i = 0; i < maps.size(); ++i) {
      const std::string key = index_key("maps", i);
      if (!maps[i].IsScalar()) core::fail_key(file, key, "must be a file name");
      const std::filesystem::path p = dir / maps[i].Scalar();
      if (!std::filesystem::exists(p)) core::fail_key(file, key, "map file '" + p.string() + "' does not exist");
      try {
        w.grids.push_back(load_ros_map(p));
      } catch (const std::exception& e) {
        core::fail_key(file, key, e.what());
      }
    }
  }
}

}  // namespace

Arena read_arena(const YAML::Node& node, const std::string& file, Arena a) {
  core::MapReader r(node, "arena", file);
  a.xmin = r.number("xmin", a.xmin);
  a.ymin = r.number("ymin", a.ymin);
  a.xmax = r.number("xmax", a.xmax);
  a.ymax = r.number("ymax", a.ymax);
  a.walls = r.boolean("walls", a.walls);
  r.done();
  for (const auto& [key, v] : {std::pair{"xmin", a.xmin}, {"ymin", a.ymin}, {"xmax", a.xmax}, {"ymax", a.ymax}}) {
    if (std::abs(v) > kMaxCoordinate)
      r.fail(key, "must lie within +-" + core::format_number(kMaxCoordinate) + " m of the origin, got " +
                      core::format_number(v));
  }
  if (!(a.xmax > a.xmin)) r.fail("xmax", "must be greater than arena.xmin");
  if (!(a.ymax > a.ymin)) r.fail("ymax", "must be greater than arena.ymin");
  return a;
}

RangeSensorParams read_sensor(const YAML::Node& node, const std::string& file, bool noise, RangeSensorParams s) {
  core::MapReader r(node, "sensor", file);
  s.rays = r.integer("rays", s.rays);
  s.fov = core::deg_to_rad(r.positive("fov_deg", core::rad_to_deg(s.fov)));
  if (YAML::Node b = r.optional_node("bearings_deg")) {
    if (!b.IsSequence() || b.size() == 0) r.fail("bearings_deg", "must be a non-empty list of angles in degrees");
    s.bearings.clear();
    for (std::size_t i = 0; i < b.size(); ++i)
      s.bearings.push_back(core::deg_to_rad(core::as_number(b[i], file, index_key(r.key_path("bearings_deg"), i))));
  }
  s.max_range = r.positive("max_range", s.max_range);
  if (noise) {
    s.noise_std = r.non_negative("noise_std", s.noise_std);
    s.dropout = r.non_negative("dropout", s.dropout);
  }
  r.done();
  return s;
}

namespace {

// control::validate names quantities by their fields; this is where a scenario file or
// robots.yaml keeps each of them (the keys read_controller_params reads).
constexpr std::pair<std::string_view, std::string_view> kControllerKeys[] = {
    {"k_rep", "k_rep"},
    {"goal_tolerance", "goal_tolerance"},
    {"dtg.k_att", "k_att"},
    {"dtg.d_r", "dtg_d_r"},
    {"dtg.d_phi", "dtg_d_phi"},
    {"oa.d_r", "oa_d_r"},
    {"oa.d_phi", "oa_d_phi"},
    {"oa.side_hysteresis", "side_hysteresis"},
    {"oa.d_safe", "d_safe"},
    {"oa.stop_margin", "stop_margin"},
    {"oa.gamma_max", "gamma_max_deg"},
    {"velocity.v_max", "v_max"},
    {"velocity.accel", "accel"},
    {"velocity.obstacle_min_scale", "obstacle_min_scale"},
    {"velocity.turn_min_scale", "turn_min_scale"},
    {"velocity.turn_full", "turn_full_deg"},
    {"oa.d_far", "d_far"},
    {"oa.release_behind", "oa_release_behind"},
    {"escape.stall_time", "escape_stall_time"},
    {"escape.progress", "escape_progress"},
    {"escape.sweep_time", "escape_sweep_time"},
    {"escape.leave_clear", "escape_leave_clear"},
    {"escape.leave_progress", "escape_leave_progress"},
    {"escape.return_radius", "escape_return_radius"},
    {"ttc.horizon", "ttc_horizon"},
    {"ttc.pass_bias", "ttc_pass_bias_deg"},
    {"ttc.hysteresis", "ttc_hysteresis_deg"},
    {"ttc.margin", "ttc_margin"},
    {"route.cell", "route_cell"},
    {"route.extent", "route_extent"},
    {"route.margin", "route_margin"},
    {"route.lookahead", "route_lookahead"},
    {"route.clearance", "route_clearance"},
    {"route.clearance_cost", "route_clearance_cost"},
    {"route.replan_period", "route_replan_period"},
    {"motion.d_r", "motion_d_r"},
    {"motion.d_phi", "motion_d_phi"},
    {"motion.lookahead", "lookahead"},
    {"motion.max_ref_error", "max_ref_error"},
};

// An error of control::validate, located in `file` under the key of its quantity; the robot's
// quantities ("robot.axle_length") are already the file's keys.
core::InputError controller_error_in(const core::InputError& e, const std::string& file) {
  for (const auto& [quantity, key] : kControllerKeys)
    if (e.key() == quantity) return e.located(file, "controller." + std::string(key));
  return e.located(file);
}

}  // namespace

control::RobotConfig read_robot_config(core::MapReader& r, control::RobotConfig c) {
  c.axle_length = r.positive("axle_length", c.axle_length);
  c.wheel_radius = r.positive("wheel_radius", c.wheel_radius);
  c.body_radius = r.positive("body_radius", c.body_radius);
  c.max_wheel_speed = r.positive("max_wheel_speed", c.max_wheel_speed);
  c.max_wheel_accel = r.positive("max_wheel_accel", c.max_wheel_accel);
  return c;
}

control::ControllerParams read_controller_params(core::MapReader& r, control::ControllerParams p) {
  p.kind = r.choice("type", control::kControllerKindNames, p.kind);
  p.k_rep = r.positive("k_rep", p.k_rep);
  p.dtg.k_att = r.positive("k_att", p.dtg.k_att);
  p.goal_tolerance = r.positive("goal_tolerance", p.goal_tolerance);
  p.goal_mask = r.boolean("goal_mask", p.goal_mask);
  p.dtg.d_r = r.non_negative("dtg_d_r", p.dtg.d_r);
  p.dtg.d_phi = r.non_negative("dtg_d_phi", p.dtg.d_phi);
  p.oa.d_r = r.non_negative("oa_d_r", p.oa.d_r);
  p.oa.d_phi = r.non_negative("oa_d_phi", p.oa.d_phi);
  p.oa.weight = r.choice("weight", control::kWeightShapeNames, p.oa.weight);
  p.oa.side_hysteresis = r.non_negative("side_hysteresis", p.oa.side_hysteresis);
  p.oa.d_safe = r.positive("d_safe", p.oa.d_safe);
  p.oa.stop_margin = r.non_negative("stop_margin", p.oa.stop_margin);
  p.oa.gamma_max = core::deg_to_rad(r.non_negative("gamma_max_deg", core::rad_to_deg(p.oa.gamma_max)));
  p.velocity.v_max = r.positive("v_max", p.velocity.v_max);
  p.velocity.accel = r.positive("accel", p.velocity.accel);
  p.velocity.obstacle_min_scale = r.positive("obstacle_min_scale", p.velocity.obstacle_min_scale);
  p.velocity.turn_min_scale = r.positive("turn_min_scale", p.velocity.turn_min_scale);
  p.velocity.turn_full = core::deg_to_rad(r.positive("turn_full_deg", core::rad_to_deg(p.velocity.turn_full)));
  p.velocity.cap = r.boolean("speed_cap", p.velocity.cap);
  p.oa.d_far = r.non_negative("d_far", p.oa.d_far);
  p.oa.release_behind = r.boolean("oa_release_behind", p.oa.release_behind);
  p.nearest_obstacle = r.boolean("nearest_obstacle", p.nearest_obstacle);
  p.nearest_fade = r.non_negative("nearest_fade", p.nearest_fade);
  p.governor.enabled = r.boolean("speed_governor", p.governor.enabled);
  p.governor.margin = r.non_negative("governor_margin", p.governor.margin);
  p.governor.inner_margin = r.non_negative("governor_inner_margin", p.governor.inner_margin);
  p.governor.latency = r.non_negative("governor_latency", p.governor.latency);
  p.governor.brake_share = r.positive("governor_brake_share", p.governor.brake_share);
  p.escape.enabled = r.boolean("escape", p.escape.enabled);
  p.escape.stall_time = r.positive("escape_stall_time", p.escape.stall_time);
  p.escape.progress = r.non_negative("escape_progress", p.escape.progress);
  p.escape.sweep_time = r.positive("escape_sweep_time", p.escape.sweep_time);
  p.escape.leave_clear = r.positive("escape_leave_clear", p.escape.leave_clear);
  p.escape.leave_progress = r.non_negative("escape_leave_progress", p.escape.leave_progress);
  p.escape.return_radius = r.non_negative("escape_return_radius", p.escape.return_radius);
  p.ttc.enabled = r.boolean("ttc", p.ttc.enabled);
  p.ttc.horizon = r.positive("ttc_horizon", p.ttc.horizon);
  p.ttc.pass_bias = core::deg_to_rad(r.non_negative("ttc_pass_bias_deg", core::rad_to_deg(p.ttc.pass_bias)));
  p.ttc.hysteresis = core::deg_to_rad(r.non_negative("ttc_hysteresis_deg", core::rad_to_deg(p.ttc.hysteresis)));
  p.ttc.margin = r.non_negative("ttc_margin", p.ttc.margin);
  p.route.enabled = r.boolean("route", p.route.enabled);
  p.route.cell = r.positive("route_cell", p.route.cell);
  p.route.extent = r.positive("route_extent", p.route.extent);
  p.route.margin = r.non_negative("route_margin", p.route.margin);
  p.route.lookahead = r.positive("route_lookahead", p.route.lookahead);
  p.route.clearance = r.positive("route_clearance", p.route.clearance);
  p.route.clearance_cost = r.non_negative("route_clearance_cost", p.route.clearance_cost);
  p.route.replan_period = r.non_negative("route_replan_period", p.route.replan_period);
  p.motion.d_r = r.non_negative("motion_d_r", p.motion.d_r);
  p.motion.d_phi = r.non_negative("motion_d_phi", p.motion.d_phi);
  p.motion.lookahead = r.positive("lookahead", p.motion.lookahead);
  p.motion.max_ref_error = r.positive("max_ref_error", p.motion.max_ref_error);
  return p;
}

namespace {

// Numbers as the shortest text that reads back exactly; strings always quoted, so that a name
// like "agent #1: left", "~" or "true" reads back as itself.
YAML::Emitter& num(YAML::Emitter& out, const char* key, double v) {
  return out << YAML::Key << key << YAML::Value << core::format_exact(v);
}
// Angles in degrees, as people write them: 15 digits give back the radians within 1e-15 and
// write 60, not 59.99999999999999.
YAML::Emitter& deg(YAML::Emitter& out, const char* key, double rad) {
  return out << YAML::Key << key << YAML::Value << core::format_number(core::rad_to_deg(rad), 15);
}
YAML::Emitter& str(YAML::Emitter& out, const char* key, const std::string& v) {
  return out << YAML::Key << key << YAML::Value << YAML::DoubleQuoted << v;
}
// A name from an enum's table: plain.
YAML::Emitter& name(YAML::Emitter& out, const char* key, std::string_view v) {
  return out << YAML::Key << key << YAML::Value << std::string(v);
}

}  // namespace

std::string robots_yaml(const Scenario& sc, const YAML::Node& vision) {
  const auto& c = sc.controller;
  YAML::Emitter out;
  out << YAML::Comment("Robots and controller of scenario '" + sc.name + "', written by smbc.");
  out << YAML::BeginMap << YAML::Key << "controller" << YAML::Value << YAML::BeginMap;
  name(out, "type", control::kControllerKindNames.name(c.kind));
  num(out, "v_max", c.velocity.v_max);
  num(out, "accel", c.velocity.accel);
  num(out, "goal_tolerance", c.goal_tolerance);
  num(out, "k_att", c.dtg.k_att);
  num(out, "k_rep", c.k_rep);
  num(out, "dtg_d_r", c.dtg.d_r);
  num(out, "dtg_d_phi", c.dtg.d_phi);
  num(out, "oa_d_r", c.oa.d_r);
  num(out, "oa_d_phi", c.oa.d_phi);
  name(out, "weight", control::kWeightShapeNames.name(c.oa.weight));
  num(out, "side_hysteresis", c.oa.side_hysteresis);
  num(out, "d_safe", c.oa.d_safe);
  num(out, "stop_margin", c.oa.stop_margin);
  deg(out, "gamma_max_deg", c.oa.gamma_max);
  out << YAML::Key << "goal_mask" << YAML::Value << c.goal_mask;
  num(out, "obstacle_min_scale", c.velocity.obstacle_min_scale);
  num(out, "turn_min_scale", c.velocity.turn_min_scale);
  deg(out, "turn_full_deg", c.velocity.turn_full);
  out << YAML::Key << "speed_cap" << YAML::Value << c.velocity.cap;
  num(out, "d_far", c.oa.d_far);
  out << YAML::Key << "oa_release_behind" << YAML::Value << c.oa.release_behind;
  out << YAML::Key << "nearest_obstacle" << YAML::Value << c.nearest_obstacle;
  num(out, "nearest_fade", c.nearest_fade);
  out << YAML::Key << "speed_governor" << YAML::Value << c.governor.enabled;
  num(out, "governor_margin", c.governor.margin);
  num(out, "governor_inner_margin", c.governor.inner_margin);
  num(out, "governor_latency", c.governor.latency);
  num(out, "governor_brake_share", c.governor.brake_share);
  out << YAML::Key << "escape" << YAML::Value << c.escape.enabled;
  num(out, "escape_stall_time", c.escape.stall_time);
  num(out, "escape_progress", c.escape.progress);
  num(out, "escape_sweep_time", c.escape.sweep_time);
  num(out, "escape_leave_clear", c.escape.leave_clear);
  num(out, "escape_leave_progress", c.escape.leave_progress);
  num(out, "escape_return_radius", c.escape.return_radius);
  out << YAML::Key << "ttc" << YAML::Value << c.ttc.enabled;
  num(out, "ttc_horizon", c.ttc.horizon);
  deg(out, "ttc_pass_bias_deg", c.ttc.pass_bias);
  deg(out, "ttc_hysteresis_deg", c.ttc.hysteresis);
  num(out, "ttc_margin", c.ttc.margin);
  out << YAML::Key << "route" << YAML::Value << c.route.enabled;
  num(out, "route_cell", c.route.cell);
  num(out, "route_extent", c.route.extent);
  num(out, "route_margin", c.route.margin);
  num(out, "route_lookahead", c.route.lookahead);
  num(out, "route_clearance", c.route.clearance);
  num(out, "route_clearance_cost", c.route.clearance_cost);
  num(out, "route_replan_period", c.route.replan_period);
  num(out, "motion_d_r", c.motion.d_r);
  num(out, "motion_d_phi", c.motion.d_phi);
  num(out, "lookahead", c.motion.lookahead);
  num(out, "max_ref_error", c.motion.max_ref_error);
  out << YAML::EndMap;
  const auto& sn = sc.sensor;
  out << YAML::Key << "sensor" << YAML::Value << YAML::Flow << YAML::BeginMap;
  if (sn.bearings.empty()) {
    out << YAML::Key << "rays" << YAML::Value << sn.rays;
    deg(out, "fov_deg", sn.fov);
  } else {
    out << YAML::Key << "bearings_deg" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (double b : sn.bearings) out << core::format_number(core::rad_to_deg(b), 15);
    out << YAML::EndSeq;
  }
  num(out, "max_range", sn.max_range) << YAML::EndMap;
  const auto& a = sc.world.arena;
  out << YAML::Key << "arena" << YAML::Value << YAML::Flow << YAML::BeginMap;
  num(num(num(num(out, "xmin", a.xmin), "ymin", a.ymin), "xmax", a.xmax), "ymax", a.ymax);
  out << YAML::Key << "walls" << YAML::Value << a.walls << YAML::EndMap;
  if (vision.IsDefined() && !vision.IsNull()) out << YAML::Key << "vision" << YAML::Value << vision;
  out << YAML::Key << "robots" << YAML::Value << YAML::BeginSeq;
  for (const auto& r : sc.robots) {
    const auto& k = r.config;
    const auto& t = r.look.tag;
    out << YAML::BeginMap;
    str(out, "name", r.name);
    out << YAML::Key << "goal" << YAML::Value << YAML::Flow << YAML::BeginMap;
    num(num(out, "x", r.goal.x()), "y", r.goal.y()) << YAML::EndMap;
    out << YAML::Key << "robot" << YAML::Value << YAML::Flow << YAML::BeginMap;
    num(out, "axle_length", k.axle_length);
    num(out, "wheel_radius", k.wheel_radius);
    num(out, "body_radius", k.body_radius);
    num(out, "max_wheel_speed", k.max_wheel_speed);
    num(out, "max_wheel_accel", k.max_wheel_accel);
    out << YAML::EndMap;
    out << YAML::Key << "tag" << YAML::Value << YAML::Flow << YAML::BeginMap;
    str(out, "family", t.family);
    out << YAML::Key << "id" << YAML::Value << t.id;
    num(out, "size", t.size);
    out << YAML::Key << "offset" << YAML::Value << YAML::Flow << YAML::BeginSeq << core::format_exact(t.offset.x())
        << core::format_exact(t.offset.y()) << YAML::EndSeq;
    deg(out, "yaw_deg", t.yaw);
    out << YAML::EndMap;
    out << YAML::Key << "look" << YAML::Value << YAML::Flow << YAML::BeginMap;
    num(out, "height", r.look.height);
    // [r, g, b] as files write colours; stored BGR.
    out << YAML::Key << "rgb" << YAML::Value << YAML::Flow << YAML::BeginSeq << core::format_exact(r.look.colour[2])
        << core::format_exact(r.look.colour[1]) << core::format_exact(r.look.colour[0]) << YAML::EndSeq;
    out << YAML::EndMap << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  if (!out.good()) throw std::runtime_error("robots.yaml: " + out.GetLastError());
  return std::string(out.c_str()) + "\n";
}

namespace {

// One entry of a scenario's robots (simulated: with start and noise) or of robots.yaml (without).
RobotSpec read_robot_spec(core::MapReader& r, const control::RobotConfig& robot_defaults, std::size_t i,
                          bool simulated) {
  const std::string& file = r.file();
  RobotSpec spec;
  spec.name = r.string("name", "robot" + std::to_string(i));
  if (simulated) {
    core::MapReader st(r.node("start"), r.key_path("start"), file);
    spec.start = {st.number("x"), st.number("y"), core::wrap_angle(core::deg_to_rad(st.number("yaw_deg", 0.0)))};
    st.done();
  }
  {
    core::MapReader g(r.node("goal"), r.key_path("goal"), file);
    spec.goal = {g.number("x"), g.number("y")};
    g.done();
  }
  spec.config = robot_defaults;
  if (YAML::Node rc = r.optional_node("robot")) {
    core::MapReader rr(rc, r.key_path("robot"), file);
    spec.config = read_robot_config(rr, robot_defaults);
    rr.done();
  }
  if (YAML::Node nn; simulated && (nn = r.optional_node("noise"))) {
    core::MapReader nr(nn, r.key_path("noise"), file);
    spec.noise.wheel_speed_std = nr.non_negative("wheel_speed_std", 0.0);
    spec.noise.pose_std = nr.non_negative("pose_std", 0.0);
    nr.done();
  }
  spec.look.tag.id = static_cast<int>(i);
  if (YAML::Node ln = r.optional_node("look")) {
    core::MapReader lr(ln, r.key_path("look"), file);
    spec.look.height = lr.positive("height", spec.look.height);
    spec.look.colour = read_rgb(lr, "rgb", spec.look.colour);
    lr.done();
  }
  if (YAML::Node tn = r.optional_node("tag")) {
    core::MapReader tr(tn, r.key_path("tag"), file);
    spec.look.tag.family = tr.string("family", spec.look.tag.family);
    spec.look.tag.id = tr.integer("id", spec.look.tag.id);
    spec.look.tag.size = tr.positive("size", spec.look.tag.size);
    if (YAML::Node o = tr.optional_node("offset")) spec.look.tag.offset = read_point(o, file, tr.key_path("offset"));
    spec.look.tag.yaw = core::deg_to_rad(tr.number("yaw_deg", 0.0));
    tr.done();
  }
  try {
    validate_tag_fits(spec.look, spec.config.body_radius, r.key_path("tag"));
  } catch (const core::InputError& e) {
    throw e.located(file);
  } catch (const std::invalid_argument& e) {
    core::fail_key(file, r.key_path("tag"), e.what());
  }
  spec.start_from.key = r.key_path("start");
  spec.goal_from.key = r.key_path("goal");
  return spec;
}

}  // namespace

RobotsFile load_robots_yaml(const std::filesystem::path& path) {
  const std::string file = path.string();
  core::MapReader top(core::load_yaml_file(path), "", file);
  RobotsFile out;
  if (YAML::Node c = top.optional_node("controller")) {
    core::MapReader r(c, "controller", file);
    out.controller = read_controller_params(r);
    r.done();
  }
  const YAML::Node robots = top.node("robots");
  if (!robots.IsSequence() || robots.size() == 0) core::fail_key(file, "robots", "must be a non-empty list");
  if (YAML::Node sn = top.optional_node("sensor")) out.sensor = read_sensor(sn, file, false);
  try {
    validate(RangeSensorParams{out.sensor});
  } catch (const core::InputError& e) {
    throw e.located(file);
  }
  if (YAML::Node a = top.optional_node("arena")) out.arena = read_arena(a, file);
  out.vision = top.optional_node("vision");
  for (std::size_t i = 0; i < robots.size(); ++i) {
    core::MapReader r(robots[i], index_key("robots", i), file);
    out.links.push_back(r.optional_node("link"));
    out.robots.push_back(read_robot_spec(r, {}, i, false));
    r.done();
    try {
      control::validate(out.controller, out.robots.back().config);
    } catch (const core::InputError& e) {
      throw controller_error_in(e, file);
    }
  }
  top.done();
  return out;
}

void read_tuning_file(const std::filesystem::path& path, control::ControllerParams& controller,
                      control::RobotConfig& robot) {
  const std::string file = path.string();
  core::MapReader top(core::load_yaml_file(path), "", file);
  if (YAML::Node c = top.optional_node("controller")) {
    core::MapReader r(c, "controller", file);
    controller = read_controller_params(r, controller);
    r.done();
  }
  if (YAML::Node rn = top.optional_node("robot")) {
    core::MapReader r(rn, "robot", file);
    robot = read_robot_config(r, robot);
    r.done();
  }
  top.done();
  try {
    control::validate(controller, robot);
  } catch (const core::InputError& e) {
    throw controller_error_in(e, file);
  }
}

Scenario load_scenario(const std::filesystem::path& path) {
  Scenario s;
  s.source = path.string();
  const std::string& file = s.source;
  core::MapReader top(core::load_yaml_file(path), "", file);
  s.name = top.string("name", path.stem().string());
  s.description = top.string("description", "");
  s.dt = top.positive("dt", s.dt);
  s.duration = top.positive("duration", s.duration);
  const int seed = top.integer("seed", 1);
  if (seed < 0) top.fail("seed", "must not be negative, got " + std::to_string(seed));  // as --seed
  s.seed = static_cast<std::uint64_t>(seed);
  if (s.dt > 0.5) top.fail("dt", "must be at most 0.5 s, got " + std::to_string(s.dt));
  read_world(top, s.world, path.parent_path());

  if (YAML::Node c = top.optional_node("controller")) {
    core::MapReader r(c, "controller", file);
    s.controller = read_controller_params(r);
    r.done();
  }
  if (YAML::Node sn = top.optional_node("sensor")) s.sensor = read_sensor(sn, file, true);
  if (YAML::Node cn = top.optional_node("camera")) {
    core::MapReader r(cn, "camera", file);
    if (r.has("file")) {
      const std::filesystem::path p = path.parent_path() / r.string("file");
      if (!std::filesystem::is_regular_file(p)) r.fail("file", "calibration file '" + p.string() + "' does not exist");
      s.camera_file = p.string();
    } else {
      calibration::OverheadRig rig;
      rig.height = r.positive("height", rig.height);
      rig.tilt = core::deg_to_rad(r.non_negative("tilt_deg", 0.0));
      rig.yaw = core::deg_to_rad(r.number("yaw_deg", 0.0));
      rig.hfov = core::deg_to_rad(r.positive("hfov_deg", core::rad_to_deg(rig.hfov)));
      rig.width = r.integer("width", rig.width);
      rig.height_px = r.integer("height_px", rig.height_px);
      // Checked before any frame is allocated.
      for (const auto& [key, px] : {std::pair{"width", rig.width}, std::pair{"height_px", rig.height_px}})
        if (px < 16 || px > kMaxImageSide)
          r.fail(key, "must be 16 to " + std::to_string(kMaxImageSide) + " px, got " + std::to_string(px));
      if (static_cast<double>(rig.width) * rig.height_px > kMaxImagePixels)
        r.fail("width", "width x height_px is at most " + core::format_number(kMaxImagePixels) + " px, got " +
                            std::to_string(rig.width) + "x" + std::to_string(rig.height_px));
      rig.target = Vec2(0.5 * (s.world.arena.xmin + s.world.arena.xmax), 0.5 * (s.world.arena.ymin + s.world.arena.ymax));
      if (YAML::Node t = r.optional_node("target")) rig.target = read_point(t, file, r.key_path("target"));
      rig.model = r.choice("model", calibration::kDistortionModelNames, rig.model);
      const std::size_t n = calibration::distortion_count(rig.model);
      rig.distortion.assign(n, 0.0);
      if (YAML::Node d = r.optional_node("distortion")) {
        if (!d.IsSequence() || d.size() != n)
          r.fail("distortion", "the " + std::string(calibration::kDistortionModelNames.name(rig.model)) +
                                   " model takes " + std::to_string(n) + " coefficients");
        for (std::size_t k = 0; k < n; ++k)
          rig.distortion[k] = core::as_number(d[k], file, index_key(r.key_path("distortion"), k));
      }
      s.camera_rig = rig;
    }
    r.done();
  }
  s.vision = top.optional_node("vision");
  if (YAML::Node rn = top.optional_node("render")) {
    core::MapReader r(rn, "render", file);
    RenderParams& p = s.render;
    p.floor_colour = read_rgb(r, "floor_rgb", p.floor_colour);
    p.grid_spacing = r.non_negative("grid_spacing", p.grid_spacing);
    p.supersample = r.integer("supersample", p.supersample);
    p.light_gradient = r.non_negative("light_gradient", p.light_gradient);
    p.vignetting = r.non_negative("vignetting", p.vignetting);
    p.noise_std = r.non_negative("noise_std", p.noise_std);
    p.defocus_sigma = r.non_negative("defocus_sigma", p.defocus_sigma);
    p.exposure = r.non_negative("exposure", p.exposure);
    p.motion_samples = r.integer("motion_samples", p.motion_samples);
    p.jpeg_quality = r.integer("jpeg_quality", p.jpeg_quality);
    p.distractors = r.integer("distractors", p.distractors);
    r.done();
    try {
      validate(p);
    } catch (const core::InputError& e) {
      throw e.located(file);
    }
  }
  s.render.seed = s.seed;
  control::RobotConfig robot_defaults;
  if (YAML::Node rc = top.optional_node("robot")) {
    core::MapReader r(rc, "robot", file);
    robot_defaults = read_robot_config(r);
    r.done();
  }
  const YAML::Node robots = top.node("robots");
  if (!robots.IsSequence() || robots.size() == 0) core::fail_key(file, "robots", "must be a non-empty list");
  for (std::size_t i = 0; i < robots.size(); ++i) {
    core::MapReader r(robots[i], index_key("robots", i), file);
    s.robots.push_back(read_robot_spec(r, robot_defaults, i, true));
    r.done();
  }
  top.done();
  validate_scenario(s);
  return s;
}

calibration::CameraModel scenario_camera(const Scenario& s, std::optional<cv::Size> size) {
  try {
    if (!s.camera_file.empty()) {
      calibration::CameraModel cam = calibration::load_camera_yaml(s.camera_file);
      if (size && (size->width != cam.intrinsics().width || size->height != cam.intrinsics().height))
        core::fail_argument("--size", "the calibration file '" + s.camera_file + "' is for " +
                                          std::to_string(cam.intrinsics().width) + "x" +
                                          std::to_string(cam.intrinsics().height));
      return cam;
    }
    calibration::OverheadRig rig;
    const Arena& a = s.world.arena;
    if (s.camera_rig) {
      rig = *s.camera_rig;
    } else {
      // Straight down over the centre, high enough that the arena and 5 % around it are in view.
      rig.hfov = core::deg_to_rad(70.0);
      rig.target = Vec2(0.5 * (a.xmin + a.xmax), 0.5 * (a.ymin + a.ymax));
    }
    if (size) {
      rig.width = size->width;
      rig.height_px = size->height;
    }
    if (!s.camera_rig) {
      // The margin holds on the plane of the highest robot top, where the tags are.
      double top = 0.0;
      for (const auto& r : s.robots) top = std::max(top, r.look.height);
      const double tan_h = std::tan(rig.hfov / 2.0), tan_v = tan_h * rig.height_px / rig.width;
      rig.height = top + std::max(1.05 * (a.xmax - a.xmin) / 2.0 / tan_h, 1.05 * (a.ymax - a.ymin) / 2.0 / tan_v);
    }
    return calibration::CameraModel::from_rig(rig);
  } catch (const core::InputError& e) {
    throw e.located(s.source);
  }
}

namespace {

[[noreturn]] void fail_at(const Scenario& s, const RobotSpec::Origin& where, const std::string& what) {
  if (!where.argument.empty()) core::fail_argument(where.argument, what);
  core::fail_key(s.source, where.key, what);
}

}  // namespace

void validate_scenario(const Scenario& s) {
  try {
    validate(s.world);
    validate(s.sensor);
  } catch (const core::InputError& e) {
    throw e.located(s.source);
  }
  if (s.duration < s.dt)
    core::fail_key(s.source, "duration", "must be at least dt (" + core::format_number(s.dt) + " s), got " +
                                             core::format_number(s.duration));
  // Checked before any run: a run of more ticks would take hours and gigabytes of log.
  if (s.duration / s.dt > kMaxTicks + 0.5)
    core::fail_key(s.source, "duration", "a run is at most " + std::to_string(static_cast<long>(kMaxTicks)) +
                                             " ticks; " + core::format_number(s.duration) + " s at dt " +
                                             core::format_number(s.dt) + " s is " +
                                             core::format_number(s.duration / s.dt) + " (raise dt or shorten it)");
  const Arena& a = s.world.arena;
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const RobotSpec& r = s.robots[i];
    try {
      control::validate(s.controller, r.config);
    } catch (const core::InputError& e) {
      throw controller_error_in(e, s.source);
    }
    auto inside_arena = [&](Vec2 p, double margin) {
      return p.x() >= a.xmin + margin && p.x() <= a.xmax - margin && p.y() >= a.ymin + margin &&
             p.y() <= a.ymax - margin;
    };
    if (!inside_arena(r.start.position(), 0.0)) fail_at(s, r.start_from, "outside the arena");
    if (!inside_arena(r.goal, 0.0)) fail_at(s, r.goal_from, "outside the arena");
    const double c0 = clearance(s.world, 0.0, r.start.position());
    if (c0 < r.config.body_radius)
      fail_at(s, r.start_from,
              "the robot's body (radius " + std::to_string(r.config.body_radius) +
                  " m) overlaps an obstacle or wall (clearance " + std::to_string(c0) + " m)");
    if (clearance(s.world, 0.0, r.goal) <= 0.0) fail_at(s, r.goal_from, "inside an obstacle");
    for (std::size_t j = 0; j < i; ++j) {
      const RobotSpec& o = s.robots[j];
      if ((o.start.position() - r.start.position()).norm() < o.config.body_radius + r.config.body_radius)
        fail_at(s, r.start_from, "overlaps the start of " + o.name);
    }
  }
}

}  // namespace smbc::sim
