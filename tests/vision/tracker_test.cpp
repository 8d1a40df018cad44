#include "smbc/vision/tracker.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "smbc/control/plant.hpp"
#include "smbc/core/angle.hpp"
#include "smbc/core/input_error.hpp"

using namespace smbc::vision;
using smbc::control::BodyVelocity;
using smbc::control::integrate_pose;
using smbc::control::Pose2;
using smbc::control::WheelSpeeds;
namespace core = smbc::core;

namespace {

constexpr double kAxle = 0.2;        // m
constexpr double kFrame = 1.0 / 30;  // s
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

// The parameters the expected values below are worked out for: observations of 2 mm and 0.01 rad.
TrackerParams params_2mm() {
  TrackerParams p;
  p.sigma_xy = 0.002;
  p.sigma_yaw = 0.01;
  return p;
}

Pose2 drive(const Pose2& q, const WheelSpeeds& w, double dt) {
  return integrate_pose(q, smbc::control::body_velocity(w, kAxle), dt);
}

void expect_pose_near(const Pose2& actual, const Pose2& expected, double tol, double tol_yaw) {
  EXPECT_NEAR(actual.x, expected.x, tol);
  EXPECT_NEAR(actual.y, expected.y, tol);
  EXPECT_NEAR(core::wrap_angle(actual.yaw - expected.yaw), 0.0, tol_yaw);
}

// A tracker that observed a robot standing at q once per frame for 1 s (t = 0 ... 29/30).
Tracker settled_at(const Pose2& q, const TrackerParams& params = params_2mm()) {
  Tracker tracker(params, kAxle);
  for (int k = 0; k < 30; ++k) EXPECT_TRUE(tracker.observe(k * kFrame, q));
  return tracker;
}

struct DriveErrors {
  double rms = 0.0;             // m, position after each update against the truth
  double max = 0.0;             // m
  double rms_yaw = 0.0;         // rad
  double rms_prediction = 0.0;  // m, predict() to the next frame's time against the truth there
  int rejected = 0;
};

// Straight at 0.2 m/s for 10 s, commands and noisy observations at every frame, frame intervals
// jittered by +-20 % (the tracker uses the timestamps).
DriveErrors drive_straight(const TrackerParams& params) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise_xy(0.0, params.sigma_xy), noise_yaw(0.0, params.sigma_yaw);
  std::uniform_real_distribution<double> jitter(0.8, 1.2);
  const WheelSpeeds wheels{0.2, 0.2};
  Tracker tracker(params, kAxle);
  Pose2 truth{0.5, 0.5, 0.3};
  double t = 0.0, sum2 = 0.0, sum2_yaw = 0.0, sum2_prediction = 0.0;
  DriveErrors e;
  const int frames = 300;
  for (int k = 0; k < frames; ++k) {
    if (!tracker.observe(t, {truth.x + noise_xy(rng), truth.y + noise_xy(rng), truth.yaw + noise_yaw(rng)}))
      ++e.rejected;
    const Pose2 estimate = *tracker.predict(t);
    const double err = std::hypot(estimate.x - truth.x, estimate.y - truth.y);
    const double err_yaw = core::wrap_angle(estimate.yaw - truth.yaw);
    sum2 += err * err;
    sum2_yaw += err_yaw * err_yaw;
    e.max = std::max(e.max, err);
    tracker.command(t, wheels);
    const double dt = kFrame * jitter(rng);
    truth = drive(truth, wheels, dt);
    t += dt;
    const Pose2 ahead = *tracker.predict(t);
    sum2_prediction += std::pow(std::hypot(ahead.x - truth.x, ahead.y - truth.y), 2);
  }
  e.rms = std::sqrt(sum2 / frames);
  e.rms_yaw = std::sqrt(sum2_yaw / frames);
  e.rms_prediction = std::sqrt(sum2_prediction / frames);
  return e;
}

}  // namespace

TEST(Tracker, StatusNamesReadBack) {
  EXPECT_EQ(to_string(TrackStatus::Tracked), "tracked");
  EXPECT_EQ(to_string(TrackStatus::Predicted), "predicted");
  EXPECT_EQ(to_string(TrackStatus::Lost), "lost");
  for (TrackStatus s : {TrackStatus::Tracked, TrackStatus::Predicted, TrackStatus::Lost})
    EXPECT_EQ(kTrackStatusNames.parse(to_string(s)), s);
}

