// The whole controller of the paper (Fig. 2), one tick:
//   1. Perception: F_obs from the ranges (eq. 9).
//   2. Behaviour layers in priority order (OA over DTG, or the summed-field baseline alone).
//   3. Arbitration: weights from the claims, phi_ref (eq. 22-23).
//   4. Velocity reference (eq. 24), zero once the goal is within goal_tolerance.
//   5. Low-level motion controller to wheel speeds (eq. 2-8).
// A robot whose pose is not valid gets a zero command and the controller starts afresh.
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "smbc/control/behaviour.hpp"
#include "smbc/control/drive_to_goal.hpp"
#include "smbc/control/escape.hpp"
#include "smbc/control/motion_controller.hpp"
#include "smbc/control/obstacle_avoidance.hpp"
#include "smbc/control/route.hpp"
#include "smbc/control/speed_governor.hpp"
#include "smbc/control/time_to_collision.hpp"
#include "smbc/control/velocity_profile.hpp"
#include "smbc/core/names.hpp"

namespace smbc::control {

enum class ControllerKind {
  Smc,             // the paper plus the distance addition of SPEC-control.md (default)
  PaperLiteral,    // the paper as printed, with only its errata corrected
  PotentialField,  // the summed-field baseline
};

// The names of scenario files, robots.yaml, logs and --controller.
inline constexpr core::Names<ControllerKind, 3> kControllerKindNames({{{ControllerKind::Smc, "smc"},
                                                                       {ControllerKind::PaperLiteral, "paper-literal"},
                                                                       {ControllerKind::PotentialField,
                                                                        "potential-field"}}});
inline std::optional<ControllerKind> parse_controller_kind(std::string_view name) {
  return kControllerKindNames.parse(name);
}
inline std::string_view to_string(ControllerKind kind) { return kControllerKindNames.name(kind); }

struct ControllerParams {
  ControllerKind kind = ControllerKind::Smc;
  // force units * m^2, gain of eq. 9 (A in the paper). The paper's controller is blind to it (|F|
  // cancels in eq. 16, 21-22); it matters for the potential-field baseline, which collides at 0.05
  // and 0.1 and neither collides nor arrives from 0.2 to 4 on the paper's scenarios (README).
  double k_rep = 0.2;
  double goal_tolerance = 0.05; // m, the goal is reached within this distance
  // Not in the paper (off in paper-literal): obstacles further than the goal plus the body radius
  // and stop margin are not in the way. Without it, eq. 22 gives A = 1 to a wall behind a goal
  // that the robot drives straight at, and OA turns it away from a goal 0.5 m before a wall.
  bool goal_mask = true;
  // Not in the paper (smc only, on by default since 2026-12-24): eq. 9 sums only the nearest
  // obstacle (hit points less than the body's width plus stop margins apart belong to one) and
  // whatever is within d_safe. Summed, a door's two posts read as one wall when the robot comes at
  // them at an angle, and BARN's clutter pushes it from every side (0.84 against 0.92 success, README).
  bool nearest_obstacle = true;
  // m; with nearest_obstacle, the width over which its cuts fade (ObstacleFilter::fade), so that
  // F_obs is continuous in the ranges where the nearest obstacle changes; 0: hard cuts.
  double nearest_fade = 0.3;
  DriveToGoalParams dtg;
  ObstacleAvoidanceParams oa;
  VelocityProfileParams velocity;
  // Not in the paper (smc only, on by default): the wheel command's forward speed capped
  // by the free distance along its arc (speed_governor.hpp).
  SpeedGovernorParams governor;
  // Not in the paper (smc only, on by default): boundary following out of local minima and loops
  // (escape.hpp), above OA.
  EscapeParams escape;
  // Not in the paper (smc only, on by default): steering by the moving obstacles' velocities
  // (time_to_collision.hpp), above everything else. Without movers it claims nothing.
  TimeToCollisionParams ttc;
  // Not in the paper (smc only): an obstacle memory and a route over it, whose waypoint DTG and
  // the time-to-collision layer steer to (route.hpp).
  RouteParams route;
  MotionControllerParams motion;
};

// The hits eq. 9 sums for this controller and robot, the goal `goal_distance` away.
ObstacleFilter obstacle_filter(const ControllerParams& params, const RobotConfig& robot, double goal_distance);

// Throws core::InputError naming the quantity by its field (e.g. "velocity.v_max: must be a positive
// number"; the robot's as "robot.axle_length").
void validate(const ControllerParams& params, const RobotConfig& robot);

struct ControlInput {
  double t = 0.0;   // s, capture time of the observation
  double dt = 0.0;  // s, control period
  Pose2 pose;
  bool pose_valid = true;  // false: the pose is lost, the command is zero
  Vec2 goal = Vec2::Zero();
  std::span<const RangeReading> ranges;
  // The wheel speeds the robot actually ran at over the last period, when they are measured (a
  // recording, whose robots never got these commands); unset: the last command, as saturated, is
  // taken as applied. The sliding-mode steps must continue from what was applied (smc.hpp).
  std::optional<WheelSpeeds> applied = std::nullopt;
  // Moving obstacles and other robots with their velocities, for the time-to-collision layer; the
  // others read only the ranges, in which the movers also show.
  std::span<const MovingDisc> movers = {};
};

// What one behaviour layer did in one tick.
struct LayerTrace {
  std::string_view name;  // Behaviour::name() (static storage: outlives the controller)
  double claim = 0.0;     // [0, 1], BehaviourOutput::claim
  double weight = 0.0;    // w_i of the arbitration (eq. 22 generalised, arbitration.hpp)
  double dphi = 0.0;      // rad, BehaviourOutput::dphi
};

// Most layers a controller stacks. Fixed so that the trace is a plain value: a tick, and every
// copy of its trace (the simulator keeps one per record), allocates nothing.
inline constexpr std::size_t kMaxLayers = 8;

// Every intermediate quantity of one tick, for logs and overlays.
struct ControlTrace {
  double v_ref = 0.0;     // m/s
  double phi_ref = 0.0;   // rad
  // The paper's two layers, copied from `layers()` by the controller for the log columns; 0 when
  // the stack has no such layer (the potential-field baseline) or no layer ran.
  double dphi_oa = 0.0;   // rad, dphi of the "oa" layer
  double dphi_dtg = 0.0;  // rad, dphi of the "dtg" layer
  double a = 0.0;         // weight of OA (eq. 22)
  double b = 0.0;         // weight of DTG
  double f_obs = 0.0;     // |F_obs|
  // Directions of the two forces (world frame, rad CCW from +x), for overlays: F_obs of eq. 9
  // (away from the obstacles; 0 when |F_obs| = 0) and F_atr of eq. 10 (toward the goal; 0 at it).
  double f_obs_dir = 0.0;
  double f_atr_dir = 0.0;
  double min_range = 0.0; // m, +inf when nothing is sensed
  bool goal_reached = false;
  // One entry per layer, in priority order (the first claims first). Every layer is listed on
  // every tick; when none ran (goal reached, pose lost) its claim, weight and dphi are 0.
  std::array<LayerTrace, kMaxLayers> layer_entries{};
  std::size_t layer_count = 0;

