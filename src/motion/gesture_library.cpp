// Loading and validating the render gesture library (paper section 2). Every error names the file,
// the JSON pointer, the gesture and what was expected, so a person adding a gesture fixes it at once.
#include "motion/gesture_library.h"

#include "common/input_error.h"
#include "motion/json_file.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <numbers>
#include <set>
#include <sstream>

namespace gt::motion {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// Anatomical ranges (hand-kinematics.md section 4) widened slightly so that published gesture
// tables and real captured poses fit; thumb spread is relative to the rest pose (about 45 degrees
// from the index ray), so it reaches from the palm (tuck) to a wide L.
const RangeOfMotion kRanges[kFingerCount] = {
    {{-25, -15, -25}, {50, 65, 90}, -50, 60},  // thumb CMC, MCP, IP
    {{-45, 0, -20}, {95, 115, 95}, -25, 25},   // index
    {{-45, 0, -20}, {95, 115, 95}, -20, 20},   // middle
    {{-45, 0, -20}, {95, 115, 95}, -20, 20},   // ring
    {{-45, 0, -20}, {95, 115, 95}, -30, 30},   // pinky
};

std::string pointer(const std::string& base, const std::string& key) { return base + "/" + key; }

double read_angle(const nlohmann::json& v, const std::string& file, const std::string& where,
                  const std::string& gesture) {
  if (!v.is_number())
    throw InputError(file, where, "gesture '" + gesture + "': expected a number of degrees, got " + json_type_name(v));
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw InputError(file, where, "gesture '" + gesture + "': angle is not finite");
  return d;
}

void check_range(double deg, double lo, double hi, const std::string& file, const std::string& where,
                 const std::string& gesture, const std::string& what) {
  if (deg < lo || deg > hi) {
    std::ostringstream s;
    s << "gesture '" << gesture << "': " << what << " " << deg << " deg is outside its range of motion [" << lo << ", "
      << hi << "]";
    throw InputError(file, where, s.str());
  }
}

}  // namespace

const RangeOfMotion& range_of_motion(int finger) { return kRanges[finger]; }

const char* flex_joint_label(int finger, int k) {
  static const char* thumb[] = {"CMC", "MCP", "IP"};
  static const char* other[] = {"MCP", "PIP", "DIP"};
  return finger == 0 ? thumb[k] : other[k];
}

GestureLibrary::GestureLibrary(std::vector<Gesture> gestures, std::string source)
    : gestures_(std::move(gestures)), source_(std::move(source)) {}

int GestureLibrary::index_of(const std::string& name) const {
  for (size_t i = 0; i < gestures_.size(); ++i)
    if (gestures_[i].name == name) return static_cast<int>(i);
  return -1;
}

const Gesture& GestureLibrary::at(const std::string& name, const std::string& where) const {
  const int i = index_of(name);
  if (i < 0) {
    std::string known;
    for (const auto& g : gestures_) known += (known.empty() ? "" : ", ") + g.name;
    throw InputError(source_, where, "unknown gesture '" + name + "' (the library has: " + known + ")");
  }
  return gestures_[i];
}

