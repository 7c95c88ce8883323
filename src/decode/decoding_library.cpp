// Decoding-library loader (paper sections 4-5): JSON -> DecodingLibrary, every field checked and every
// error reported as gt::InputError(file, JSON pointer, what was expected).
#include "decode/decoding_library.h"

#include "common/input_error.h"
#include "decode/finger_states.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace gt::decode {
namespace {

using nlohmann::json;
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

struct Reader {
  const std::string& file;

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw InputError(file, where.empty() ? "/" : where, what);
  }

  double number(const json& v, const std::string& where, double lo, double hi, const char* unit) const {
    if (!v.is_number()) fail(where, "expected a number (" + std::string(unit) + "), got " + std::string(v.type_name()));
    const double x = v.get<double>();
    if (!std::isfinite(x)) fail(where, "expected a finite number");
    if (x < lo || x > hi) {
      std::ostringstream s;
      s << "value " << x << " out of range [" << lo << ", " << hi << "] " << unit;
      fail(where, s.str());
    }
    return x;
  }

  void only_keys(const json& obj, const std::string& where, std::initializer_list<const char*> allowed) const {
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      bool ok = false;
      for (const char* a : allowed) ok = ok || it.key() == a;
      if (!ok) {
        std::string list;
        for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        fail(where + "/" + it.key(), "unknown field (expected one of: " + list + ")");
      }
    }
  }

  FingerCondition finger(const json& v, const std::string& where, int finger_index, double gesture_t) const {
    if (!v.is_object()) fail(where, "expected an object with flex_deg, spread_deg, curl_deg or gap_deg");
    only_keys(v, where, {"flex_deg", "spread_deg", "curl_deg", "gap_deg", "tolerance_deg", "flex_tolerance_deg",
                         "spread_tolerance_deg", "curl_tolerance_deg", "gap_tolerance_deg", "state", "pointing",
                         "pointing_tolerance_deg"});
    FingerCondition c;
    c.tolerance = gesture_t;
    if (v.contains("tolerance_deg"))
      c.tolerance = number(v["tolerance_deg"], where + "/tolerance_deg", 1e-6, 360, "deg") * kDegToRad;
    c.flex_tolerance.fill(c.tolerance);
    c.spread_tolerance = c.curl_tolerance = c.gap_tolerance = c.tolerance;
    if (v.contains("flex_tolerance_deg")) {
      const json& t = v["flex_tolerance_deg"];
      const std::string w = where + "/flex_tolerance_deg";
      if (!t.is_array() || t.size() != 3) fail(w, "expected an array of 3 tolerances in degrees");
      for (int k = 0; k < 3; ++k) c.flex_tolerance[k] = number(t[k], w + "/" + std::to_string(k), 1e-6, 360, "deg") * kDegToRad;
    }
    auto tol = [&](const char* key, double& out) {
      if (v.contains(key)) out = number(v[key], where + "/" + key, 1e-6, 360, "deg") * kDegToRad;
    };
    tol("spread_tolerance_deg", c.spread_tolerance);
    tol("curl_tolerance_deg", c.curl_tolerance);
    tol("gap_tolerance_deg", c.gap_tolerance);
    bool any = false;
    if (v.contains("flex_deg")) {
      const json& f = v["flex_deg"];
      const std::string w = where + "/flex_deg";
      if (!f.is_array() || f.size() != 3)
        fail(w, "expected an array of 3 flexion angles in degrees (null = joint free)");
      for (int k = 0; k < 3; ++k) {
        if (f[k].is_null()) continue;
        c.flex[k] = number(f[k], w + "/" + std::to_string(k), -180, 180, "deg") * kDegToRad;
        any = true;
      }
    }
    if (v.contains("spread_deg")) {
      c.spread = number(v["spread_deg"], where + "/spread_deg", -90, 90, "deg") * kDegToRad;
      any = true;
    }
    if (v.contains("curl_deg")) {
      c.curl = number(v["curl_deg"], where + "/curl_deg", -180, 540, "deg") * kDegToRad;
      any = true;
    }
    if (v.contains("gap_deg")) {
      if (finger_index == kFingers - 1) fail(where + "/gap_deg", "the pinky has no neighbour on its ulnar side");
      c.gap = number(v["gap_deg"], where + "/gap_deg", -180, 180, "deg") * kDegToRad;
      any = true;
    }
    any = state_condition(v, where, finger_index, c) || any;
    any = pointing_condition(v, where, c) || any;
    if (!any) fail(where, "an essential finger needs at least one of flex_deg, spread_deg, curl_deg, gap_deg, state, pointing");
    return c;
  }

  // "state": one name or an array of names (finger_states.h): the finger's whole-finger state must be one of
  // them. Thumb: out, alongside, across, touching; fingers: straight, knuckle-bent, hooked, half-curled, curled.
  bool state_condition(const json& v, const std::string& where, int finger_index, FingerCondition& c) const {
    if (!v.contains("state")) return false;
    const std::string w = where + "/state";
    const json& s = v["state"];
    std::string expected;
    const auto names = [&](auto& list) {
      for (auto n : list) expected += (expected.empty() ? "" : ", ") + std::string(n);
    };
    if (finger_index == 0) names(kThumbStateNames); else names(kFingerStateNames);
    auto one = [&](const json& n, const std::string& at) {
      if (!n.is_string()) fail(at, "expected a state name (" + expected + ")");
      const std::string name = n.get<std::string>();
      int found = -1;
      if (finger_index == 0) {
        for (int i = 0; i < kThumbStates; ++i)
          if (kThumbStateNames[i] == name) found = i;
      } else {
        for (int i = 0; i < kFingerStates; ++i)
          if (kFingerStateNames[i] == name) found = i;
      }
      if (found < 0) fail(at, "unknown state '" + name + "' (expected one of: " + expected + ")");
      c.state_mask |= 1u << found;
    };
    if (s.is_array()) {
      if (s.empty()) fail(w, "expected a non-empty array of state names (" + expected + ")");
      for (size_t i = 0; i < s.size(); ++i) one(s[i], w + "/" + std::to_string(i));
    } else {
      one(s, w);
    }
    return true;
  }

  // "pointing": "up" | "down" | "sideways" against the input's up direction, within pointing_tolerance_deg
  // (default 45: each direction owns the quadrant nearest it).
  bool pointing_condition(const json& v, const std::string& where, FingerCondition& c) const {
    c.pointing_tolerance = 45 * kDegToRad;
    if (v.contains("pointing_tolerance_deg")) {
      if (!v.contains("pointing")) fail(where + "/pointing_tolerance_deg", "given without \"pointing\"");
      c.pointing_tolerance = number(v["pointing_tolerance_deg"], where + "/pointing_tolerance_deg", 1, 90, "deg") * kDegToRad;
    }
    if (!v.contains("pointing")) return false;
    const json& p = v["pointing"];
    const std::string name = p.is_string() ? p.get<std::string>() : "";
    if (name == "up") c.pointing = Pointing::Up;
    else if (name == "down") c.pointing = Pointing::Down;
    else if (name == "sideways") c.pointing = Pointing::Sideways;
    else fail(where + "/pointing", "expected \"up\", \"down\" or \"sideways\"");
    return true;
  }

  // "label": the answer a gesture gives (default its name), so variants of one gesture (ASL 3 and W for
  // "three") can be separate entries.
  std::string label(const json& g, const std::string& where, const std::string& name) const {
    if (!g.contains("label")) return name;
    const json& l = g["label"];
    if (!l.is_string() || l.get<std::string>().empty()) fail(where + "/label", "expected a non-empty answer name");
    if (l.get<std::string>() == "unknown") fail(where + "/label", "\"unknown\" is the decoder's no-match answer, not a gesture");
    return l.get<std::string>();
  }

  DecodingGesture gesture(const json& g, const std::string& where) const {
    if (!g.is_object()) fail(where, "expected a gesture object");
    only_keys(g, where, {"name", "label", "tolerance_deg", "essential", "pinch", "note"});
    DecodingGesture out;
    if (!g.contains("name") || !g["name"].is_string() || g["name"].get<std::string>().empty())
      fail(where + "/name", "expected a non-empty gesture name");
    out.name = g["name"].get<std::string>();
    if (out.name == "unknown") fail(where + "/name", "\"unknown\" is the decoder's no-match answer, not a gesture");
    out.label = label(g, where, out.name);
    if (!g.contains("tolerance_deg")) fail(where + "/tolerance_deg", "missing: the gesture's tolerance T in degrees");
    out.tolerance = number(g["tolerance_deg"], where + "/tolerance_deg", 1e-6, 360, "deg") * kDegToRad;
    if (g.contains("essential")) {
      const json& e = g["essential"];
      if (!e.is_object()) fail(where + "/essential", "expected an object keyed by finger name");
      for (auto it = e.begin(); it != e.end(); ++it) {
        int f = -1;
        for (int i = 0; i < kFingers; ++i)
          if (kFingerNames[i] == it.key()) f = i;
        if (it.key() == "little") f = 4;
        if (f < 0) fail(where + "/essential/" + it.key(), "unknown finger (expected thumb, index, middle, ring, pinky)");
        if (out.fingers[f]) fail(where + "/essential/" + it.key(), "finger given twice");
        out.fingers[f] = finger(it.value(), where + "/essential/" + it.key(), f, out.tolerance);
      }
    }
    if (g.contains("pinch")) {
      const json& p = g["pinch"];
      if (!p.is_object()) fail(where + "/pinch", "expected {\"max\": thumb-to-index tip distance in palm units}");
      only_keys(p, where + "/pinch", {"max"});
      if (!p.contains("max")) fail(where + "/pinch/max", "missing");
      out.pinch_max = number(p["max"], where + "/pinch/max", 1e-6, 10, "palm units");
    }
    for (int f = 0; f < kFingers; ++f)
      out.essential_count += (out.fingers[f] || (out.pinch_max && f <= 1)) ? 1 : 0;
    if (out.essential_count == 0) fail(where + "/essential", "a gesture needs at least one essential finger");
    return out;
  }
};

