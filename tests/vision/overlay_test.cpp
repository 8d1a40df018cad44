// The overlay on the pipeline's output for rendered frames: the goal cross, the trails and their
// bound, no rays for a lost robot but its label, only the header when nothing is seen, the
// selected robot's highlight, the translucent obstacle fill, the arrows in the trace's directions.
#include "smbc/vision/overlay.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "smbc/control/perception.hpp"
#include "two_robot_table.hpp"

using namespace smbc;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

// Two robots 1 m apart, each with its own goal out of the other's sensor range (0.8 m), and a red
// box in front of the second.
struct Scene : test::TwoRobotTable {
  explicit Scene(bool box = true) : TwoRobotTable(1.0, {Vector2d(1.9, 1.0), Vector2d(0.2, 1.8)}, box) {}
  Vector2d pixel(const Vector2d& floor, double z) const { return *camera.project({floor.x(), floor.y(), z}); }
};

vision::Overlay overlay_of(const vision::Pipeline& p, const vision::OverlayParams& params = {}) {
  return {p.camera(), p.robots(), p.params().sensor, params};
}

cv::Mat drawn(vision::Overlay& overlay, const cv::Mat& frame, const vision::FrameOutput& out, int selected = -1) {
  cv::Mat img = frame.clone();
  overlay.draw(img, out, selected);
  return img;
}

cv::Vec3b at(const cv::Mat& img, const Vector2d& px) {
  return img.at<cv::Vec3b>(static_cast<int>(std::lround(px.y())), static_cast<int>(std::lround(px.x())));
}

int distance(const cv::Vec3b& a, const cv::Scalar& b) {
  int d = 0;
  for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(a[c] - static_cast<int>(b[c])));
  return d;
}

// The smallest colour distance to `colour` among the pixels within 2 px of px.
int nearest(const cv::Mat& img, const Vector2d& px, const cv::Scalar& colour) {
  int best = 255;
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) best = std::min(best, distance(at(img, px + Vector2d(dx, dy)), colour));
  return best;
}

// Pixels where a and b differ by more than `tolerance` in a channel, row >= from_row.
std::vector<cv::Point> differences(const cv::Mat& a, const cv::Mat& b, int from_row = 0, int tolerance = 0) {
  std::vector<cv::Point> out;
  for (int y = from_row; y < a.rows; ++y)
    for (int x = 0; x < a.cols; ++x) {
      const cv::Vec3b p = a.at<cv::Vec3b>(y, x), q = b.at<cv::Vec3b>(y, x);
      if (std::max({std::abs(p[0] - q[0]), std::abs(p[1] - q[1]), std::abs(p[2] - q[2])}) > tolerance)
        out.emplace_back(x, y);
    }
  return out;
}

}  // namespace

TEST(Overlay, DrawsInPlaceOnAFrameOfTheCalibrationsSizeAndRefusesAnyOther) {
  Scene s;
  vision::Pipeline p(s.camera, s.params(), s.config);
  const cv::Mat frame = s.frame(0.0, 0);
  const auto& out = p.process(frame, 0.0);
  auto overlay = overlay_of(p);
  cv::Mat img = frame.clone();
  const uchar* data = img.data;
  overlay.draw(img, out);
  EXPECT_EQ(img.data, data);
  EXPECT_EQ(img.size(), frame.size());
  EXPECT_EQ(img.type(), CV_8UC3);
  EXPECT_FALSE(differences(img, frame).empty());

  cv::Mat grey(frame.size(), CV_8UC1, cv::Scalar(0)), small(100, 100, CV_8UC3, cv::Scalar(0, 0, 0));
  EXPECT_THROW(overlay.draw(grey, out), std::invalid_argument);
  EXPECT_THROW(overlay.draw(small, out), std::invalid_argument);
  auto one = out;
  one.robots.pop_back();
  cv::Mat again = frame.clone();
  EXPECT_THROW(overlay.draw(again, one), std::invalid_argument);
  vision::OverlayParams bad;
  bad.trail_length = -1;
  EXPECT_THROW(overlay_of(p, bad), std::invalid_argument);
}

