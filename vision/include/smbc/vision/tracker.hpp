// A per-robot pose tracker: an extended Kalman filter on the unicycle (eq. 1 of the paper) that
// dead-reckons through the wheel commands the robot was sent and corrects with tag observations.
//   1. Commands are stored as (time, v, omega), piecewise constant: a command issued at tc applies
//      on [tc, next command); before the first command the wheels are zero.
//   2. A frame (observe or miss) at t first predicts the state from the filter's time to t, one
//      constant piece at a time: the pose by the exact arc (control::integrate_pose), the
//      covariance by P <- F P F^T + G Sigma G^T (1 s)/dt, F and G the arc's Jacobians with respect
//      to the pose and to (v, omega) (control::arc_jacobians), Sigma = diag(process_v^2, process_omega^2). The speed errors are
//      white noise: their mean over a piece of duration dt has variance process^2 (1 s)/dt, so a straight run grows the
//      position variance by process_v^2 per second whatever the frame rate or the command pieces.
//   3. The observation updates with H = I3, the yaw innovation wrapped into (-pi, pi]; it is
//      accepted only when its squared Mahalanobis distance is within gate_chi2 (Joseph form, so the
//      covariance stays symmetric positive definite).
//   4. Rejected observations build a candidate track (initialised at the first one, gated and
//      updated like the track); when reinit_after of them in a row agree, the candidate replaces
//      the track: the robot was picked up and put down elsewhere. An accepted observation drops
//      the candidate, so scattered false detections never move the track.
//   5. After lost_after s without an accepted observation the track is dropped; the next
//      observation initialises it afresh, as the first one did.
//   6. Commands older than the one in force at the filter's time are pruned.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string_view>
#include <vector>

#include "smbc/control/plant.hpp"
#include "smbc/control/types.hpp"
#include "smbc/core/names.hpp"

namespace smbc::vision {

enum class TrackStatus {
  Tracked,    // the last frame accepted an observation
  Predicted,  // dead reckoning since the last accepted observation, within lost_after
  Lost,       // never observed, or no observation accepted for longer than lost_after
};

// The names of logs and overlays.
inline constexpr core::Names<TrackStatus, 3> kTrackStatusNames(
    {{{TrackStatus::Tracked, "tracked"}, {TrackStatus::Predicted, "predicted"}, {TrackStatus::Lost, "lost"}}});
inline std::string_view to_string(TrackStatus status) { return kTrackStatusNames.name(status); }

struct TrackerParams {
  // Std of an observed tag position and yaw: a real camera's errors, above the rendered frames'
  // (0.02-0.26 mm and 0.02-0.23 deg RMS with the corner fit; 0.4 mm and 0.3 deg without).
  double sigma_xy = 0.001;  // m
  double sigma_yaw = 0.006; // rad
  // m/s, std of the wheel-speed error: the position variance grows by process_v^2 * 1 s per second
  // driven (step 2).
  double process_v = 0.05;
  double process_omega = 0.3;  // rad/s, std of the turn-rate error, per second as process_v
  double gate_chi2 = 16.27;    // Mahalanobis gate on (x, y, yaw) innovations, 3 dof, 0.1 %
  // Consecutive gated-out observations, consistent with each other, that re-initialise the track at
  // the observation (robot picked up and moved), >= 1.
  int reinit_after = 3;
  double lost_after = 0.5;  // s since the last accepted observation after which the robot is lost
};

// Throws core::InputError naming the field as "tracker.KEY".
void validate(const TrackerParams& params);

class Tracker {
 public:
  // axle_length: m, > 0 (turns wheel speeds into omega, eq. 1).
  Tracker(const TrackerParams& params, double axle_length);

  // The wheel speeds the robot applies from time t (s) on, until the next command (piecewise
  // constant). A command at or before a stored one replaces the commands from t on (the robot
  // applies the last it was sent); one before the filter's time changes only what follows it, the
  // past is not replayed. Throws core::InputError when t or a speed is not finite.
  void command(double t, const control::WheelSpeeds& wheels);

  // An observation of the pose captured at time t. Returns true if accepted: the first one (and
  // the first after the robot was lost) initialises; later ones are gated, and the one that
  // completes reinit_after consistent rejections re-initialises (also true). A non-finite
  // observation is a frame without an observation (false). A t before the filter's time is
  // ignored (false, nothing changes): frames arrive in order, and a late one is stale.
  bool observe(double t, const control::Pose2& observed);
  // A frame at time t without an observation of this robot; ignored when t is before time().
  void miss(double t);

  // Lost before the first accepted observation and when t - last accepted > lost_after; Tracked
  // if the last frame (the last observe/miss call) accepted an observation; else Predicted.
  TrackStatus status(double t) const;

  // The pose predicted to time t through the commands, without changing the filter: the latency
  // compensation to the time the command leaves. nullopt when lost at t, or when t is before
  // time() (the commands before it are gone).
  std::optional<control::Pose2> predict(double t) const;

  // Of the state at time(); infinite variances (nothing known) when there is no track.
  const Eigen::Matrix3d& covariance() const;
  // s, time of the filter state: that of the last frame; -infinity before the first.
  double time() const { return time_; }
  // Back to lost, no commands, no frame yet.
  void reset();

 private:
  struct Command {
    double t;  // s
    control::BodyVelocity vel;
  };
  struct Estimate {
    control::Pose2 pose;
    Eigen::Matrix3d cov;
  };

  // Step 2: one constant piece of duration dt > 0, then from time_ to t through the commands.
  void predict_piece(Estimate& e, const control::BodyVelocity& vel, double dt) const;
  void propagate(Estimate& e, double t) const;
  // Step 3: false (and e unchanged) when z is outside the gate.
  bool update(Estimate& e, const control::Pose2& z) const;
  // Steps 2, 5 and 6 for a frame at t: false (and nothing changes) when t is not finite or before time_.
  bool begin_frame(double t);

  TrackerParams params_;
  double axle_length_;
  Eigen::Matrix3d obs_cov_;        // R: the observation's covariance
  std::vector<Command> commands_;  // strictly increasing times
  std::optional<Estimate> track_;
  std::optional<Estimate> candidate_;  // step 4
  int candidate_count_ = 0;            // rejections the candidate holds, while candidate_
  double time_ = -std::numeric_limits<double>::infinity();
  double last_accepted_ = 0.0;  // s, valid while track_
  bool last_frame_accepted_ = false;
};

}  // namespace smbc::vision