// a's condition on a finger implies b's: every value b compares, a compares to the same target at least as
// tightly, a's allowed states are among b's, and a asks b's pointing.
bool implies(const FingerCondition& a, const FingerCondition& b) {
  auto same = [](const std::optional<double>& x, double xt, const std::optional<double>& y, double yt) {
    return !y || (x && *x == *y && xt <= yt);
  };
  for (int k = 0; k < 3; ++k)
    if (!same(a.flex[k], a.flex_tolerance[k], b.flex[k], b.flex_tolerance[k])) return false;
  if (!same(a.spread, a.spread_tolerance, b.spread, b.spread_tolerance) ||
      !same(a.curl, a.curl_tolerance, b.curl, b.curl_tolerance) || !same(a.gap, a.gap_tolerance, b.gap, b.gap_tolerance))
    return false;
  if (b.state_mask && (!a.state_mask || (a.state_mask & ~b.state_mask))) return false;
  if (b.pointing && (a.pointing != b.pointing || a.pointing_tolerance > b.pointing_tolerance)) return false;
  return true;
}

bool refines(const DecodingGesture& a, const DecodingGesture& b) {
  for (int f = 0; f < kFingers; ++f)
    if (b.fingers[f] && (!a.fingers[f] || !implies(*a.fingers[f], *b.fingers[f]))) return false;
  return !b.pinch_max || (a.pinch_max && *a.pinch_max <= *b.pinch_max);
}

}  // namespace