TEST(Tracker, TracksAStraightDriveWithinMillimetres) {
  // Observation noise 2 mm; the default process noise lets each update trust the observation most
  // (per frame the prediction's variance grows by 0.05^2 / 30 = 8.3e-5 m^2, R is 4e-6 m^2).
  const DriveErrors e = drive_straight({});
  EXPECT_EQ(e.rejected, 0);
  EXPECT_LT(e.rms, 0.0025);
  EXPECT_LT(e.max, 0.008);
  EXPECT_LT(e.rms_yaw, 0.012);
  // Dead reckoning one frame ahead through the command: the estimate's error, not 0.2/30 = 6.7 mm of lag.
  EXPECT_LT(e.rms_prediction, 0.0025);
}

TEST(Tracker, TrustedCommandsAverageTheObservationNoise) {
  // With little process noise the commands carry the estimate between frames, and the updates
  // average the observations: well below their 2 mm. A tracker that ignored the commands would lag
  // 6.7 mm per frame behind and reject the observations.
  TrackerParams params;
  params.process_v = 0.002;
  params.process_omega = 0.01;
  const DriveErrors e = drive_straight(params);
  // The innovations now fill their covariance, so the 0.1 % gate drops about 0.3 of 300 frames.
  EXPECT_LE(e.rejected, 3);
  EXPECT_LT(e.rms, 0.001);
  EXPECT_LT(e.rms_yaw, 0.004);
}

TEST(Tracker, PredictFollowsTheCommandsExactly) {
  const Pose2 q0{1.0, 2.0, 0.3};
  Tracker tracker(params_2mm(), kAxle);
  ASSERT_TRUE(tracker.observe(0.0, q0));
  // v = (0.25 + 0.15)/2 = 0.2 m/s, omega = (0.25 - 0.15)/0.2 = 0.5 rad/s; then omega = -1 rad/s.
  tracker.command(0.0, {0.25, 0.15});
  tracker.command(0.04, {0.1, 0.3});
  const Eigen::Matrix3d cov = tracker.covariance();
  const auto predicted = tracker.predict(0.1);
  ASSERT_TRUE(predicted);
  expect_pose_near(*predicted, drive(drive(q0, {0.25, 0.15}, 0.04), {0.1, 0.3}, 0.06), 1e-12, 1e-12);
  // The filter did not move.
  EXPECT_EQ(tracker.time(), 0.0);
  EXPECT_EQ(tracker.covariance(), cov);
  expect_pose_near(*tracker.predict(0.0), q0, 0.0, 0.0);
}

TEST(Tracker, WheelsAreZeroBeforeTheFirstCommand) {
  const Pose2 q0{1.0, 2.0, 0.3};
  Tracker tracker(params_2mm(), kAxle);
  ASSERT_TRUE(tracker.observe(0.0, q0));
  tracker.command(0.05, {0.25, 0.15});
  // Standing still on [0, 0.05), the turn on [0.05, 0.1].
  expect_pose_near(*tracker.predict(0.1), drive(q0, {0.25, 0.15}, 0.05), 1e-12, 1e-12);
}

TEST(Tracker, AnEarlierCommandReplacesTheLaterOnes) {
  const Pose2 q0{0.0, 0.0, 0.0};
  Tracker tracker(params_2mm(), kAxle);
  ASSERT_TRUE(tracker.observe(0.0, q0));
  tracker.command(0.0, {0.2, 0.2});
  tracker.command(0.05, {0.3, 0.1});
  tracker.command(0.02, {0.1, 0.3});  // the robot applies the last it was sent: 0.05's command is gone
  expect_pose_near(*tracker.predict(0.1), drive(drive(q0, {0.2, 0.2}, 0.02), {0.1, 0.3}, 0.08), 1e-12, 1e-12);
}

TEST(Tracker, KeepsTheCommandInForceThroughManyFrames) {
  // One command at t = 0 and a superseded one before it; misses until 0.4 s prune the older.
  const Pose2 q0{1.0, 1.0, 0.5};
  Tracker tracker(params_2mm(), kAxle);
  tracker.command(-1.0, {-0.3, 0.3});
  ASSERT_TRUE(tracker.observe(0.0, q0));
  tracker.command(0.0, {0.25, 0.15});
  for (int k = 1; k <= 12; ++k) tracker.miss(k * kFrame);
  ASSERT_EQ(tracker.status(0.45), TrackStatus::Predicted);
  // The frames split the arc into pieces; the arc is exact, so the pieces compose to one.
  expect_pose_near(*tracker.predict(0.45), drive(q0, {0.25, 0.15}, 0.45), 1e-12, 1e-12);
}