TEST(Overlay, EachGoalIsACrossInItsRobotsColourAndFollowsANewGoal) {
  Scene s;
  vision::Pipeline p(s.camera, s.params(), s.config);
  const cv::Mat frame = s.frame(0.0, 0);
  const auto& out = p.process(frame, 0.0);
  auto overlay = overlay_of(p);
  const cv::Mat img = drawn(overlay, frame, out);
  for (std::size_t i = 0; i < 2; ++i) {
    const Vector2d goal = s.pixel(s.config[i].goal, 0.0);
    EXPECT_GT(distance(at(frame, goal), vision::robot_colour(i)), 60) << i;  // the floor is grey
    EXPECT_LE(distance(at(img, goal), vision::robot_colour(i)), 10) << i;
  }
  const Vector2d moved(1.0, 1.5);
  overlay.set_goal(0, moved);
  const cv::Mat img2 = drawn(overlay, frame, out);
  EXPECT_LE(distance(at(img2, s.pixel(moved, 0.0)), vision::robot_colour(0)), 10);
  EXPECT_EQ(at(img2, s.pixel(s.config[0].goal, 0.0)), at(frame, s.pixel(s.config[0].goal, 0.0)));
  EXPECT_THROW(overlay.set_goal(2, moved), std::out_of_range);
}

TEST(Overlay, TheTrailHoldsTheLastEstimatesUpToItsLength) {
  Scene s;
  vision::Pipeline p(s.camera, s.params(), s.config);
  vision::OverlayParams params;
  params.trail_length = 4;
  auto overlay = overlay_of(p, params);
  const double dt = 1.0 / 30.0;
  std::vector<Vector2d> estimates;
  for (int k = 0; k < 6; ++k) {
    const cv::Mat frame = s.frame(k * dt, k);
    const auto& out = p.process(frame, k * dt);
    ASSERT_NE(out.robots[0].status, vision::TrackStatus::Lost);
    estimates.push_back(out.robots[0].pose.position());
    drawn(overlay, frame, out);
    const auto& trail = overlay.trail(0);
    ASSERT_EQ(trail.size(), std::min<std::size_t>(k + 1, 4)) << k;
    EXPECT_EQ(trail.back(), estimates.back());
    EXPECT_EQ(trail.front(), estimates[estimates.size() - trail.size()]);
    s.advance(dt);
  }
  // 6 frames at 0.2 m/s: 3.3 cm from the first to the last point, so consecutive points differ.
  EXPECT_GT((overlay.trail(0).back() - overlay.trail(0).front()).norm(), 0.015);
  overlay.clear();
  EXPECT_TRUE(overlay.trail(0).empty());
  EXPECT_FALSE(overlay.last_pose(0).has_value());
}

TEST(Overlay, ALostRobotDrawsNoRaysButARedLabelWhereItWasLastSeen) {
  Scene s;
  auto params = s.params();
  params.tracker.lost_after = 0.1;
  vision::Pipeline p(s.camera, params, {s.config[0]});
  vision::OverlayParams no_rays;
  no_rays.rays = false;
  auto with = overlay_of(p), without = overlay_of(p, no_rays);
  const double dt = 1.0 / 30.0;
  std::optional<control::Pose2> last;
  for (int k = 0;; ++k) {
    ASSERT_LT(k, 10) << "never lost";
    const cv::Mat frame = s.frame(k * dt, k);
    const auto& out = p.process(frame, k * dt);
    const cv::Mat a = drawn(with, frame, out), b = drawn(without, frame, out);
    if (out.robots[0].status == vision::TrackStatus::Lost) {
      EXPECT_TRUE(out.robots[0].scan.empty());
      EXPECT_TRUE(differences(a, b).empty());
      ASSERT_TRUE(last.has_value());
      ASSERT_TRUE(with.last_pose(0).has_value());
      EXPECT_EQ(with.last_pose(0)->x, last->x);
      // Red text centred on the last pose, where the frame shows grey floor.
      const Vector2d c = s.pixel(last->position(), s.config[0].tag.height);
      const auto reddish = [](const cv::Vec3b& v) { return v[2] > v[1] + 100 && v[2] > v[0] + 100; };
      int red = 0, red_before = 0;
      for (int dy = -12; dy <= 12; ++dy)
        for (int dx = -50; dx <= 50; ++dx) {
          const Vector2d q = c + Vector2d(dx, dy);
          red += reddish(at(a, q));
          red_before += reddish(at(frame, q));
        }
      EXPECT_GT(red, 30);
      EXPECT_EQ(red_before, 0);
      break;
    }
    last = out.robots[0].pose;
    if (k == 0) {
      EXPECT_FALSE(out.robots[0].scan.empty());
      EXPECT_FALSE(differences(a, b).empty()) << "a robot that is seen draws its rays";
    }
    s.robots[0].pose.x = 50.0;  // carried out of the image after the first frame
  }
}

