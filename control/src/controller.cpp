#include "smbc/control/controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "smbc/core/angle.hpp"
#include "smbc/control/arbitration.hpp"
#include "smbc/control/plant.hpp"
#include "smbc/control/potential_field.hpp"
#include "smbc/core/input_error.hpp"

namespace smbc::control {

namespace {

void require(bool ok, const char* name, const char* what, double value) {
  if (!ok) throw core::InputError::quantity(name, std::string(what) + ", got " + std::to_string(value));
}
void positive(const char* name, double v) { require(std::isfinite(v) && v > 0.0, name, "must be a positive number", v); }
void non_negative(const char* name, double v) {
  require(std::isfinite(v) && v >= 0.0, name, "must be a non-negative number", v);
}

}  // namespace

ObstacleFilter obstacle_filter(const ControllerParams& params, const RobotConfig& robot, double goal_distance) {
  ObstacleFilter f;
  if (params.kind != ControllerKind::Smc) return f;  // both additions are ours: not in the print or the baseline
  const double margin = stop_distance(params.oa, robot);
  if (params.goal_mask) f.ignore_beyond = goal_distance + margin;
  if (params.nearest_obstacle) {
    f.cluster_gap = 2.0 * margin;  // a gap the robot fits through separates two obstacles
    f.keep_within = params.oa.d_safe;
    f.fade = params.nearest_fade;
  }
  return f;
}

// The names are the structs' own fields ("velocity.v_max", "robot.axle_length"); a reader of a file
// maps them to its keys (sim/src/scenario.cpp).
void validate(const ControllerParams& p, const RobotConfig& r) {
  positive("robot.axle_length", r.axle_length);
  positive("robot.wheel_radius", r.wheel_radius);
  positive("robot.body_radius", r.body_radius);
  positive("robot.max_wheel_speed", r.max_wheel_speed);
  positive("robot.max_wheel_accel", r.max_wheel_accel);
  positive("k_rep", p.k_rep);
  positive("goal_tolerance", p.goal_tolerance);
  positive("dtg.k_att", p.dtg.k_att);
  non_negative("dtg.d_r", p.dtg.d_r);
  non_negative("dtg.d_phi", p.dtg.d_phi);
  non_negative("oa.d_r", p.oa.d_r);
  non_negative("oa.d_phi", p.oa.d_phi);
  require(std::isfinite(p.oa.side_hysteresis) && p.oa.side_hysteresis >= 0.0 && p.oa.side_hysteresis < 1.0,
          "oa.side_hysteresis", "must be in [0, 1)", p.oa.side_hysteresis);
  positive("oa.d_safe", p.oa.d_safe);
  non_negative("oa.stop_margin", p.oa.stop_margin);
  require(p.oa.d_safe > stop_distance(p.oa, r), "oa.d_safe", "must exceed the body radius + the stop margin",
          p.oa.d_safe);
  non_negative("oa.gamma_max", core::rad_to_deg(p.oa.gamma_max));  // reported in degrees, as files write it
  require(p.oa.gamma_max <= std::numbers::pi / 2.0, "oa.gamma_max", "must be at most 90 degrees",
          core::rad_to_deg(p.oa.gamma_max));
  positive("velocity.v_max", p.velocity.v_max);
  require(p.velocity.v_max <= r.max_wheel_speed, "velocity.v_max", "must not exceed the robot's max_wheel_speed",
          p.velocity.v_max);
  positive("velocity.accel", p.velocity.accel);
  require(std::isfinite(p.velocity.obstacle_min_scale) && p.velocity.obstacle_min_scale > 0.0 &&
              p.velocity.obstacle_min_scale <= 1.0,
          "velocity.obstacle_min_scale", "must be in (0, 1]", p.velocity.obstacle_min_scale);
  require(std::isfinite(p.velocity.turn_min_scale) && p.velocity.turn_min_scale > 0.0 && p.velocity.turn_min_scale <= 1.0,
          "velocity.turn_min_scale", "must be in (0, 1]", p.velocity.turn_min_scale);
  positive("velocity.turn_full", p.velocity.turn_full);
  non_negative("oa.d_far", p.oa.d_far);
  require(p.oa.d_far == 0.0 || p.oa.d_far > p.oa.d_safe, "oa.d_far", "must be 0 (off) or beyond d_safe", p.oa.d_far);
  non_negative("nearest_fade", p.nearest_fade);
  non_negative("governor.margin", p.governor.margin);
  non_negative("governor.inner_margin", p.governor.inner_margin);
  non_negative("governor.latency", p.governor.latency);
  require(p.governor.brake_share > 0.0 && p.governor.brake_share <= 1.0, "governor.brake_share", "must be in (0, 1]",
          p.governor.brake_share);
  positive("escape.stall_time", p.escape.stall_time);
  non_negative("escape.progress", p.escape.progress);
  positive("escape.sweep_time", p.escape.sweep_time);
  positive("escape.leave_clear", p.escape.leave_clear);
  non_negative("escape.leave_progress", p.escape.leave_progress);
  non_negative("escape.return_radius", p.escape.return_radius);
  require(p.escape.return_radius == 0.0 || p.escape.stall_time < Escape::kTrailSpan, "escape.stall_time",
          "must be shorter than the escape's 64 s trail while escape_return_radius is positive", p.escape.stall_time);
  non_negative("motion.d_r", p.motion.d_r);
  non_negative("motion.d_phi", p.motion.d_phi);
  positive("ttc.horizon", p.ttc.horizon);
  non_negative("ttc.pass_bias", core::rad_to_deg(p.ttc.pass_bias));
  non_negative("ttc.hysteresis", core::rad_to_deg(p.ttc.hysteresis));
  non_negative("ttc.margin", p.ttc.margin);
  positive("route.cell", p.route.cell);
  require(std::isfinite(p.route.extent) && p.route.extent >= 4.0 * p.route.cell && p.route.extent / p.route.cell <= 4096.0,
          "route.extent", "must be 4 to 4096 cells (route.cell) wide", p.route.extent);
  non_negative("route.margin", p.route.margin);
  positive("route.lookahead", p.route.lookahead);
  positive("route.clearance", p.route.clearance);
  non_negative("route.clearance_cost", p.route.clearance_cost);
  non_negative("route.replan_period", p.route.replan_period);
  require(p.motion.v_cap >= 0.0, "motion.v_cap", "must be non-negative (+inf: none)", p.motion.v_cap);
  positive("motion.lookahead", p.motion.lookahead);
  positive("motion.max_ref_error", p.motion.max_ref_error);
}

namespace {

ControllerParams effective(ControllerParams p) {
  if (p.kind == ControllerKind::PaperLiteral) {
    p.oa.distance_addition = false;
    p.goal_mask = false;
    p.velocity.obstacle_min_scale = 1.0;
    p.velocity.turn_min_scale = 1.0;
    p.oa.d_far = 0.0;
    p.oa.release_behind = false;
    p.nearest_obstacle = false;
  }
  if (p.kind != ControllerKind::Smc) {  // ours: not in the print or the baseline
    p.governor.enabled = false;
    p.escape.enabled = false;
    p.ttc.enabled = false;
    p.route.enabled = false;
    p.velocity.cap = false;
  }
  return p;
}

MotionControllerParams motion_params(const ControllerParams& p) {
  MotionControllerParams m = p.motion;
  if (p.velocity.cap) m.v_cap = p.velocity.v_max;
  return m;
}

}  // namespace

Controller::Controller(const ControllerParams& params, const RobotConfig& robot)
    : params_(effective(params)), robot_(robot), motion_(motion_params(params_), robot) {
  // The stack, highest priority first: one line per layer.
  if (params_.kind == ControllerKind::PotentialField) {
    add_layer(std::make_unique<PotentialField>(params_.dtg.k_att));
  } else {
    if (params_.ttc.enabled)
      add_layer(std::make_unique<TimeToCollision>(params_.ttc, params_.velocity.v_max, params_.oa.d_safe,
                                                  stop_distance(params_.oa, robot_)));
    if (params_.escape.enabled)
      add_layer(std::make_unique<Escape>(params_.escape, params_.oa.d_safe, stop_distance(params_.oa, robot_),
                                         robot_.body_radius));
    add_layer(std::make_unique<ObstacleAvoidance>(params_.oa));
    add_layer(std::make_unique<DriveToGoal>(params_.dtg));
  }
  if (params_.route.enabled) route_.emplace(params_.route, robot_.body_radius, stop_distance(params_.oa, robot_));
  outputs_.resize(layers_.size());
  weights_.resize(layers_.size());
  ray_scratch_.reserve(2 * kReservedRays);
}

void Controller::add_layer(std::unique_ptr<Behaviour> layer) {
  if (layers_.size() == kMaxLayers)
    throw std::length_error("control::Controller: more than " + std::to_string(kMaxLayers) + " behaviour layers");
  // The legacy columns of the trace name the paper's two layers: found once here, not per tick.
  if (layer->name() == "oa") oa_layer_ = layers_.size();
  if (layer->name() == "dtg") dtg_layer_ = layers_.size();
  layers_.push_back(std::move(layer));
}

void Controller::record_layers(ControlTrace& trace, bool ran) const {
  trace.layer_count = layers_.size();
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    trace.layer_entries[i] = ran ? LayerTrace{layers_[i]->name(), outputs_[i].claim, weights_[i], outputs_[i].dphi}
                                 : LayerTrace{layers_[i]->name(), 0.0, 0.0, 0.0};
  }
  if (oa_layer_ != kNoLayer) {
    trace.dphi_oa = trace.layer_entries[oa_layer_].dphi;
    trace.a = trace.layer_entries[oa_layer_].weight;
  }
  if (dtg_layer_ != kNoLayer) {
    trace.dphi_dtg = trace.layer_entries[dtg_layer_].dphi;
    trace.b = trace.layer_entries[dtg_layer_].weight;
  }
}