GestureLibrary parse_gesture_library(const nlohmann::json& doc, const std::string& file) {
  if (!doc.is_object() || !doc.contains("gestures"))
    throw InputError(file, "/", "expected an object with a \"gestures\" array");
  const auto& arr = doc.at("gestures");
  if (!arr.is_array()) throw InputError(file, "/gestures", "expected an array of gestures");
  if (arr.empty()) throw InputError(file, "/gestures", "the library is empty");
  reject_unknown_keys(doc, {"gestures", "description", "$schema"}, file, "");

  std::vector<Gesture> out;
  std::set<std::string> names;
  for (size_t i = 0; i < arr.size(); ++i) {
    const std::string base = "/gestures/" + std::to_string(i);
    const auto& g = arr[i];
    if (!g.is_object()) throw InputError(file, base, "expected a gesture object");
    reject_unknown_keys(g, {"name", "fingers", "description"}, file, base);
    if (!g.contains("name") || !g["name"].is_string() || g["name"].get<std::string>().empty())
      throw InputError(file, base + "/name", "expected a non-empty gesture name");
    Gesture gesture;
    gesture.name = g["name"].get<std::string>();
    if (!names.insert(gesture.name).second)
      throw InputError(file, base + "/name", "duplicate gesture name '" + gesture.name + "'");
    if (!g.contains("fingers") || !g["fingers"].is_object())
      throw InputError(file, base + "/fingers", "gesture '" + gesture.name + "': expected an object of five fingers");
    const auto& fingers = g["fingers"];
    for (auto it = fingers.begin(); it != fingers.end(); ++it) {
      if (!finger_index(it.key()))
        throw InputError(file, pointer(base + "/fingers", it.key()),
                         "gesture '" + gesture.name + "': unknown finger '" + it.key() +
                             "' (expected thumb, index, middle, ring, pinky)");
    }
    for (int f = 0; f < kFingerCount; ++f) {
      const std::string fname(kFingerNames[f]);
      const std::string fbase = pointer(base + "/fingers", fname);
      const nlohmann::json* fj = nullptr;
      if (fingers.contains(fname)) fj = &fingers[fname];
      else if (f == 4 && fingers.contains("little")) fj = &fingers["little"];
      if (!fj) throw InputError(file, fbase, "gesture '" + gesture.name + "': missing finger '" + fname + "'");
      if (!fj->is_object()) throw InputError(file, fbase, "gesture '" + gesture.name + "': expected an object");
      reject_unknown_keys(*fj, {"flex_deg", "spread_deg"}, file, fbase);
      if (!fj->contains("flex_deg") || !(*fj)["flex_deg"].is_array() || (*fj)["flex_deg"].size() != 3)
        throw InputError(file, fbase + "/flex_deg",
                         "gesture '" + gesture.name + "': expected an array of 3 flexion angles (" +
                             flex_joint_label(f, 0) + ", " + flex_joint_label(f, 1) + ", " + flex_joint_label(f, 2) +
                             ")");
      if (!fj->contains("spread_deg"))
        throw InputError(file, fbase + "/spread_deg", "gesture '" + gesture.name + "': missing spread angle");
      const RangeOfMotion& rom = kRanges[f];
      for (int k = 0; k < 3; ++k) {
        const std::string w = fbase + "/flex_deg/" + std::to_string(k);
        const double deg = read_angle((*fj)["flex_deg"][k], file, w, gesture.name);
        check_range(deg, rom.flex_min_deg[k], rom.flex_max_deg[k], file, w, gesture.name,
                    fname + " " + flex_joint_label(f, k) + " flexion");
        gesture.pose.fingers[f].flex_rad[k] = deg * kDegToRad;
      }
      const double sd = read_angle((*fj)["spread_deg"], file, fbase + "/spread_deg", gesture.name);
      check_range(sd, rom.spread_min_deg, rom.spread_max_deg, file, fbase + "/spread_deg", gesture.name,
                  fname + " spread");
      gesture.pose.fingers[f].spread_rad = sd * kDegToRad;
    }
    out.push_back(std::move(gesture));
  }
  return GestureLibrary(std::move(out), file);
}

GestureLibrary load_gesture_library(const std::string& path) {
  return parse_gesture_library(read_json_file(path), path);
}

nlohmann::json gesture_to_json(const Gesture& g) {
  nlohmann::json fingers = nlohmann::json::object();
  for (int f = 0; f < kFingerCount; ++f) {
    const auto& fp = g.pose.fingers[f];
    fingers[std::string(kFingerNames[f])] = {
        {"flex_deg", {fp.flex_rad[0] / kDegToRad, fp.flex_rad[1] / kDegToRad, fp.flex_rad[2] / kDegToRad}},
        {"spread_deg", fp.spread_rad / kDegToRad}};
  }
  return {{"name", g.name}, {"fingers", fingers}};
}

}  // namespace gt::motion
