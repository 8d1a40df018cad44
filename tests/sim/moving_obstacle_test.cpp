#include "smbc/sim/moving_obstacle.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace smbc::sim {
namespace {

MovingObstacle line(MovingObstacle::Mode mode) {
  MovingObstacle m;
  m.shape = Circle{{0, 0}, 0.1};
  m.path = {{0, 0}, {1, 0}};
  m.speed = 0.5;
  m.mode = mode;
  return m;
}

MovingObstacle triangle_loop() {
  MovingObstacle m;
  m.shape = Box{{0, 0}, {0.2, 0.1}, 0.3};
  m.path = {{0, 0}, {3, 0}, {3, 4}};  // closing side (3, 4) -> (0, 0) is 5 m: perimeter 12 m
  m.speed = 1.0;
  m.mode = MovingObstacle::Mode::Loop;
  m.start_time = 2.0;
  return m;
}

void expect_vec(const Vec2& a, const Vec2& b, double tol = 1e-12) {
  EXPECT_NEAR(a.x(), b.x(), tol);
  EXPECT_NEAR(a.y(), b.y(), tol);
}

TEST(MovingObstacle, BackAndForthReverses) {
  const MovingObstacle m = line(MovingObstacle::Mode::BackAndForth);
  // 0.5 m/s over a 1 m path: at the far end at t = 2, back home at t = 4.
  expect_vec(position_at(m, 0.0), {0, 0});
  expect_vec(position_at(m, 1.0), {0.5, 0});
  expect_vec(velocity_at(m, 1.0), {0.5, 0});
  expect_vec(position_at(m, 2.0), {1, 0});
  expect_vec(position_at(m, 3.0), {0.5, 0});
  expect_vec(velocity_at(m, 3.0), {-0.5, 0});
  expect_vec(position_at(m, 4.0), {0, 0});
  expect_vec(position_at(m, 5.5), {0.75, 0});  // 2.75 m travelled = one round trip + 0.75
  expect_vec(velocity_at(m, 5.5), {0.5, 0});
}

TEST(MovingObstacle, LoopClosesThePath) {
  const MovingObstacle m = triangle_loop();
  expect_vec(position_at(m, 2.0), {0, 0});
  expect_vec(position_at(m, 3.5), {1.5, 0});  // 1.5 m along the first side
  expect_vec(position_at(m, 7.0), {3, 2});    // 5 m: 3 + 2 up the second side
  expect_vec(velocity_at(m, 7.0), {0, 1});
  // 9.5 m: 2.5 m down the closing side, from (3, 4) towards (0, 0), i.e. its midpoint.
  expect_vec(position_at(m, 11.5), {1.5, 2});
  expect_vec(velocity_at(m, 11.5), {-0.6, -0.8});
  expect_vec(position_at(m, 14.0), {0, 0}, 1e-9);  // one lap
  expect_vec(position_at(m, 15.5), {1.5, 0}, 1e-9);
}

TEST(MovingObstacle, WaitsBeforeStart) {
  const MovingObstacle m = triangle_loop();
  for (double t : {-5.0, 0.0, 1.0, 2.0}) {
    expect_vec(position_at(m, t), {0, 0});
    expect_vec(velocity_at(m, t), {0, 0});
  }
}

TEST(MovingObstacle, ContinuousWithConstantSpeed) {
  for (const MovingObstacle& m : {line(MovingObstacle::Mode::BackAndForth), line(MovingObstacle::Mode::Loop),
                                  triangle_loop()}) {
    const double dt = 1e-3;
    Vec2 prev = position_at(m, 0.0);
    Vec2 integrated = prev;
    for (double t = dt; t < 30.0; t += dt) {
      const Vec2 p = position_at(m, t);
      // Never faster than speed (a turn can only shorten the chord).
      ASSERT_LE((p - prev).norm(), m.speed * dt + 1e-9) << t;
      if (t > m.start_time + dt) {
        ASSERT_NEAR(velocity_at(m, t).norm(), m.speed, 1e-9) << t;
      }
      integrated += velocity_at(m, t - dt / 2) * dt;  // midpoint rule
      prev = p;
    }
    // Integrating the velocity reproduces the position (midpoint steps across the few corners
    // cost at most speed * dt each).
    EXPECT_LT((integrated - prev).norm(), 0.05);
  }
}

TEST(MovingObstacle, ShapeAtIsPlaced) {
  const MovingObstacle m = line(MovingObstacle::Mode::BackAndForth);
  const Shape s = shape_at(m, 1.0);
  const Circle& c = std::get<Circle>(s);
  expect_vec(c.center, {0.5, 0});
  EXPECT_EQ(c.radius, 0.1);
}

TEST(MovingObstacle, DegenerateCases) {
  MovingObstacle m = line(MovingObstacle::Mode::Loop);
  m.speed = 0.0;
  expect_vec(position_at(m, 10.0), {0, 0});
  m.speed = 1.0;
  m.path = {{1, 1}, {1, 1}, {2, 1}};  // a zero-length segment is skipped
  m.mode = MovingObstacle::Mode::BackAndForth;
  expect_vec(position_at(m, 0.5), {1.5, 1});
  expect_vec(velocity_at(m, 0.5), {1, 0});
  m.path.clear();
  EXPECT_THROW(position_at(m, 1.0), std::invalid_argument);
}

TEST(MovingObstacle, ValidateNamesField) {
  auto message = [](const MovingObstacle& m) {
    try {
      validate(m);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  MovingObstacle m = line(MovingObstacle::Mode::Loop);
  EXPECT_EQ(message(m), "no throw");
  m.speed = -1.0;
  EXPECT_EQ(message(m), "moving_obstacle.speed: must be a non-negative number, got -1");
  m.speed = 1.0;
  m.path.pop_back();
  EXPECT_EQ(message(m), "moving_obstacle.path: must have at least 2 waypoints, got 1");
  m = line(MovingObstacle::Mode::Loop);
  m.shape = Circle{{0, 0}, -0.1};
  EXPECT_EQ(message(m), "moving_obstacle.shape.circle.radius: must be positive, got -0.1");
}

}  // namespace
}  // namespace smbc::sim