TEST(Tracker, VarianceGrowsWithTimeNotWithTheNumberOfFrames) {
  // Straight along +x at 0.2 m/s for 0.4 s from P = R:
  //   P_xx   = 0.002^2 + 0.05^2 * 0.4 = 4e-6 + 1e-3 = 0.001004 m^2
  //   P_yawyaw = 0.01^2 + 0.3^2 * 0.4 = 1e-4 + 0.036 = 0.0361 rad^2
  // whether 12 frames or 3 irregular ones split the 0.4 s.
  const std::vector<std::vector<double>> schedules{{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12},
                                                   {0.4, 6.0, 12.0}};  // in frames of 1/30 s
  const TrackerParams params = params_2mm();
  for (const auto& frames : schedules) {
    Tracker tracker(params, kAxle);
    ASSERT_TRUE(tracker.observe(0.0, {0.0, 0.0, 0.0}));
    tracker.command(0.0, {0.2, 0.2});
    for (double f : frames) tracker.miss(f * kFrame);
    const Eigen::Matrix3d& p = tracker.covariance();
    EXPECT_NEAR(p(0, 0), 0.001004, 1e-15);
    EXPECT_NEAR(p(2, 2), 0.0361, 1e-15);
    // A heading error moves a driving robot sideways (dy'/dyaw = dx): with the continuous-time
    // values, after v t = 0.08 m,
    //   P_y,yaw = 0.01^2 * 0.08 + 0.3^2 * 0.2 * 0.4^2 / 2 = 8e-6 + 1.44e-3 = 0.001448 m rad
    //   P_yy = 0.002^2 + 0.01^2 * 0.08^2 + 0.3^2 * 0.2^2 * 0.4^3 / 3 = 4e-6 + 6.4e-7 + 7.68e-5
    //        = 8.144e-5 m^2,
    // the second approached as the pieces shorten (the mean speed error of a piece lacks the
    // growth within it: 0.2 % short at 30 Hz, 5 % with pieces of 0.2 s).
    EXPECT_NEAR(p(1, 2), 0.001448, 1e-12);
    EXPECT_NEAR(p(1, 1), 8.144e-5, 0.1 * 8.144e-5) << "frames " << frames.size();
  }
}

TEST(Tracker, TwoObservationsAtOneTimeAverage) {
  // No time passes between them, so the second update weighs two equal observations: the mean,
  // x = (1.000 + 1.002)/2 = 1.001, and the covariance (R^-1 + R^-1)^-1 = R/2 (xx: 4e-6/2 = 2e-6).
  Tracker tracker(params_2mm(), kAxle);
  ASSERT_TRUE(tracker.observe(0.0, {1.000, 2.0, 0.10}));
  ASSERT_TRUE(tracker.observe(0.0, {1.002, 2.0, 0.12}));
  expect_pose_near(*tracker.predict(0.0), {1.001, 2.0, 0.11}, 1e-15, 1e-15);
  const Eigen::Matrix3d half_r = Eigen::Vector3d(2e-6, 2e-6, 5e-5).asDiagonal();
  EXPECT_LT((tracker.covariance() - half_r).cwiseAbs().maxCoeff(), 1e-20);
}

TEST(Tracker, GateRejectsAnOutlierAndKeepsTracking) {
  const Pose2 q{1.0, 1.0, 0.0};
  Tracker tracker = settled_at(q);
  // 0.5 m off: S_xx is about P + Q + R = 4e-6 + 8.3e-5 + 4e-6 = 9.1e-5 m^2, so d^2 = 0.25 / 9.1e-5
  // = 2700, far beyond 16.27.
  const double t = 30 * kFrame;
  EXPECT_FALSE(tracker.observe(t, {1.5, 1.0, 0.0}));
  EXPECT_EQ(tracker.status(t), TrackStatus::Predicted);
  expect_pose_near(*tracker.predict(t), q, 1e-9, 1e-9);
  EXPECT_TRUE(tracker.observe(t + kFrame, q));
  EXPECT_EQ(tracker.status(t + kFrame), TrackStatus::Tracked);
}

