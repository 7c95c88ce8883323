// Forward kinematics properties (paper section 3): rigid bones, rotation about the parent joint,
// flexion toward the palm, spread toward the thumb, zero-length joints rejected by name.
#include "hand/skeleton.h"
#include "support/synthetic_hand.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace gt {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(Skeleton, RestPoseReproducesRestTransforms) {
  const Skeleton s = test::synthetic_skeleton();
  const BonePose p = s.rest_pose();
  // Middle fingertip of the synthetic hand: 84.7 + 50.5 + 32.3 + 20.5 mm up (straight finger).
  const double y = p.position[14].y;
  EXPECT_NEAR(y, 0.0847 + (0.0505 + 0.0323 + 0.0205) * (p.position[11] - p.position[10]).normalized().y, 1e-9);
  for (int j = 1; j < kJointCount; ++j)
    EXPECT_NEAR((p.position[j] - p.position[joint_parent(j)]).length(), s.bone_length(j), 1e-12) << kJointNames[j];
}

TEST(Skeleton, FlexionCurlsTowardPalmAndSpreadTowardThumb) {
  const Skeleton s = test::synthetic_skeleton();
  const BonePose rest = s.rest_pose();
  HandPose pose;
  pose.fingers[1].flex_rad = {30 * kDeg, 0, 0};
  const BonePose bent = s.solve(pose);
  // The palm faces +Z in the synthetic hand: a flexed index tip moves toward +Z.
  EXPECT_GT(bent.position[9].z - rest.position[9].z, 0.02);
  HandPose spread;
  spread.fingers[1].spread_rad = 15 * kDeg;
  const BonePose sp = s.solve(spread);
  // The thumb is on -X: a positive spread moves the index tip toward -X.
  EXPECT_LT(sp.position[9].x - rest.position[9].x, -0.01);
  // A right hand's local +X (Y cross Z) points to the thumb side, so "toward the thumb" is a negative
  // rotation about local +Y: the sign the skeleton found must say so.
  EXPECT_DOUBLE_EQ(s.radial_sign(), -1.0);
}

TEST(Skeleton, BonesStayRigidUnderRandomPoses) {
  const Skeleton s = test::synthetic_skeleton();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> a(-0.5, 1.8);
  for (int trial = 0; trial < 200; ++trial) {
    HandPose pose;
    for (auto& f : pose.fingers) {
      for (double& x : f.flex_rad) x = a(rng);
      f.spread_rad = a(rng) * 0.3;
    }
    const BonePose p = s.solve(pose);
    for (int j = 1; j < kJointCount; ++j) {
      const double len = (p.position[j] - p.position[joint_parent(j)]).length();
      EXPECT_NEAR(len / s.bone_length(j), 1.0, 1e-12) << kJointNames[j];
    }
  }
}

TEST(Skeleton, EachBoneRotatesAboutItsParentJoint) {
  // Flexing only the PIP joint must not move the MCP or PIP joint positions, only what lies beyond.
  const Skeleton s = test::synthetic_skeleton();
  const BonePose rest = s.rest_pose();
  HandPose pose;
  pose.fingers[2].flex_rad = {0, 60 * kDeg, 0};
  const BonePose p = s.solve(pose);
  for (int j : {10, 11, 12}) EXPECT_NEAR((p.position[j] - rest.position[j]).length(), 0.0, 1e-12);
  EXPECT_GT((p.position[13] - rest.position[13]).length(), 0.01);
  // The distance from the PIP joint to every distal joint is unchanged: rotation about the PIP.
  for (int j : {13, 14})
    EXPECT_NEAR((p.position[j] - p.position[12]).length(), (rest.position[j] - rest.position[12]).length(), 1e-12);
}

TEST(Skeleton, ZeroLengthJointIsRejectedByName) {
  std::array<JointRest, kJointCount> rest = test::synthetic_skeleton().rest();
  rest[7].translation = Imath::V3d(0, 0, 0);
  try {
    Skeleton bad(rest);
    FAIL() << "expected rejection";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("index-finger-phalanx-intermediate"), std::string::npos) << e.what();
  }
}

TEST(Joints, MediaPipeMappingAndParents) {
  EXPECT_EQ(landmark_joint(0), 0);
  EXPECT_EQ(landmark_joint(4), 4);
  EXPECT_EQ(landmark_joint(5), 6);    // index MCP = index-finger-phalanx-proximal
  EXPECT_EQ(landmark_joint(8), 9);    // index tip
  EXPECT_EQ(landmark_joint(20), 24);  // pinky tip
  EXPECT_EQ(joint_parent(5), 0);
  EXPECT_EQ(joint_parent(6), 5);
  EXPECT_EQ(joint_parent(1), 0);
  EXPECT_EQ(flex_joint(0, 0), 1);
  EXPECT_EQ(flex_joint(1, 0), 6);
  EXPECT_EQ(flex_joint(4, 2), 23);
  EXPECT_EQ(*joint_index("pinky-finger-tip"), 24);
}

}  // namespace
}  // namespace gt
