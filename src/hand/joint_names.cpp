// Joint-name conventions (hand/joint_names.h): a name is lower-cased, a side suffix removed, '-', '.'
// and ' ' read as '_', then looked up among the WebXR names (underscored) and the OpenXR-style names.
#include "hand/joint_names.h"

#include <array>
#include <cctype>

namespace gt {
namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool ends_with(const std::string& s, std::string_view suffix) {
  return s.size() > suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// OpenXR-style names of the WebXR joints, in WebXR order (XR_EXT_hand_tracking without the palm).
constexpr std::array<std::string_view, kJointCount> kOpenXrNames = {"wrist",
                                                                    "thumb_metacarpal",
                                                                    "thumb_proximal",
                                                                    "thumb_distal",
                                                                    "thumb_tip",
                                                                    "index_metacarpal",
                                                                    "index_proximal",
                                                                    "index_intermediate",
                                                                    "index_distal",
                                                                    "index_tip",
                                                                    "middle_metacarpal",
                                                                    "middle_proximal",
                                                                    "middle_intermediate",
                                                                    "middle_distal",
                                                                    "middle_tip",
                                                                    "ring_metacarpal",
                                                                    "ring_proximal",
                                                                    "ring_intermediate",
                                                                    "ring_distal",
                                                                    "ring_tip",
                                                                    "little_metacarpal",
                                                                    "little_proximal",
                                                                    "little_intermediate",
                                                                    "little_distal",
                                                                    "little_tip"};

}  // namespace

HandSide side_suffix(std::string_view name, std::string* stem) {
  std::string s = lower(name);
  HandSide side = HandSide::Unknown;
  for (const auto& [suffix, sd] : {std::pair<std::string_view, HandSide>{"_left", HandSide::Left},
                                   {"_right", HandSide::Right},
                                   {".left", HandSide::Left},
                                   {".right", HandSide::Right},
                                   {"_l", HandSide::Left},
                                   {"_r", HandSide::Right},
                                   {".l", HandSide::Left},
                                   {".r", HandSide::Right}}) {
    if (ends_with(s, suffix)) {
      s.resize(s.size() - suffix.size());
      side = sd;
      break;
    }
  }
  if (stem) *stem = s;
  return side;
}

std::optional<JointName> parse_joint_name(std::string_view name) {
  // Exact WebXR names first (the common case, and no suffix can be misread in them).
  if (const auto j = joint_index(name)) return JointName{*j, false, HandSide::Unknown};
  std::string stem;
  const HandSide side = side_suffix(name, &stem);
  for (char& c : stem)
    if (c == '-' || c == '.' || c == ' ') c = '_';
  auto match = [&](const std::string& s) -> std::optional<JointName> {
    if (s == "palm") return JointName{-1, true, side};
    for (int j = 0; j < kJointCount; ++j) {
      std::string webxr(kJointNames[j]);
      for (char& c : webxr)
        if (c == '-') c = '_';
      if (s == webxr || s == kOpenXrNames[j]) return JointName{j, false, side};
      // "pinky_proximal" and "little_finger_phalanx_proximal" are the same joint.
      if (j >= 20) {
        std::string alt(kOpenXrNames[j]);
        alt.replace(0, 6, "pinky");
        if (s == alt) return JointName{j, false, side};
      }
    }
    return std::nullopt;
  };
  if (auto m = match(stem)) return m;
  // The suffix may have been part of no side marker after all (no such joint names exist today).
  if (side != HandSide::Unknown) {
    std::string whole = lower(name);
    for (char& c : whole)
      if (c == '-' || c == '.' || c == ' ') c = '_';
    if (auto m = match(whole)) return m;
  }
  return std::nullopt;
}

}  // namespace gt
