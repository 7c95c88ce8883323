// The render gesture library (paper section 2): a list of end poses, each per finger three flexion
// angles (finger MCP, PIP, DIP; thumb CMC, MCP, IP) and one rotation (spread). Degrees in the file,
// radians in memory; every angle checked against the joint's range of motion (docs/reference/hand-kinematics.md 4).
#pragma once

#include "hand/skeleton.h"

#include <nlohmann/json_fwd.hpp>

#include <optional>
#include <string>
#include <vector>

namespace gt::motion {

struct Gesture {
  std::string name;
  HandPose pose;
};

// Inclusive range of motion, degrees, for one finger's flex joints and spread.
struct RangeOfMotion {
  double flex_min_deg[kFlexJointsPerFinger];
  double flex_max_deg[kFlexJointsPerFinger];
  double spread_min_deg;
  double spread_max_deg;
};
const RangeOfMotion& range_of_motion(int finger);
// Human-readable joint names per finger ("MCP", "PIP", "DIP"; thumb "CMC", "MCP", "IP").
const char* flex_joint_label(int finger, int k);

class GestureLibrary {
 public:
  GestureLibrary() = default;
  explicit GestureLibrary(std::vector<Gesture> gestures, std::string source = {});

  const std::vector<Gesture>& gestures() const { return gestures_; }
  size_t size() const { return gestures_.size(); }
  const std::string& source() const { return source_; }
  int index_of(const std::string& name) const;  // -1 if absent
  // Throws InputError(source, where, "unknown gesture 'x' (known: ...)").
  const Gesture& at(const std::string& name, const std::string& where = {}) const;

 private:
  std::vector<Gesture> gestures_;
  std::string source_;
};

// File format (README "Gesture library"):
// {"gestures": [{"name": "peace", "fingers": {"thumb": {"flex_deg": [20, 50, 40], "spread_deg": -25}, ...}}]}
// All five fingers are required. Throws InputError(file, JSON pointer, what) on any defect.
GestureLibrary load_gesture_library(const std::string& path);
GestureLibrary parse_gesture_library(const nlohmann::json& doc, const std::string& file);

// The inverse, for tools and round-trip tests.
nlohmann::json gesture_to_json(const Gesture& g);

}  // namespace gt::motion
