// Recognising hand-joint node names of the conventions hand models use (issue 13;
// hand-kinematics.md section 7, skinned-hands.md section 1): WebXR Hand Input names
// ("index-finger-phalanx-proximal"), OpenXR-style snake_case names ("index_proximal", "little_tip",
// "thumb_metacarpal", optional "palm"), case-insensitive, with or without a side suffix
// (_L _R .L .R _left _right, any case). A scene's explicit joint map covers anything else.
#pragma once

#include "hand/joints.h"

#include <optional>
#include <string>
#include <string_view>

namespace gt {

enum class HandSide { Unknown, Left, Right };

struct JointName {
  int joint = -1;  // WebXR joint index, or -1 for the OpenXR "palm" (not a skeleton joint)
  bool palm = false;
  HandSide side = HandSide::Unknown;  // from a side suffix, if any
};

// The joint a node name denotes, or nullopt if it is no hand-joint name of a known convention.
std::optional<JointName> parse_joint_name(std::string_view name);

// The side suffix of a name (Unknown if none), and the name without it.
HandSide side_suffix(std::string_view name, std::string* stem = nullptr);

}  // namespace gt
