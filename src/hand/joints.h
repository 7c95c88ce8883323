// The hand's joint set: the 25 WebXR Hand Input joint names, finger and joint order, and the
// MediaPipe 21-landmark subset the decoder reads. Finger order everywhere: thumb, index, middle,
// ring, pinky; joints proximal to distal (docs/architecture.md, conventions; docs/reference/hand-kinematics.md section
// 7).
#pragma once

#include <array>
#include <optional>
#include <string_view>

namespace gt {

inline constexpr int kFingerCount = 5;
inline constexpr int kJointCount = 25;     // WebXR
inline constexpr int kLandmarkCount = 21;  // MediaPipe
inline constexpr int kFlexJointsPerFinger = 3;

enum class Finger : int { Thumb = 0, Index = 1, Middle = 2, Ring = 3, Pinky = 4 };

inline constexpr std::array<std::string_view, kFingerCount> kFingerNames = {"thumb", "index", "middle", "ring",
                                                                            "pinky"};

// WebXR joint index: 0 wrist; thumb 1-4 (metacarpal, phalanx-proximal, phalanx-distal, tip);
// index 5-9, middle 10-14, ring 15-19, pinky 20-24 (metacarpal, phalanx-proximal,
// phalanx-intermediate, phalanx-distal, tip).
inline constexpr std::array<std::string_view, kJointCount> kJointNames = {"wrist",
                                                                          "thumb-metacarpal",
                                                                          "thumb-phalanx-proximal",
                                                                          "thumb-phalanx-distal",
                                                                          "thumb-tip",
                                                                          "index-finger-metacarpal",
                                                                          "index-finger-phalanx-proximal",
                                                                          "index-finger-phalanx-intermediate",
                                                                          "index-finger-phalanx-distal",
                                                                          "index-finger-tip",
                                                                          "middle-finger-metacarpal",
                                                                          "middle-finger-phalanx-proximal",
                                                                          "middle-finger-phalanx-intermediate",
                                                                          "middle-finger-phalanx-distal",
                                                                          "middle-finger-tip",
                                                                          "ring-finger-metacarpal",
                                                                          "ring-finger-phalanx-proximal",
                                                                          "ring-finger-phalanx-intermediate",
                                                                          "ring-finger-phalanx-distal",
                                                                          "ring-finger-tip",
                                                                          "pinky-finger-metacarpal",
                                                                          "pinky-finger-phalanx-proximal",
                                                                          "pinky-finger-phalanx-intermediate",
                                                                          "pinky-finger-phalanx-distal",
                                                                          "pinky-finger-tip"};

inline constexpr int kWrist = 0;

// First WebXR joint of a finger (its metacarpal).
constexpr int finger_first_joint(int finger) { return finger == 0 ? 1 : 5 + 5 * (finger - 1); }
// Number of WebXR joints of a finger, tip included (thumb 4, fingers 5).
constexpr int finger_joint_count(int finger) { return finger == 0 ? 4 : 5; }

// The three joints whose flexion a gesture sets (paper section 2, joints A, B, C): thumb CMC, MCP,
// IP (WebXR thumb-metacarpal, -phalanx-proximal, -phalanx-distal); finger MCP, PIP, DIP
// (phalanx-proximal, -intermediate, -distal). The spread (paper: rotation) acts at the first.
constexpr int flex_joint(int finger, int k) { return finger == 0 ? 1 + k : finger_first_joint(finger) + 1 + k; }
constexpr int spread_joint(int finger) { return flex_joint(finger, 0); }

// Parent of each WebXR joint in the kinematic chain (-1 for the wrist).
constexpr int joint_parent(int joint) {
  if (joint == 0) return -1;
  if (joint <= 4) return joint == 1 ? 0 : joint - 1;
  const int local = (joint - 5) % 5;
  return local == 0 ? 0 : joint - 1;
}

// MediaPipe landmark i -> WebXR joint: 0 wrist; 1-4 thumb CMC, MCP, IP, tip; then per finger
// MCP, PIP, DIP, tip (the finger metacarpal bases have no landmark).
constexpr int landmark_joint(int landmark) {
  if (landmark <= 4) return landmark;
  const int finger = 1 + (landmark - 5) / 4;
  return finger_first_joint(finger) + 1 + (landmark - 5) % 4;
}

inline std::optional<int> joint_index(std::string_view name) {
  for (int i = 0; i < kJointCount; ++i)
    if (kJointNames[i] == name) return i;
  return std::nullopt;
}

inline std::optional<int> finger_index(std::string_view name) {
  for (int i = 0; i < kFingerCount; ++i)
    if (kFingerNames[i] == name) return i;
  if (name == "little") return 4;
  return std::nullopt;
}

}  // namespace gt