TEST(Tracker, GateGatesOnTheMahalanobisDistanceOfTheInnovation) {
  // A second observation at the filter's own time sees S = P + R exactly; an x offset delta has
  // d^2 = delta^2 (S^-1)_xx, on the gate at delta = sqrt(16.27 / (S^-1)_xx).
  const TrackerParams params = params_2mm();
  const Pose2 q{1.0, 1.0, 0.0};
  const Tracker settled = settled_at(q, params);
  const Eigen::Matrix3d r = Eigen::Vector3d(4e-6, 4e-6, 1e-4).asDiagonal();
  const Eigen::Matrix3d s_inv = (settled.covariance() + r).inverse();
  const double delta = std::sqrt(params.gate_chi2 / s_inv(0, 0));
  Tracker inside = settled, outside = settled;
  EXPECT_TRUE(inside.observe(settled.time(), {q.x + 0.99 * delta, q.y, q.yaw}));
  EXPECT_FALSE(outside.observe(settled.time(), {q.x + 1.01 * delta, q.y, q.yaw}));
}

TEST(Tracker, GateConsistentOutliersReinitialiseTheTrack) {
  // The robot picked up at (1, 1) and put down at (2, 1.5) facing 1 rad: reinit_after = 3.
  Tracker tracker = settled_at({1.0, 1.0, 0.0});
  const Pose2 moved{2.0, 1.5, 1.0};
  double t = 30 * kFrame;
  EXPECT_FALSE(tracker.observe(t, moved));
  EXPECT_FALSE(tracker.observe(t += kFrame, moved));
  tracker.miss(t += kFrame);  // a frame without the tag breaks no chain: it is not an observation
  EXPECT_TRUE(tracker.observe(t += kFrame, moved));
  EXPECT_EQ(tracker.status(t), TrackStatus::Tracked);
  expect_pose_near(*tracker.predict(t), moved, 1e-9, 1e-9);
  // Restarted from the observations: about R, not the wide variance of a long prediction.
  EXPECT_LT(tracker.covariance()(0, 0), 4e-6);
}

TEST(Tracker, GateScatteredOutliersNeverMoveTheTrack) {
  const Pose2 q{1.0, 1.0, 0.0};
  Tracker tracker = settled_at(q);
  const std::vector<Pose2> elsewhere{{2.0, 1.0, 0.0}, {1.0, 2.0, 0.0}, {0.0, 1.0, 0.0}};
  double t = 30 * kFrame;
  for (int k = 0; k < 9; ++k) EXPECT_FALSE(tracker.observe(t += kFrame, elsewhere[k % 3]));
  // Good observations between keep it (the lost clock restarts with each) ...
  EXPECT_TRUE(tracker.observe(t += kFrame, q));
  expect_pose_near(*tracker.predict(t), q, 1e-9, 1e-9);
  // ... and an accepted one breaks a chain of consistent outliers: two, one good, two more stay out.
  EXPECT_FALSE(tracker.observe(t += kFrame, elsewhere[0]));
  EXPECT_FALSE(tracker.observe(t += kFrame, elsewhere[0]));
  EXPECT_TRUE(tracker.observe(t += kFrame, q));
  EXPECT_FALSE(tracker.observe(t += kFrame, elsewhere[0]));
  EXPECT_FALSE(tracker.observe(t += kFrame, elsewhere[0]));
  expect_pose_near(*tracker.predict(t), q, 1e-9, 1e-9);
}

TEST(Tracker, LostAfterLostAfterSecondsOfMisses) {
  Tracker tracker(params_2mm(), kAxle);
  EXPECT_EQ(tracker.status(0.0), TrackStatus::Lost);  // never observed
  EXPECT_FALSE(tracker.predict(0.0));
  tracker.miss(0.0);
  EXPECT_EQ(tracker.status(0.0), TrackStatus::Lost);
  ASSERT_TRUE(tracker.observe(0.0, {1.0, 1.0, 0.0}));
  EXPECT_EQ(tracker.status(0.0), TrackStatus::Tracked);
  // 15 frames of 1/30 s = 0.5 s: not more than lost_after yet; the 16th (0.533 s) is.
  for (int k = 1; k <= 15; ++k) {
    tracker.miss(k * kFrame);
    EXPECT_EQ(tracker.status(k * kFrame), TrackStatus::Predicted) << k;
    EXPECT_TRUE(tracker.predict(k * kFrame)) << k;
  }
  EXPECT_EQ(tracker.status(0.51), TrackStatus::Lost);  // lost by the clock, before any frame says so
  EXPECT_FALSE(tracker.predict(0.51));
  tracker.miss(16 * kFrame);
  EXPECT_EQ(tracker.status(16 * kFrame), TrackStatus::Lost);
  EXPECT_FALSE(tracker.predict(16 * kFrame));
  EXPECT_EQ(tracker.covariance()(0, 0), kInf);
  // Found again anywhere: a lost robot's next observation initialises, it is not gated.
  const Pose2 found{3.0, -2.0, 2.0};
  EXPECT_TRUE(tracker.observe(0.6, found));
  EXPECT_EQ(tracker.status(0.6), TrackStatus::Tracked);
  expect_pose_near(*tracker.predict(0.6), found, 0.0, 0.0);
}

