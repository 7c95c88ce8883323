// Decoding-library loader (paper sections 4-5): JSON -> DecodingLibrary, every field checked and every
// error reported as gt::InputError(file, JSON pointer, what was expected).
#include "decode/decoding_library.h"

#include "common/input_error.h"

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
                         "spread_tolerance_deg", "curl_tolerance_deg", "gap_tolerance_deg"});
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
    if (!any) fail(where, "an essential finger needs at least one of flex_deg, spread_deg, curl_deg, gap_deg");
    return c;
  }

  DecodingGesture gesture(const json& g, const std::string& where) const {
    if (!g.is_object()) fail(where, "expected a gesture object");
    only_keys(g, where, {"name", "tolerance_deg", "essential", "pinch", "note"});
    DecodingGesture out;
    if (!g.contains("name") || !g["name"].is_string() || g["name"].get<std::string>().empty())
      fail(where + "/name", "expected a non-empty gesture name");
    out.name = g["name"].get<std::string>();
    if (out.name == "unknown") fail(where + "/name", "\"unknown\" is the decoder's no-match answer, not a gesture");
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