  std::span<const LayerTrace> layers() const { return {layer_entries.data(), layer_count}; }
};

struct ControlOutput {
  WheelSpeeds wheels;
  ControlTrace trace;
};

class Controller {
 public:
  Controller(const ControllerParams& params, const RobotConfig& robot);

  ControlOutput step(const ControlInput& in);
  void reset();
  const ControllerParams& params() const { return params_; }

 private:
  static constexpr std::size_t kNoLayer = kMaxLayers;

  // One step, given the wheel speeds the robot ran at since the last one (measured, or wheels_).
  ControlOutput compute(const ControlInput& in, const WheelSpeeds& applied);
  // Appends a layer below those already stacked (lower priority). The constructor's only way in.
  void add_layer(std::unique_ptr<Behaviour> layer);
  // Fills trace.layer_entries from this tick's outputs_ and weights_ (ran) or with zeros, and the
  // legacy columns dphi_oa, a, dphi_dtg, b from those entries.
  void record_layers(ControlTrace& trace, bool ran) const;

  ControllerParams params_;
  RobotConfig robot_;
  std::vector<std::unique_ptr<Behaviour>> layers_;  // priority order
  std::vector<BehaviourOutput> outputs_;            // per layer, reused every tick
  std::vector<double> weights_;                     // per layer, reused every tick
  // eq. 9's per-ray scratch (obstacle_force), reserved for kReservedRays so that a step allocates
  // nothing up to that many rays
  static constexpr std::size_t kReservedRays = 1024;
  std::vector<double> ray_scratch_;
  // the wheel speeds the robot runs at over the coming period, when nothing measures them: the last
  // command through the wheels' acceleration limit (limit_wheels). For the speed governor, which
  // must know how fast the robot still goes; the motion controller keeps its own (smc.hpp).
  WheelSpeeds wheels_;
  std::size_t oa_layer_ = kNoLayer;                 // index of the "oa" layer, for the legacy columns
  std::size_t dtg_layer_ = kNoLayer;                // index of the "dtg" layer
  MotionController motion_;
  std::optional<Route> route_;  // when params_.route.enabled; kept over lost poses (world frame)
  std::optional<double> t_start_;
  bool reached_ = false;
};

}  // namespace smbc::control