TEST(Overlay, WhenNothingIsSeenOnlyTheHeaderIsDrawn) {
  Scene s(false);
  vision::Pipeline p(s.camera, s.params(), s.config);
  s.robots.clear();
  const cv::Mat frame = s.frame(0.0, 0);
  const auto& out = p.process(frame, 0.0);
  ASSERT_TRUE(out.detections.empty());
  ASSERT_TRUE(out.obstacles.empty());
  auto overlay = overlay_of(p);
  const cv::Mat img = drawn(overlay, frame, out, 0);
  const int h = overlay.header_height();
  ASSERT_GT(h, 5);
  ASSERT_LT(h, 60);
  EXPECT_TRUE(differences(img, frame, h).empty());
  // The band is darkened under its text.
  EXPECT_LT(cv::mean(img.rowRange(0, h))[0], 0.6 * cv::mean(frame.rowRange(0, h))[0]);
  EXPECT_FALSE(overlay.last_pose(0).has_value());
}

TEST(Overlay, TheSelectedRobotIsHighlightedAndNoOtherChanges) {
  Scene s;
  vision::Pipeline p(s.camera, s.params(), s.config);
  const cv::Mat frame = s.frame(0.0, 0);
  const auto& out = p.process(frame, 0.0);
  auto plain = overlay_of(p), highlighted = overlay_of(p);
  const cv::Mat a = drawn(plain, frame, out, -1), b = drawn(highlighted, frame, out, 0);
  // The selected robot is drawn last: where its anti-aliased lines cross another's, the blend
  // differs by a grey level or two.
  const auto diff = differences(a, b, plain.header_height(), 8);
  ASSERT_FALSE(diff.empty());
  // Every changed pixel sees a point (at the tag's height) nearer robot 0 than robot 1.
  int nearer_other = 0;
  for (const cv::Point& q : diff) {
    const auto floor = s.camera.backproject(Vector2d(q.x, q.y), s.config[0].tag.height);
    ASSERT_TRUE(floor.has_value());
    const Vector2d f = floor->head<2>();
    nearer_other += (f - s.robots[1].pose.position()).norm() < (f - s.robots[0].pose.position()).norm();
  }
  EXPECT_EQ(nearer_other, 0);
  // The white ring at 1.3 body radii, beside the robot (its heading is +x: ahead are the lines).
  const Vector2d ring = s.robots[0].pose.position() + Vector2d(0.0, -1.3 * s.config[0].config.body_radius);
  EXPECT_LE(nearest(b, s.pixel(ring, s.config[0].tag.height), cv::Scalar(255, 255, 255)), 20);
  EXPECT_GT(nearest(a, s.pixel(ring, s.config[0].tag.height), cv::Scalar(255, 255, 255)), 60);
}

