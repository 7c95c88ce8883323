// decode/landmark_order.h copies the MediaPipe landmark order and the WebXR joint names rather than
// including hand/joints.h (the decoder sees positions only, docs/architecture.md). This test, which may
// see both, keeps the two copies in step by value.
#include "decode/landmark_order.h"
#include "hand/joints.h"

#include <gtest/gtest.h>

namespace {

TEST(LandmarkOrder, DecoderCopiesMatchTheJointTable) {
  ASSERT_EQ(gt::decode::kFingers, gt::kFingerCount);
  for (int f = 0; f < gt::kFingerCount; ++f) EXPECT_EQ(gt::decode::kFingerNames[f], gt::kFingerNames[f]) << f;
  ASSERT_EQ(gt::decode::kWebXrJoints.size(), static_cast<size_t>(gt::kJointCount));
  int landmarks = 0;
  for (int j = 0; j < gt::kJointCount; ++j) {
    EXPECT_EQ(gt::decode::kWebXrJoints[j].name, gt::kJointNames[j]) << j;
    const int lm = gt::decode::kWebXrJoints[j].landmark;
    if (lm < 0) continue;
    ++landmarks;
    EXPECT_EQ(gt::landmark_joint(lm), j) << "landmark " << lm;
  }
  EXPECT_EQ(landmarks, gt::kLandmarkCount);
  EXPECT_EQ(gt::landmark_joint(gt::decode::kWristLandmark), gt::kWrist);
  for (int f = 0; f < gt::kFingerCount; ++f) {
    // The chain runs base, two joints, tip: the tip landmark is the finger's last joint.
    EXPECT_EQ(gt::landmark_joint(gt::decode::tip_landmark(f)),
              gt::finger_first_joint(f) + gt::finger_joint_count(f) - 1)
        << f;
  }
}

}  // namespace