TEST(Tracker, WrapsTheYawInnovationAcrossPi) {
  // 3.13 then -3.13: the innovation is wrap(-3.13 - 3.13) = -6.26 + 2 pi = +0.0232 rad, so the
  // estimate moves a little counter-clockwise through pi. Unwrapped, -6.26 rad against
  // S_yaw = 1e-4 + 0.3^2/30 + 1e-4 = 0.0032 would be d^2 = 12000 and rejected.
  Tracker tracker(params_2mm(), kAxle);
  ASSERT_TRUE(tracker.observe(0.0, {0.0, 0.0, 3.13}));
  ASSERT_TRUE(tracker.observe(kFrame, {0.0, 0.0, -3.13}));
  const double yaw = tracker.predict(kFrame)->yaw;
  const double innovation = -6.26 + 2.0 * std::numbers::pi;
  EXPECT_GT(core::wrap_angle(yaw - 3.13), 0.5 * innovation);  // most of the way: R is small
  EXPECT_LE(core::wrap_angle(yaw - 3.13), innovation);
  EXPECT_GT(yaw, -std::numbers::pi);
  EXPECT_LE(yaw, std::numbers::pi);
}

TEST(Tracker, CovarianceStaysSymmetricPositiveDefinite) {
  // A random drive: commands change every frame, frames come at irregular times, 10 % are missed
  // and 5 % carry an outlier 0.5 m off.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> wheel(-0.3, 0.3), jitter(0.5, 1.5), unit(0.0, 1.0),
      angle(-std::numbers::pi, std::numbers::pi);
  std::normal_distribution<double> noise_xy(0.0, 0.002), noise_yaw(0.0, 0.01);
  Tracker tracker(params_2mm(), kAxle);
  Pose2 truth{0.0, 0.0, 0.0};
  double t = 0.0;
  int outliers = 0;
  for (int k = 0; k < 3000; ++k) {
    const double roll = unit(rng);
    if (roll < 0.1) {
      tracker.miss(t);
    } else if (roll < 0.15 && k > 0) {
      const double a = angle(rng);
      EXPECT_FALSE(tracker.observe(t, {truth.x + 0.5 * std::cos(a), truth.y + 0.5 * std::sin(a), truth.yaw}))
          << "frame " << k;
      ++outliers;
    } else {
      EXPECT_TRUE(tracker.observe(t, {truth.x + noise_xy(rng), truth.y + noise_xy(rng), truth.yaw + noise_yaw(rng)}))
          << "frame " << k;
    }
    ASSERT_NE(tracker.status(t), TrackStatus::Lost) << "frame " << k;
    const Eigen::Matrix3d& p = tracker.covariance();
    ASSERT_LE((p - p.transpose()).cwiseAbs().maxCoeff(), 1e-15 * p.cwiseAbs().maxCoeff()) << "frame " << k;
    ASSERT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(p).eigenvalues().minCoeff(), 0.0) << "frame " << k;
    const Pose2 estimate = *tracker.predict(t);
    ASSERT_LT(std::hypot(estimate.x - truth.x, estimate.y - truth.y), 0.02) << "frame " << k;
    const WheelSpeeds w{wheel(rng), wheel(rng)};
    tracker.command(t, w);
    const double dt = kFrame * jitter(rng);
    truth = drive(truth, w, dt);
    t += dt;
  }
  EXPECT_GT(outliers, 100);
}