TEST(Overlay, ObstaclesAreFilledTranslucent) {
  Scene s;
  vision::Pipeline p(s.camera, s.params(), s.config);
  const cv::Mat frame = s.frame(0.0, 0);
  const auto& out = p.process(frame, 0.0);
  ASSERT_EQ(out.obstacles.size(), 1u);
  Vector2d centre = Vector2d::Zero();  // of the top face's outline: inside it, the face being convex
  for (const Vector2d& v : out.obstacles[0].outline_px) centre += v;
  centre /= static_cast<double>(out.obstacles[0].outline_px.size());
  auto pixel_with = [&](double alpha) {
    vision::OverlayParams params;
    params.fill_alpha = alpha;
    params.rays = false;
    auto overlay = overlay_of(p, params);
    return at(drawn(overlay, frame, out), centre);
  };
  const cv::Vec3b none = pixel_with(0.0), full = pixel_with(1.0), some = pixel_with(0.35);
  EXPECT_EQ(none, at(frame, centre));
  EXPECT_NE(full, none);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(some[c], 0.65 * none[c] + 0.35 * full[c], 1.0) << c;
}

TEST(Overlay, TheForcesArrowsPointWhereTheTraceSays) {
  Scene s;
  vision::Pipeline p(s.camera, s.params(), s.config);
  const cv::Mat frame = s.frame(0.0, 0);
  auto out = p.process(frame, 0.0);
  auto& trace = out.robots[0].control.trace;
  ASSERT_FALSE(trace.goal_reached);
  trace.f_atr_dir = std::numbers::pi / 2.0;  // up the image (the camera looks straight down, image up = +y)
  trace.f_obs_dir = std::numbers::pi;        // left, away from the label on the right
  trace.f_obs = 1.0;
  trace.phi_ref = -std::numbers::pi / 2.0;
  auto overlay = overlay_of(p);
  const cv::Mat img = drawn(overlay, frame, out);
  const double length = overlay.params().arrow_length, z = s.config[0].tag.height;
  const Vector2d from = out.robots[0].command_pose.position();
  const Vector2d up = s.pixel(from + Vector2d(0.0, 0.6 * length), z);
  const Vector2d left = s.pixel(from + Vector2d(-0.6 * length, 0.0), z);
  EXPECT_LE(nearest(img, up, cv::Scalar(255, 255, 0)), 20);
  EXPECT_LE(nearest(img, left, cv::Scalar(255, 0, 255)), 20);
  EXPECT_GT(nearest(frame, up, cv::Scalar(255, 255, 0)), 60);
  EXPECT_GT(nearest(frame, left, cv::Scalar(255, 0, 255)), 60);
  // Turned half round, the arrow is gone from where it was.
  trace.f_atr_dir = -std::numbers::pi / 2.0;
  trace.phi_ref = std::numbers::pi / 2.0;
  auto fresh = overlay_of(p);
  EXPECT_GT(nearest(drawn(fresh, frame, out), up, cv::Scalar(255, 255, 0)), 60);
}

// What the arrows are drawn from: the controller's trace gives the directions of both forces.
TEST(Overlay, TheTraceGivesTheDirectionsOfTheForces) {
  Scene s;
  vision::Pipeline p(s.camera, s.params(), s.config);
  const auto& out = p.process(s.frame(0.0, 0), 0.0);
  const auto& r = out.robots[0];
  const auto& trace = r.control.trace;
  const Vector2d to_goal = s.config[0].goal - r.command_pose.position();
  EXPECT_NEAR(trace.f_atr_dir, std::atan2(to_goal.y(), to_goal.x()), 1e-12);
  // Robot 0, 0.5 m from the wall x = 0 and 0.6 m from y = 0, is pushed away from both (eq. 9);
  // with the default controller's filter (goal mask: hits beyond goal + body + margin are left out).
  const auto& c = p.params().controller;
  const auto force = control::obstacle_force(r.scan, r.command_pose.yaw, c.k_rep,
                                             control::obstacle_filter(c, s.config[0].config, to_goal.norm()));
  ASSERT_GT(force.force.norm(), 0.0);
  EXPECT_NEAR(trace.f_obs, force.force.norm(), 1e-12);
  EXPECT_NEAR(trace.f_obs_dir, std::atan2(force.force.y(), force.force.x()), 1e-12);
  EXPECT_GT(force.force.x(), 0.0);
  EXPECT_GT(force.force.y(), 0.0);
}
