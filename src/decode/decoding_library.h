// The decoding library (paper sections 4-5): per gesture only its essential fingers, their target angles and
// a tolerance T, ordered by essential-finger count (1..5, file order kept within a count) so the best-fit
// search can jump from the n-finger group to the n+1 group. Loaded from JSON (README "Decoding library").
#pragma once

#include "decode/landmark_order.h"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace gt::decode {

// Orientation of a digit (base knuckle -> tip) against the input's up direction (issue 16): up / down within
// the tolerance of up / -up, sideways within the tolerance of the horizontal plane.
enum class Pointing { Up, Down, Sideways };

// What one essential finger must show. The paper's FIT is flex (all three) + spread, every value within T;
// the other fields are the extensions real landmarks need (docs/reference/hand-kinematics.md section 9). Radians.
struct FingerCondition {
  std::array<std::optional<double>, 3> flex;  // nullopt = joint free
  std::optional<double> spread;               // paper R, at the base joint
  std::optional<double> curl;                 // sum of flexions (thumb: MCP + IP)
  std::optional<double> gap;                  // spread from the next finger towards the pinky
  double tolerance = 0;                       // T for this finger (the gesture's unless overridden)
  // Per-quantity T (default: the finger's tolerance).
  std::array<double, 3> flex_tolerance{0, 0, 0};
  double spread_tolerance = 0, curl_tolerance = 0, gap_tolerance = 0;
  // Whole-finger state (finger_states.h): bit s set = state s allowed (FingerState for fingers, ThumbState
  // for the thumb); 0 = no state condition.
  unsigned state_mask = 0;
  std::optional<Pointing> pointing;  // needs the input's up direction; without it the condition never fits
  double pointing_tolerance = 0;     // radians
};

struct DecodingGesture {
  std::string name;
  std::string label;     // the answer reported when it fits (default: name; variants of one gesture share it)
  double tolerance = 0;  // gesture T, radians
  std::array<std::optional<FingerCondition>, kFingers> fingers;
  std::optional<double> pinch_max;  // thumb tip to index tip below this many palm units (makes both essential)
  int essential_count = 0;          // distinct fingers named by `essential` and `pinch`, 1..5
  // refines[j]: this gesture asks everything gesture j asks and more (the same condition on each of j's
  // fingers, plus further fingers or conditions), so its fit implies j's: j is never its runner-up.
  std::vector<bool> refines;
};

struct DecodingLibrary {
  std::vector<DecodingGesture> gestures;  // sorted by essential_count, stable
  // group_begin[n] .. group_begin[n + 1]: the gestures with n essential fingers (n = 1..5); [0] = [1] = 0.
  std::array<int, kFingers + 2> group_begin{};
  std::string source;        // file it came from, for messages
  bool uses_states = false;  // some gesture has a state condition (the 2-D reading needs them)
};

// Reads and validates a decoding library. Throws gt::InputError(file, JSON pointer, what) on malformed
// JSON, unknown fields or fingers, wrong arity, non-numbers, non-finite or out-of-range values, duplicate
// names, gestures without essential fingers.
DecodingLibrary load_decoding_library(const std::string& path);

// The same from JSON text already in memory; `source` names it in errors.
DecodingLibrary parse_decoding_library(const std::string& json_text, const std::string& source);

}  // namespace gt::decode
