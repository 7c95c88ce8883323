// Loading and validating the render gesture library (paper section 2). Every error names the file,
// the JSON pointer, the gesture and what was expected, so a person adding a gesture fixes it at once.
#include "motion/gesture_library.h"

#include "common/input_error.h"
#include "common/json_reader.h"
#include "common/math.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <set>
#include <sstream>

namespace gt::motion {
namespace {

// Anatomical ranges (docs/reference/hand-kinematics.md section 4) widened slightly so that published gesture
// tables and real captured poses fit; thumb spread is relative to the rest pose (about 45 degrees
// from the index ray), so it reaches from the palm (tuck) to a wide L.
const RangeOfMotion kRanges[kFingerCount] = {
    {{-25, -15, -25}, {50, 65, 90}, -50, 60},  // thumb CMC, MCP, IP
    {{-45, 0, -20}, {95, 115, 95}, -25, 25},   // index
    {{-45, 0, -20}, {95, 115, 95}, -20, 20},   // middle
    {{-45, 0, -20}, {95, 115, 95}, -20, 20},   // ring
    {{-45, 0, -20}, {95, 115, 95}, -30, 30},   // pinky
};

double read_angle(const json::Value& v, const std::string& gesture) {
  if (!v.is_number())
    v.fail("gesture '" + gesture + "': expected a number of degrees, got " + json::Value::describe(v.raw()));
  const double d = v.raw().get<double>();
  if (!std::isfinite(d)) v.fail("gesture '" + gesture + "': angle is not finite");
  return d;
}

void check_range(double deg, double lo, double hi, const json::Value& v, const std::string& gesture,
                 const std::string& what) {
  if (deg < lo || deg > hi) {
    std::ostringstream s;
    s << "gesture '" << gesture << "': " << what << " " << deg << " deg is outside its range of motion [" << lo << ", "
      << hi << "]";
    v.fail(s.str());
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
  const json::Value rv = json::root(doc, file);
  if (!rv.is_object() || !doc.contains("gestures")) rv.fail("expected an object with a \"gestures\" array");
  json::Object root(rv);
  root.allow({"description", "$schema"});
  const json::Value list_value = root.at("gestures", "an array of gestures");
  if (!list_value.is_array()) list_value.fail("expected an array of gestures");
  const json::Array list(list_value);
  if (list.empty()) list.fail("the library is empty");
  root.finish();

  std::vector<Gesture> out;
  std::set<std::string> names;
  for (size_t i = 0; i < list.size(); ++i) {
    const json::Value gv = list[i];
    if (!gv.is_object()) gv.fail("expected a gesture object");
    json::Object g(gv);
    g.allow({"description"});
    const std::optional<json::Value> name = g.find("name"), fv = g.find("fingers");
    g.finish();
    Gesture gesture;
    if (!name) throw InputError(file, g.pointer() + "/name", "expected a non-empty gesture name");
    gesture.name = name->nonempty_string("a non-empty gesture name");
    if (!names.insert(gesture.name).second) name->fail("duplicate gesture name '" + gesture.name + "'");
    if (!fv || !fv->is_object())
      throw InputError(file, g.pointer() + "/fingers",
                       "gesture '" + gesture.name + "': expected an object of five fingers");
    json::Object fingers(*fv);
    for (auto it = fv->raw().begin(); it != fv->raw().end(); ++it)
      if (!finger_index(it.key()))
        throw InputError(file, fingers.pointer() + "/" + it.key(),
                         "gesture '" + gesture.name + "': unknown finger '" + it.key() +
                             "' (expected thumb, index, middle, ring, pinky)");
    for (int f = 0; f < kFingerCount; ++f) {
      const std::string fname(kFingerNames[f]);
      std::optional<json::Value> fj = fingers.find(fname);
      if (!fj && f == 4) fj = fingers.find("little");
      fingers.allow({"little"});
      if (!fj)
        throw InputError(file, fingers.pointer() + "/" + fname,
                         "gesture '" + gesture.name + "': missing finger '" + fname + "'");
      if (!fj->is_object()) fj->fail("gesture '" + gesture.name + "': expected an object");
      json::Object finger(*fj);
      const std::optional<json::Value> flex = finger.find("flex_deg"), spread = finger.find("spread_deg");
      finger.finish();
      if (!flex || !flex->is_array() || flex->raw().size() != 3)
        throw InputError(file, finger.pointer() + "/flex_deg",
                         "gesture '" + gesture.name + "': expected an array of 3 flexion angles (" +
                             flex_joint_label(f, 0) + ", " + flex_joint_label(f, 1) + ", " + flex_joint_label(f, 2) +
                             ")");
      if (!spread)
        throw InputError(file, finger.pointer() + "/spread_deg",
                         "gesture '" + gesture.name + "': missing spread angle");
      const RangeOfMotion& rom = kRanges[f];
      const json::Array flex_list(*flex);
      for (int k = 0; k < 3; ++k) {
        const json::Value a = flex_list[static_cast<size_t>(k)];
        const double deg = read_angle(a, gesture.name);
        check_range(deg, rom.flex_min_deg[k], rom.flex_max_deg[k], a, gesture.name,
                    fname + " " + flex_joint_label(f, k) + " flexion");
        gesture.pose.fingers[f].flex_rad[k] = deg * kDegToRad;
      }
      const double sd = read_angle(*spread, gesture.name);
      check_range(sd, rom.spread_min_deg, rom.spread_max_deg, *spread, gesture.name, fname + " spread");
      gesture.pose.fingers[f].spread_rad = sd * kDegToRad;
    }
    out.push_back(std::move(gesture));
  }
  return GestureLibrary(std::move(out), file);
}

GestureLibrary load_gesture_library(const std::string& path) {
  return parse_gesture_library(json::read_file(path), path);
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