TEST(Tracker, IgnoresFramesBackInTime) {
  const Pose2 q{1.0, 1.0, 0.0};
  Tracker tracker(params_2mm(), kAxle);
  ASSERT_TRUE(tracker.observe(1.0, q));
  EXPECT_FALSE(tracker.observe(0.9, {1.001, 1.0, 0.0}));
  tracker.miss(0.9);  // counted, it would turn the status to Predicted
  EXPECT_EQ(tracker.time(), 1.0);
  EXPECT_EQ(tracker.status(1.0), TrackStatus::Tracked);
  expect_pose_near(*tracker.predict(1.0), q, 0.0, 0.0);
  EXPECT_FALSE(tracker.predict(0.9));  // the commands before the filter's time are gone
}

TEST(Tracker, NonFiniteObservationsAreFramesWithoutOne) {
  const Pose2 q{1.0, 1.0, 0.0};
  Tracker tracker(params_2mm(), kAxle);
  EXPECT_FALSE(tracker.observe(0.0, {kNaN, 1.0, 0.0}));  // does not initialise either
  EXPECT_EQ(tracker.status(0.0), TrackStatus::Lost);
  ASSERT_TRUE(tracker.observe(0.0, q));
  EXPECT_FALSE(tracker.observe(kFrame, {1.0, kInf, 0.0}));
  EXPECT_EQ(tracker.status(kFrame), TrackStatus::Predicted);
  EXPECT_FALSE(tracker.observe(2 * kFrame, {1.0, 1.0, kNaN}));
  EXPECT_FALSE(tracker.observe(kNaN, q));
  EXPECT_FALSE(tracker.observe(kInf, q));
  tracker.miss(kNaN);
  EXPECT_EQ(tracker.time(), 2 * kFrame);
  EXPECT_TRUE(tracker.covariance().allFinite());
  EXPECT_TRUE(tracker.observe(3 * kFrame, q));
  expect_pose_near(*tracker.predict(3 * kFrame), q, 1e-12, 1e-12);
}

TEST(Tracker, ResetForgetsTrackCommandsAndTime) {
  Tracker tracker(params_2mm(), kAxle);
  ASSERT_TRUE(tracker.observe(5.0, {1.0, 1.0, 0.0}));
  tracker.command(5.0, {0.2, 0.2});
  tracker.reset();
  EXPECT_EQ(tracker.status(5.0), TrackStatus::Lost);
  EXPECT_EQ(tracker.time(), -kInf);
  // An earlier time is a fresh start now, and no command moves the robot.
  const Pose2 q{0.0, 0.0, 1.0};
  ASSERT_TRUE(tracker.observe(0.0, q));
  expect_pose_near(*tracker.predict(0.3), q, 0.0, 0.0);
}

TEST(Tracker, ValidateNamesTheKey) {
  struct Case {
    const char* key;
    void (*spoil)(TrackerParams&);
  };
  const std::vector<Case> cases{
      {"tracker.sigma_xy", [](TrackerParams& p) { p.sigma_xy = 0.0; }},
      {"tracker.sigma_yaw", [](TrackerParams& p) { p.sigma_yaw = kNaN; }},
      {"tracker.process_v", [](TrackerParams& p) { p.process_v = -0.01; }},
      {"tracker.process_omega", [](TrackerParams& p) { p.process_omega = kInf; }},
      {"tracker.gate_chi2", [](TrackerParams& p) { p.gate_chi2 = 0.0; }},
      {"tracker.reinit_after", [](TrackerParams& p) { p.reinit_after = 0; }},
      {"tracker.lost_after", [](TrackerParams& p) { p.lost_after = -1.0; }},
  };
  EXPECT_NO_THROW(validate(TrackerParams{}));
  for (const Case& c : cases) {
    TrackerParams p;
    c.spoil(p);
    try {
      validate(p);
      ADD_FAILURE() << c.key << " accepted";
    } catch (const core::InputError& e) {
      EXPECT_EQ(e.key(), c.key);
      EXPECT_NE(std::string(e.what()).find("must be"), std::string::npos) << e.what();
    }
    EXPECT_THROW(Tracker(p, kAxle), core::InputError) << c.key;
  }
  try {
    Tracker(TrackerParams{}, 0.0);
    ADD_FAILURE() << "axle length 0 accepted";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.key(), "robot.axle_length");
  }
  Tracker tracker(params_2mm(), kAxle);
  EXPECT_THROW(tracker.command(0.0, {kNaN, 0.0}), core::InputError);
  EXPECT_THROW(tracker.command(kInf, {0.0, 0.0}), core::InputError);
}
