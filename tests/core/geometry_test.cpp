#include "socnav/core/geometry.h"

#include <gtest/gtest.h>

namespace socnav {
namespace {

TEST(Geometry, WrapAngleIntoHalfOpenInterval) {
  EXPECT_NEAR(wrap_angle(3 * kPi / 2), -kPi / 2, 1e-12);
  EXPECT_NEAR(wrap_angle(-3 * kPi / 2), kPi / 2, 1e-12);
  EXPECT_NEAR(wrap_angle(kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(7 * kPi + 0.1), -kPi + 0.1, 1e-9);
}

TEST(Geometry, BodyFrameRoundTrip) {
  // a velocity straight along +y seen by an agent facing +y is pure forward motion
  const Vec2 body = world_to_body(Vec2(0, 2), kPi / 2);
  EXPECT_NEAR(body.x(), 2.0, 1e-12);
  EXPECT_NEAR(body.y(), 0.0, 1e-12);
  const Vec2 back = body_to_world(Vec2(1, 1), 0.3);
  EXPECT_NEAR(world_to_body(back, 0.3).x(), 1.0, 1e-12);
}

TEST(Geometry, DistanceToSegmentInsideAndBeyondEnds) {
  const Segment s{Vec2(0, 0), Vec2(4, 0)};
  EXPECT_DOUBLE_EQ(distance_to(s, Vec2(2, 3)), 3.0);
  EXPECT_DOUBLE_EQ(distance_to(s, Vec2(7, 4)), 5.0);  // 3-4-5 from the end point
  EXPECT_DOUBLE_EQ(distance_to(s, Vec2(-3, 0)), 3.0);
}

TEST(Geometry, SegmentsCrossOnlyThroughEachOther) {
  const Segment wall{Vec2(-9, 2), Vec2(9, 2)};
  EXPECT_TRUE(segments_cross(wall, {Vec2(4, 3), Vec2(-8, 0)}));    // from behind the wall into the corridor
  EXPECT_FALSE(segments_cross(wall, {Vec2(4, 1), Vec2(-8, 0)}));   // inside the corridor all along
  EXPECT_FALSE(segments_cross(wall, {Vec2(10, 3), Vec2(10, 0)}));  // past the wall's end
  EXPECT_FALSE(segments_cross(wall, {Vec2(0, 2), Vec2(0, 0)}));    // starting on the wall touches it only
  EXPECT_FALSE(segments_cross(wall, {Vec2(-3, 2), Vec2(3, 2)}));   // along it
}

}  // namespace
}  // namespace socnav
