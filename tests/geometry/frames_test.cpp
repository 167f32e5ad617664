#include "geometry/frames.h"

#include <gtest/gtest.h>

#include <random>

namespace vireo::geometry {
namespace {

TEST(Euler, RoundTripOverRandomAngles) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-kPi + 1e-6, kPi);
  std::uniform_real_distribution<double> pitch(-kPi / 2 + 1e-3, kPi / 2 - 1e-3);
  for (int i = 0; i < 10000; ++i) {
    const EulerZyx e{angle(rng), pitch(rng), angle(rng)};
    const EulerZyx back = euler_from_rotation(rotation_from_euler(e));
    EXPECT_NEAR(back.roll_rad, e.roll_rad, 1e-9);
    EXPECT_NEAR(back.pitch_rad, e.pitch_rad, 1e-9);
    EXPECT_NEAR(back.yaw_rad, e.yaw_rad, 1e-9);
  }
}

TEST(Euler, SignsFollowNedFrd) {
  // Positive pitch lifts the nose: the body x axis points up, i.e. negative world z (NED).
  const Mat3 nose_up = rotation_from_euler({0, rad(10), 0});
  EXPECT_LT((nose_up * Vec3::UnitX()).z(), 0);
  // Positive roll lowers the right wing: body y points down, positive world z.
  const Mat3 right_down = rotation_from_euler({rad(10), 0, 0});
  EXPECT_GT((right_down * Vec3::UnitY()).z(), 0);
  // Positive yaw turns from north towards east.
  const Mat3 east = rotation_from_euler({0, 0, rad(90)});
  EXPECT_NEAR((east * Vec3::UnitX()).y(), 1.0, 1e-12);
}

TEST(Euler, GimbalLockPutsEverythingInYaw) {
  const EulerZyx e = euler_from_rotation(rotation_from_euler({0.3, kPi / 2, 0.5}));
  EXPECT_NEAR(e.pitch_rad, kPi / 2, 1e-6);
  EXPECT_EQ(e.roll_rad, 0);
  const Mat3 again = rotation_from_euler(e);
  EXPECT_TRUE(again.isApprox(rotation_from_euler({0.3, kPi / 2, 0.5}), 1e-6));
}

TEST(Angles, WrapAndUnwrap) {
  EXPECT_NEAR(wrap_pi(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_pi(-kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_pi(-3 * kPi / 2), kPi / 2, 1e-12);
  EXPECT_NEAR(unwrap_near(-kPi + 0.1, kPi - 0.1), kPi + 0.1, 1e-12);
  EXPECT_NEAR(unwrap_near(0.2, 4 * kPi), 4 * kPi + 0.2, 1e-12);
}

}  // namespace
}  // namespace vireo::geometry