void Controller::reset() {
  for (auto& layer : layers_) layer->reset();
  motion_.reset();
  t_start_.reset();
  reached_ = false;
}

ControlOutput Controller::step(const ControlInput& in) {
  const WheelSpeeds applied = in.applied.value_or(wheels_);
  ControlOutput out = compute(in, applied);
  wheels_ = limit_wheels(out.wheels, applied, robot_, in.dt);
  return out;
}

ControlOutput Controller::compute(const ControlInput& in, const WheelSpeeds& applied) {
  ControlOutput out;
  if (!in.pose_valid) {
    // Never guess: a lost robot stops, and starts afresh when it is seen again.
    reset();
    record_layers(out.trace, false);
    return out;
  }
  if (!t_start_) t_start_ = in.t;

  const Vec2 to_goal = in.goal - in.pose.position();
  const double goal_distance = to_goal.norm();
  ray_scratch_.resize(std::max(ray_scratch_.size(), 2 * in.ranges.size()));
  Perception per{in.t, in.dt, in.pose, in.goal, robot_,
                 obstacle_force(in.ranges, in.pose.yaw, params_.k_rep,
                                obstacle_filter(params_, robot_, goal_distance), ray_scratch_),
                 in.ranges,
                 body_velocity(applied, robot_.axle_length).v * Vec2(std::cos(in.pose.yaw), std::sin(in.pose.yaw)),
                 in.movers};
  if (route_) per.waypoint = route_->update(per);
  out.trace.f_obs = per.obstacles.force.norm();
  if (out.trace.f_obs > 0.0) out.trace.f_obs_dir = std::atan2(per.obstacles.force.y(), per.obstacles.force.x());
  if (goal_distance > 0.0) out.trace.f_atr_dir = std::atan2(to_goal.y(), to_goal.x());
  out.trace.min_range = per.obstacles.min_range;

  if (goal_distance < params_.goal_tolerance) reached_ = true;
  out.trace.goal_reached = reached_;
  out.trace.phi_ref = in.pose.yaw;
  if (reached_) {
    motion_.reset();
    record_layers(out.trace, false);
    return out;
  }

  for (std::size_t i = 0; i < layers_.size(); ++i) outputs_[i] = layers_[i]->step(per);
  arbitration_weights(outputs_, weights_);
  out.trace.phi_ref = arbitrate(in.pose.yaw, outputs_, weights_);  // eq. 23
  record_layers(out.trace, true);

  double v_ref = velocity_reference(params_.velocity, in.t - *t_start_, goal_distance);  // eq. 24
  if (params_.velocity.obstacle_min_scale < 1.0) {
    const double p = proximity(per.obstacles.min_range, params_.oa.d_safe, stop_distance(params_.oa, robot_));
    v_ref *= 1.0 - (1.0 - params_.velocity.obstacle_min_scale) * p;
  }
  v_ref *= turn_scale(params_.velocity, core::wrap_angle(out.trace.phi_ref - in.pose.yaw));
  out.trace.v_ref = v_ref;
  out.wheels = govern_speed(motion_.step(in.pose, v_ref, out.trace.phi_ref, in.dt, in.applied), applied, in.ranges,
                            robot_, params_.governor, in.dt);
  return out;
}

}  // namespace smbc::control
