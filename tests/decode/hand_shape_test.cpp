// Angle recovery from positions (paper sections 2 and 4): exact poses come back exactly, and the recovered
// angles do not depend on position, rotation, scale or side (docs/reference/hand-kinematics.md sections 8-9).
#include "decode/hand_shape.h"
#include "synthetic_hand.h"

#include <gtest/gtest.h>

using namespace gt::decode;
using namespace gt::decode::test;

namespace {

HandPoseDeg random_pose(uint64_t i) {
  HandPoseDeg p;
  for (int f = 0; f < 5; ++f) {
    auto u = [&](int d, double lo, double hi) { return lo + (hi - lo) * hash_uniform(7, i, 10 * f + d); };
    p[f] = {u(0, -20, 85), u(1, 0, 100), u(2, -10, 80), u(3, -20, 20)};
  }
  return p;
}

void expect_shape(const HandShape& h, const HandPoseDeg& p, double tol_deg) {
  ASSERT_TRUE(h.valid);
  for (int f = 0; f < 5; ++f) {
    EXPECT_NEAR(h.fingers[f].flex[0] / kDeg, p[f].a, tol_deg) << "finger " << f;
    EXPECT_NEAR(h.fingers[f].flex[1] / kDeg, p[f].b, tol_deg) << "finger " << f;
    EXPECT_NEAR(h.fingers[f].flex[2] / kDeg, p[f].c, tol_deg) << "finger " << f;
    EXPECT_NEAR(h.fingers[f].spread / kDeg, p[f].r, tol_deg) << "finger " << f;
  }
}

}  // namespace

TEST(HandShape, RecoversForwardKinematicsAnglesExactly) {
  for (uint64_t i = 0; i < 200; ++i) {
    const HandPoseDeg p = random_pose(i);
    expect_shape(hand_shape(place(pose_landmarks(p), {})), p, 1e-6);
  }
}

TEST(HandShape, InvariantToScaleRotationTranslationAndMirror) {
  for (uint64_t i = 0; i < 200; ++i) {
    const HandPoseDeg p = random_pose(i);
    Placement pl;
    pl.scale = 0.6 + 0.9 * hash_uniform(8, i, 0);
    pl.axis = V3d(hash_gaussian(8, i, 1), hash_gaussian(8, i, 2), hash_gaussian(8, i, 3));
    pl.angle = 2 * kPi * hash_uniform(8, i, 4);
    pl.translate = V3d(hash_gaussian(8, i, 5), hash_gaussian(8, i, 6), 3 + hash_gaussian(8, i, 7));
    pl.mirror = (i % 2) == 1;
    const HandShape h = hand_shape(place(pose_landmarks(p), pl));
    EXPECT_EQ(h.frame.mirrored, pl.mirror) << "pose " << i;
    expect_shape(h, p, 1e-6);
  }
}

TEST(HandShape, CurlGapAndPinchFeatures) {
  const auto gestures = render_gestures();
  const HandShape fist = hand_shape(pose_landmarks(gestures[0].pose));
  EXPECT_NEAR(fist.fingers[1].curl / kDeg, 85 + 100 + 67, 1e-6);
  EXPECT_NEAR(fist.fingers[0].curl / kDeg, 50 + 40, 1e-6);  // thumb: MCP + IP only
  // Fingers together at zero spread still fan with their metacarpals: the gap is positive, not zero.
  const HandShape one = hand_shape(pose_landmarks(gestures[1].pose));
  EXPECT_GT(one.gap[1], 5 * kDeg);
  // Peace: 35 deg of spread adds to the index-middle gap.
  const HandShape two = hand_shape(pose_landmarks(gestures[2].pose));
  EXPECT_NEAR((two.gap[1] - one.gap[1]) / kDeg, 35, 1.0);
  // The OK pose brings the tips within half a palm; an open hand keeps them over a palm apart.
  EXPECT_LT(hand_shape(pose_landmarks(gestures[8].pose)).pinch, 0.45);
  EXPECT_GT(hand_shape(pose_landmarks(gestures[5].pose)).pinch, 1.0);
}

TEST(HandShape, DegenerateKnucklesAreInvalid) {
  Landmarks flat;
  flat.fill(V3d(0, 0, 0));
  EXPECT_FALSE(hand_shape(flat).valid);
  Landmarks line;
  for (int i = 0; i < kLandmarks; ++i) line[i] = V3d(0, i, 0);
  EXPECT_FALSE(hand_shape(line).valid);
}
