// Decoding-library loader (paper sections 4-5): JSON -> DecodingLibrary, every field checked and every
// error reported as gt::InputError(file, JSON pointer, what was expected).
#include "decode/decoding_library.h"

#include "common/input_error.h"
#include "common/input_policy.h"
#include "common/json_reader.h"
#include "common/math.h"
#include "common/printable.h"
#include "decode/finger_states.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace gt::decode {
namespace {

using json::Object;
using json::Range;
using json::Value;

// An angle in degrees in [lo, hi], to radians.
double degrees(const Value& v, double lo, double hi) { return v.number(Range::closed(lo, hi), "deg") * kDegToRad; }
double tolerance(const Value& v) { return degrees(v, 1e-6, 360); }

// "state": one name or an array of names (finger_states.h): the finger's whole-finger state must be one of
// them (thumb: kThumbStateNames; fingers: kFingerStateNames).
bool state_condition(const std::optional<Value>& v, int finger_index, FingerCondition& c) {
  if (!v) return false;
  std::string expected;
  const auto names = [&](auto& list) {
    for (auto n : list) expected += (expected.empty() ? "" : ", ") + std::string(n);
  };
  if (finger_index == 0)
    names(kThumbStateNames);
  else
    names(kFingerStateNames);
  auto one = [&](const Value& n) {
    if (!n.is_string()) n.fail("expected a state name (" + expected + ")");
    const std::string name = n.string();
    int found = -1;
    if (finger_index == 0) {
      for (int i = 0; i < kThumbStates; ++i)
        if (kThumbStateNames[i] == name) found = i;
    } else {
      for (int i = 0; i < kFingerStates; ++i)
        if (kFingerStateNames[i] == name) found = i;
    }
    if (found < 0) n.fail("unknown state " + quote(name) + " (expected one of: " + expected + ")");
    c.state_mask |= 1u << found;
  };
  if (v->is_array()) {
    const json::Array list(*v);
    if (list.empty()) v->fail("expected a non-empty array of state names (" + expected + ")");
    for (size_t i = 0; i < list.size(); ++i) one(list[i]);
  } else {
    one(*v);
  }
  return true;
}

// "pointing": "up" | "down" | "sideways" against the input's up direction, within pointing_tolerance_deg
// (default 45: each direction owns the quadrant nearest it).
constexpr NameTable<Pointing, 3> kPointingNames{
    {{"up", Pointing::Up}, {"down", Pointing::Down}, {"sideways", Pointing::Sideways}}};
bool pointing_condition(const std::optional<Value>& v, const std::optional<Value>& tol, FingerCondition& c) {
  c.pointing_tolerance = 45 * kDegToRad;
  if (tol) {
    if (!v) tol->fail("given without \"pointing\"");
    c.pointing_tolerance = degrees(*tol, 1, 90);
  }
  if (!v) return false;
  if (!v->is_string()) v->fail("expected \"up\", \"down\" or \"sideways\"");
  c.pointing = v->choice(kPointingNames);
  return true;
}

FingerCondition finger(const Value& v, int finger_index, double gesture_t) {
  if (!v.is_object()) v.fail("expected an object with flex_deg, spread_deg, curl_deg or gap_deg");
  Object o(v);
  const auto flex = o.find("flex_deg"), spread = o.find("spread_deg"), curl = o.find("curl_deg"),
             gap = o.find("gap_deg");
  const auto tol = o.find("tolerance_deg"), flex_tol = o.find("flex_tolerance_deg");
  const auto spread_tol = o.find("spread_tolerance_deg"), curl_tol = o.find("curl_tolerance_deg");
  const auto gap_tol = o.find("gap_tolerance_deg"), state = o.find("state"), pointing = o.find("pointing");
  const auto pointing_tol = o.find("pointing_tolerance_deg");
  o.finish();
  FingerCondition c;
  c.tolerance = tol ? tolerance(*tol) : gesture_t;
  c.flex_tolerance.fill(c.tolerance);
  c.spread_tolerance = c.curl_tolerance = c.gap_tolerance = c.tolerance;
  if (flex_tol) {
    if (!flex_tol->is_array()) flex_tol->fail("expected an array of 3 tolerances in degrees");
    const json::Array t(*flex_tol);
    t.expect_size(3, "an array of 3 tolerances in degrees");
    for (int k = 0; k < 3; ++k) c.flex_tolerance[k] = tolerance(t[static_cast<size_t>(k)]);
  }
  if (spread_tol) c.spread_tolerance = tolerance(*spread_tol);
  if (curl_tol) c.curl_tolerance = tolerance(*curl_tol);
  if (gap_tol) c.gap_tolerance = tolerance(*gap_tol);
  bool any = false;
  if (flex) {
    if (!flex->is_array() || flex->raw().size() != 3)
      flex->fail("expected an array of 3 flexion angles in degrees (null = joint free)");
    const json::Array f(*flex);
    for (int k = 0; k < 3; ++k) {
      const Value a = f[static_cast<size_t>(k)];
      if (a.is_null()) continue;
      c.flex[k] = degrees(a, -180, 180);
      any = true;
    }
  }
  if (spread) {
    c.spread = degrees(*spread, -90, 90);
    any = true;
  }
  if (curl) {
    c.curl = degrees(*curl, -180, 540);
    any = true;
  }
  if (gap) {
    if (finger_index == kFingers - 1) gap->fail("the pinky has no neighbour on its ulnar side");
    c.gap = degrees(*gap, -180, 180);
    any = true;
  }
  any = state_condition(state, finger_index, c) || any;
  any = pointing_condition(pointing, pointing_tol, c) || any;
  if (!any)
    v.fail("an essential finger needs at least one of flex_deg, spread_deg, curl_deg, gap_deg, state, pointing");
  return c;
}

// "label": the answer a gesture gives (default its name), so variants of one gesture (ASL 3 and W for
// "three") can be separate entries.
std::string answer_name(const Value& v) {
  const std::string name = v.nonempty_string("a non-empty answer name");
  if (name == "unknown") v.fail("\"unknown\" is the decoder's no-match answer, not a gesture");
  return name;
}

DecodingGesture gesture(const Value& v) {
  if (!v.is_object()) v.fail("expected a gesture object");
  Object g(v);
  g.allow({"note"});
  const auto name = g.find("name"), label = g.find("label"), tol = g.find("tolerance_deg");
  const auto essential = g.find("essential"), pinch = g.find("pinch");
  g.finish();
  DecodingGesture out;
  if (!name) g.at("name", "a non-empty gesture name");
  out.name = answer_name(*name);
  out.label = label ? answer_name(*label) : out.name;
  if (!tol) g.at("tolerance_deg", "the gesture's tolerance T in degrees");
  out.tolerance = tolerance(*tol);
  if (essential) {
    if (!essential->is_object()) essential->fail("expected an object keyed by finger name");
    Object e(*essential);
    for (auto it = essential->raw().begin(); it != essential->raw().end(); ++it) {
      int f = -1;
      for (int i = 0; i < kFingers; ++i)
        if (kFingerNames[i] == it.key()) f = i;
      if (it.key() == "little") f = 4;
      const Value fv = *e.find(it.key());
      if (f < 0) fv.fail("unknown finger (expected thumb, index, middle, ring, pinky)");
      if (out.fingers[f]) fv.fail("finger given twice");
      out.fingers[f] = finger(fv, f, out.tolerance);
    }
  }
  if (pinch) {
    if (!pinch->is_object()) pinch->fail("expected {\"max\": thumb-to-index tip distance in palm units}");
    Object p(*pinch);
    const Value max = p.at("max", "the thumb-to-index tip distance in palm units");
    p.finish();
    out.pinch_max = max.number(Range::closed(1e-6, 10), "palm units");
  }
  for (int f = 0; f < kFingers; ++f) out.essential_count += (out.fingers[f] || (out.pinch_max && f <= 1)) ? 1 : 0;
  if (out.essential_count == 0)
    throw InputError(v.file(), v.pointer() + "/essential", "a gesture needs at least one essential finger");
  return out;
}

// a's condition on a finger implies b's: every value b compares, a compares to the same target at least as
// tightly, a's allowed states are among b's, and a asks b's pointing.
bool implies(const FingerCondition& a, const FingerCondition& b) {
  auto same = [](const std::optional<double>& x, double xt, const std::optional<double>& y, double yt) {
    return !y || (x && *x == *y && xt <= yt);
  };
  for (int k = 0; k < 3; ++k)
    if (!same(a.flex[k], a.flex_tolerance[k], b.flex[k], b.flex_tolerance[k])) return false;
  if (!same(a.spread, a.spread_tolerance, b.spread, b.spread_tolerance) ||
      !same(a.curl, a.curl_tolerance, b.curl, b.curl_tolerance) ||
      !same(a.gap, a.gap_tolerance, b.gap, b.gap_tolerance))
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
  const nlohmann::json doc = json::parse_text(text, source);
  const Value rv = json::root(doc, source);
  if (!rv.is_object()) rv.fail("expected a JSON object with a \"gestures\" array");
  Object root(rv);
  root.allow({"description"});
  const auto list_value = root.find("gestures");
  root.finish();
  if (!list_value || !list_value->is_array() || list_value->raw().empty())
    throw InputError(source, "/gestures", "expected a non-empty array of gestures");
  DecodingLibrary lib;
  lib.source = source;
  std::set<std::string> names;
  const json::Array list(*list_value);
  for (size_t i = 0; i < list.size(); ++i) {
    DecodingGesture g = gesture(list[i]);
    if (!names.insert(g.name).second)
      throw InputError(source, list[i].pointer() + "/name", "duplicate gesture name " + quote(g.name));
    lib.gestures.push_back(std::move(g));
  }
  std::stable_sort(lib.gestures.begin(), lib.gestures.end(), [](const DecodingGesture& a, const DecodingGesture& b) {
    return a.essential_count < b.essential_count;
  });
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
  return parse_decoding_library(read_confined_file(path), path);
}

}  // namespace gt::decode
