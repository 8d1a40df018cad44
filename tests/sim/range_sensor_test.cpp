#include "smbc/sim/range_sensor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

namespace smbc::sim {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(RangeSensor, ExactReadingsRelativeToHeading) {
  const World w;  // 5 x 5 m walled arena
  RangeSensorParams p;
  p.bearings = {0.0, kPi / 2, -kPi / 2, kPi};
  p.max_range = 3.0;
  std::mt19937_64 rng(1);
  // At (1, 2.5) facing +y: ahead the wall at y = 5 (2.5 m), to the left (-x) 1 m, to the
  // right (+x) 4 m (beyond range), behind 2.5 m.
  const auto r = sense(w, 0.0, control::Pose2{1.0, 2.5, kPi / 2}, p, {}, rng);
  ASSERT_EQ(r.size(), 4u);
  EXPECT_TRUE(r[0].hit);
  EXPECT_NEAR(r[0].range, 2.5, 1e-12);
  EXPECT_TRUE(r[1].hit);
  EXPECT_NEAR(r[1].range, 1.0, 1e-12);
  EXPECT_FALSE(r[2].hit);
  EXPECT_TRUE(r[3].hit);
  EXPECT_NEAR(r[3].range, 2.5, 1e-12);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(r[i].bearing, p.bearings[i]);
}

TEST(RangeSensor, SeesOtherRobots) {
  const World w;
  RangeSensorParams p;
  p.bearings = {0.0};
  p.max_range = 2.0;
  std::mt19937_64 rng(1);
  const Circle other{{2.0, 1.0}, 0.1};
  const auto r = sense(w, 0.0, control::Pose2{1.0, 1.0, 0.0}, p, std::span<const Circle>(&other, 1), rng);
  ASSERT_TRUE(r[0].hit);
  EXPECT_NEAR(r[0].range, 0.9, 1e-12);
}

TEST(RangeSensor, NoiseStatistics) {
  const World w;
  RangeSensorParams p;
  p.rays = 8;
  p.max_range = 3.0;
  p.noise_std = 0.02;
  std::mt19937_64 rng(42);
  const control::Pose2 pose{2.5, 2.5, 0.3};
  // Noise-free ranges: the walls are between 2.5 and 2.5 * sqrt(2) / cos(...) away; all rays
  // here are closer than 2.9 m, so the clamp at 3 m (>= 5 sigma away) does not bias the mean.
  p.noise_std = 0.0;
  const auto exact = sense(w, 0.0, pose, p, {}, rng);
  for (const auto& e : exact) ASSERT_TRUE(e.hit && e.range < 2.9);
  p.noise_std = 0.02;
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  for (int k = 0; k < 5000; ++k) {
    const auto r = sense(w, 0.0, pose, p, {}, rng);
    for (std::size_t i = 0; i < r.size(); ++i) {
      ASSERT_TRUE(r[i].hit);
      const double e = r[i].range - exact[i].range;
      sum += e;
      sum2 += e * e;
      ++n;
    }
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  // 40000 samples: the mean's standard error is 0.02 / 200 = 1e-4; the sd's about 0.02 / 283.
  EXPECT_NEAR(mean, 0.0, 4e-4);
  EXPECT_NEAR(sd, 0.02, 0.02 * 0.02);
}

TEST(RangeSensor, NoisyRangesAreClamped) {
  const World w;
  RangeSensorParams p;
  p.rays = 16;
  p.max_range = 0.8;
  p.noise_std = 1.0;
  std::mt19937_64 rng(3);
  bool saw_zero = false, saw_max = false;
  for (int k = 0; k < 500; ++k)
    for (const auto& r : sense(w, 0.0, control::Pose2{0.4, 0.4, 0.0}, p, {}, rng)) {
      if (!r.hit) continue;
      ASSERT_GE(r.range, 0.0);
      ASSERT_LE(r.range, 0.8);
      saw_zero |= r.range == 0.0;
      saw_max |= r.range == 0.8;
    }
  EXPECT_TRUE(saw_zero);
  EXPECT_TRUE(saw_max);
}

TEST(RangeSensor, DropoutRate) {
  const World w;
  RangeSensorParams p;
  p.rays = 10;
  p.max_range = 5.0;  // every ray reaches a wall
  p.dropout = 0.3;
  std::mt19937_64 rng(7);
  int dropped = 0, total = 0;
  for (int k = 0; k < 2000; ++k)
    for (const auto& r : sense(w, 0.0, control::Pose2{2.0, 2.0, 0.0}, p, {}, rng)) {
      dropped += !r.hit;
      ++total;
    }
  // Binomial(20000, 0.3): standard deviation sqrt(0.3 * 0.7 / 20000) = 0.0032 in the rate.
  EXPECT_NEAR(static_cast<double>(dropped) / total, 0.3, 0.015);
}

TEST(RangeSensor, SameSeedSameReadings) {
  const World w;
  RangeSensorParams p;
  p.noise_std = 0.05;
  p.dropout = 0.2;
  p.max_range = 5.0;
  std::mt19937_64 a(99), b(99);
  for (int k = 0; k < 10; ++k) {
    const auto ra = sense(w, 0.0, control::Pose2{1.0, 2.0, 0.4}, p, {}, a);
    const auto rb = sense(w, 0.0, control::Pose2{1.0, 2.0, 0.4}, p, {}, b);
    ASSERT_EQ(ra.size(), rb.size());
    for (std::size_t i = 0; i < ra.size(); ++i) {
      EXPECT_EQ(ra[i].hit, rb[i].hit);
      EXPECT_EQ(ra[i].range, rb[i].range);
    }
  }
}

TEST(RangeSensor, ValidateNamesField) {
  auto message = [](const RangeSensorParams& p) {
    try {
      validate(p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  RangeSensorParams p;
  EXPECT_EQ(message(p), "no throw");
  p.max_range = 0.0;
  EXPECT_EQ(message(p), "sensor.max_range: must be positive, got 0");
  p = {};
  p.rays = 0;
  EXPECT_EQ(message(p), "sensor.rays: must be at least 1, got 0");
  p = {};
  p.dropout = 1.5;
  EXPECT_EQ(message(p), "sensor.dropout: must be in [0, 1], got 1.5");
  p = {};
  p.noise_std = -0.1;
  EXPECT_EQ(message(p), "sensor.noise_std: must not be negative, got -0.1");
  p = {};
  p.fov = 0.0;
  EXPECT_EQ(message(p), "sensor.fov: must be a positive number, got 0");
  std::mt19937_64 rng(1);
  EXPECT_THROW(sense(World{}, 0.0, control::Pose2{}, p, {}, rng), std::invalid_argument);
}

}  // namespace
}  // namespace smbc::sim
