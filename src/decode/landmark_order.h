// MediaPipe's 21-landmark order as the decoder needs it (docs/reference/hand-kinematics.md section 7). Decode is
// "math only" (docs/architecture.md), so these few constants are copied here rather than taken from hand/joints.h;
// tests/pipeline/landmark_order_test.cpp keeps the two in step by value, not by include.
#pragma once

#include <array>
#include <string_view>

namespace gt::decode {

inline constexpr int kFingers = 5;  // thumb, index, middle, ring, pinky
inline constexpr std::array<std::string_view, kFingers> kFingerNames = {"thumb", "index", "middle", "ring", "pinky"};
inline constexpr int kWristLandmark = 0;

// Landmark of finger f's chain point k: k = 0 base (thumb CMC, finger MCP), 1, 2, 3 = tip.
constexpr int chain_landmark(int finger, int k) { return 1 + 4 * finger + k; }
constexpr int tip_landmark(int finger) { return chain_landmark(finger, 3); }

// The WebXR joint names of the long CSV `gesturetrace motion` writes (hand/joints.h kJointNames), with
// the landmark each maps to, or -1 for the four finger metacarpal bases that have no landmark.
struct WebXrJointLandmark {
  std::string_view name;
  int landmark;
};
inline constexpr std::array<WebXrJointLandmark, 25> kWebXrJoints = {{
    {"wrist", 0},
    {"thumb-metacarpal", 1},
    {"thumb-phalanx-proximal", 2},
    {"thumb-phalanx-distal", 3},
    {"thumb-tip", 4},
    {"index-finger-metacarpal", -1},
    {"index-finger-phalanx-proximal", 5},
    {"index-finger-phalanx-intermediate", 6},
    {"index-finger-phalanx-distal", 7},
    {"index-finger-tip", 8},
    {"middle-finger-metacarpal", -1},
    {"middle-finger-phalanx-proximal", 9},
    {"middle-finger-phalanx-intermediate", 10},
    {"middle-finger-phalanx-distal", 11},
    {"middle-finger-tip", 12},
    {"ring-finger-metacarpal", -1},
    {"ring-finger-phalanx-proximal", 13},
    {"ring-finger-phalanx-intermediate", 14},
    {"ring-finger-phalanx-distal", 15},
    {"ring-finger-tip", 16},
    {"pinky-finger-metacarpal", -1},
    {"pinky-finger-phalanx-proximal", 17},
    {"pinky-finger-phalanx-intermediate", 18},
    {"pinky-finger-phalanx-distal", 19},
    {"pinky-finger-tip", 20},
}};

}  // namespace gt::decode
