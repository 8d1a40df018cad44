#include "smbc/core/ray_layout.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "smbc/core/input_error.hpp"

namespace smbc::core {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(RayLayout, RingBearings) {
  RayLayout p;
  p.rays = 4;
  const auto b = ray_bearings(p);
  ASSERT_EQ(b.size(), 4u);
  // 0, pi/2, pi, 3 pi/2 wrapped into (-pi, pi].
  EXPECT_NEAR(b[0], 0.0, 1e-12);
  EXPECT_NEAR(b[1], kPi / 2, 1e-12);
  EXPECT_NEAR(b[2], kPi, 1e-12);
  EXPECT_NEAR(b[3], -kPi / 2, 1e-12);
  EXPECT_EQ(ray_bearings(RayLayout{}).size(), 16u);
}

TEST(RayLayout, FanBearingsIncludeBothEnds) {
  RayLayout p;
  p.rays = 3;
  p.fov = kPi;
  auto b = ray_bearings(p);
  ASSERT_EQ(b.size(), 3u);
  EXPECT_NEAR(b[0], -kPi / 2, 1e-12);
  EXPECT_NEAR(b[1], 0.0, 1e-12);
  EXPECT_NEAR(b[2], kPi / 2, 1e-12);
  p.rays = 1;
  b = ray_bearings(p);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0], 0.0);
  p.bearings = {0.3, -0.2};
  EXPECT_EQ(ray_bearings(p), p.bearings);
}

TEST(RayLayout, ValidateNamesTheQuantity) {
  RayLayout p;
  p.rays = 0;
  try {
    validate(p);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "rays");
  }
  p.rays = 4;
  p.fov = -1.0;
  EXPECT_THROW(validate(p), InputError);
  p.bearings = {0.0};  // given bearings make rays and fov irrelevant
  EXPECT_NO_THROW(validate(p));
  p.bearings = {std::nan("")};
  EXPECT_THROW(validate(p), InputError);
}

}  // namespace
}  // namespace smbc::core
