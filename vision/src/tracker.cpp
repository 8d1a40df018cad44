// The per-robot EKF (see tracker.hpp for the steps).
#include "smbc/vision/tracker.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <string>

#include "smbc/core/angle.hpp"
#include "smbc/core/format.hpp"
#include "smbc/core/input_error.hpp"

namespace smbc::vision {

namespace {

void require(bool ok, const char* key, const char* what, double value) {
  if (!ok) throw core::InputError::quantity(key, std::string(what) + ", got " + core::format_number(value));
}
void positive(const char* key, double v) { require(std::isfinite(v) && v > 0.0, key, "must be a positive number", v); }
void non_negative(const char* key, double v) {
  require(std::isfinite(v) && v >= 0.0, key, "must be a non-negative number", v);
}

bool finite(const control::Pose2& q) { return std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.yaw); }

}  // namespace

void validate(const TrackerParams& p) {
  positive("tracker.sigma_xy", p.sigma_xy);
  positive("tracker.sigma_yaw", p.sigma_yaw);
  non_negative("tracker.process_v", p.process_v);
  non_negative("tracker.process_omega", p.process_omega);
  positive("tracker.gate_chi2", p.gate_chi2);
  require(p.reinit_after >= 1, "tracker.reinit_after", "must be at least 1", p.reinit_after);
  positive("tracker.lost_after", p.lost_after);
}

Tracker::Tracker(const TrackerParams& params, double axle_length) : params_(params), axle_length_(axle_length) {
  validate(params_);
  positive("robot.axle_length", axle_length_);
  const double xy = params_.sigma_xy * params_.sigma_xy;
  obs_cov_ = Eigen::Vector3d(xy, xy, params_.sigma_yaw * params_.sigma_yaw).asDiagonal();
}

void Tracker::command(double t, const control::WheelSpeeds& wheels) {
  if (!std::isfinite(t) || !std::isfinite(wheels.right) || !std::isfinite(wheels.left))
    throw core::InputError::quantity(
        "tracker.command", "time and wheel speeds must be finite, got t " + core::format_number(t) + ", right " +
                               core::format_number(wheels.right) + ", left " + core::format_number(wheels.left));
  commands_.erase(std::ranges::lower_bound(commands_, t, {}, &Command::t), commands_.end());
  commands_.push_back({t, control::body_velocity(wheels, axle_length_)});
}

void Tracker::predict_piece(Estimate& e, const control::BodyVelocity& vel, double dt) const {
  const control::ArcJacobians j = control::arc_jacobians(e.pose, vel, dt);
  // The mean of a white speed error over dt has variance process^2 (1 s)/dt (header, step 2).
  const Eigen::Vector2d noise(params_.process_v * params_.process_v / dt,
                              params_.process_omega * params_.process_omega / dt);
  e.cov = j.state * e.cov * j.state.transpose() + j.velocity * noise.asDiagonal() * j.velocity.transpose();
  e.pose = control::integrate_pose(e.pose, vel, dt);
}

void Tracker::propagate(Estimate& e, double t) const {
  auto next = std::ranges::upper_bound(commands_, time_, {}, &Command::t);
  control::BodyVelocity vel = next == commands_.begin() ? control::BodyVelocity{} : std::prev(next)->vel;
  for (double from = time_; from < t;) {
    const double to = next == commands_.end() ? t : std::min(next->t, t);
    predict_piece(e, vel, to - from);
    from = to;
    if (next != commands_.end() && next->t <= to) vel = (next++)->vel;
  }
}

bool Tracker::update(Estimate& e, const control::Pose2& z) const {
  const Eigen::Vector3d nu(z.x - e.pose.x, z.y - e.pose.y, core::wrap_angle(z.yaw - e.pose.yaw));
  const Eigen::LLT<Eigen::Matrix3d> s(e.cov + obs_cov_);
  if (!(nu.dot(s.solve(nu)) <= params_.gate_chi2)) return false;
  const Eigen::Matrix3d k = s.solve(e.cov).transpose();  // P S^-1, as P and S are symmetric
  const Eigen::Vector3d dx = k * nu;
  e.pose = {e.pose.x + dx(0), e.pose.y + dx(1), core::wrap_angle(e.pose.yaw + dx(2))};
  // Joseph form: symmetric positive definite by construction, where (I - K) P relies on K being exact.
  const Eigen::Matrix3d a = Eigen::Matrix3d::Identity() - k;
  e.cov = a * e.cov * a.transpose() + k * obs_cov_ * k.transpose();
  return true;
}

bool Tracker::begin_frame(double t) {
  if (!std::isfinite(t) || t < time_) return false;
  if (status(t) == TrackStatus::Lost) {  // step 5: the next observation starts afresh
    track_.reset();
    candidate_.reset();
  }
  if (track_) propagate(*track_, t);
  if (candidate_) propagate(*candidate_, t);
  time_ = t;
  last_frame_accepted_ = false;
  // Step 6: the filter never goes back before time_, so only the command in force there matters.
  const auto in_force = std::ranges::upper_bound(commands_, time_, {}, &Command::t);
  if (in_force != commands_.begin()) commands_.erase(commands_.begin(), std::prev(in_force));
  return true;
}

bool Tracker::observe(double t, const control::Pose2& observed) {
  if (!begin_frame(t) || !finite(observed)) return false;
  const Estimate fresh{{observed.x, observed.y, core::wrap_angle(observed.yaw)}, obs_cov_};
  if (!track_) {
    track_ = fresh;
  } else if (!update(*track_, observed)) {
    if (candidate_ && update(*candidate_, observed)) {
      ++candidate_count_;
    } else {
      candidate_ = fresh;
      candidate_count_ = 1;
    }
    if (candidate_count_ < params_.reinit_after) return false;
    track_ = candidate_;
  }
  candidate_.reset();
  last_accepted_ = t;
  last_frame_accepted_ = true;
  return true;
}

void Tracker::miss(double t) { begin_frame(t); }

TrackStatus Tracker::status(double t) const {
  if (!track_ || !(t - last_accepted_ <= params_.lost_after)) return TrackStatus::Lost;
  return last_frame_accepted_ ? TrackStatus::Tracked : TrackStatus::Predicted;
}

std::optional<control::Pose2> Tracker::predict(double t) const {
  if (status(t) == TrackStatus::Lost || !(t >= time_)) return std::nullopt;
  Estimate e = *track_;
  propagate(e, t);
  return e.pose;
}

const Eigen::Matrix3d& Tracker::covariance() const {
  static const Eigen::Matrix3d unknown =
      Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()).asDiagonal();
  return track_ ? track_->cov : unknown;
}

void Tracker::reset() { *this = Tracker(params_, axle_length_); }

}  // namespace smbc::vision