DecodingLibrary parse_decoding_library(const std::string& text, const std::string& source) {
  const Reader r{source};
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    r.fail("", std::string("malformed JSON: ") + e.what());
  }
  if (!doc.is_object()) r.fail("", "expected a JSON object with a \"gestures\" array");
  r.only_keys(doc, "", {"gestures", "description"});
  if (!doc.contains("gestures") || !doc["gestures"].is_array() || doc["gestures"].empty())
    r.fail("/gestures", "expected a non-empty array of gestures");
  DecodingLibrary lib;
  lib.source = source;
  std::set<std::string> names;
  const json& list = doc["gestures"];
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string where = "/gestures/" + std::to_string(i);
    DecodingGesture g = r.gesture(list[i], where);
    if (!names.insert(g.name).second) r.fail(where + "/name", "duplicate gesture name \"" + g.name + "\"");
    lib.gestures.push_back(std::move(g));
  }
  std::stable_sort(lib.gestures.begin(), lib.gestures.end(),
                   [](const DecodingGesture& a, const DecodingGesture& b) { return a.essential_count < b.essential_count; });
  int at = 0;
  for (int n = 1; n <= kFingers + 1; ++n) {
    while (at < int(lib.gestures.size()) && lib.gestures[at].essential_count < n) ++at;
    lib.group_begin[n] = at;
  }
  lib.group_begin[0] = 0;
  for (auto& g : lib.gestures) {
    for (const auto& h : lib.gestures) g.refines.push_back(&g != &h && refines(g, h));
    for (const auto& f : g.fingers) lib.uses_states = lib.uses_states || (f && f->state_mask);
  }
  return lib;
}

DecodingLibrary load_decoding_library(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open decoding library");
  std::ostringstream s;
  s << in.rdbuf();
  return parse_decoding_library(s.str(), path);
}

}  // namespace gt::decode
