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

// What one essential finger must show. The paper's FIT is flex (all three) + spread, every value within T;
// the other fields are the extensions real landmarks need (hand-kinematics.md section 9). Radians.
struct FingerCondition {
  std::array<std::optional<double>, 3> flex;  // nullopt = joint free
  std::optional<double> spread;               // paper R, at the base joint
  std::optional<double> curl;                 // sum of flexions (thumb: MCP + IP)
  std::optional<double> gap;                  // spread from the next finger towards the pinky
  double tolerance = 0;                       // T for this finger (the gesture's unless overridden)
  // Per-quantity T (default: the finger's tolerance).
  std::array<double, 3> flex_tolerance{0, 0, 0};
  double spread_tolerance = 0, curl_tolerance = 0, gap_tolerance = 0;
};

struct DecodingGesture {
  std::string name;
  double tolerance = 0;  // gesture T, radians
  std::array<std::optional<FingerCondition>, kFingers> fingers;
  std::optional<double> pinch_max;  // thumb tip to index tip below this many palm units (makes both essential)
  int essential_count = 0;          // distinct fingers named by `essential` and `pinch`, 1..5
};

struct DecodingLibrary {
  std::vector<DecodingGesture> gestures;  // sorted by essential_count, stable
  // group_begin[n] .. group_begin[n + 1]: the gestures with n essential fingers (n = 1..5); [0] = [1] = 0.
  std::array<int, kFingers + 2> group_begin{};
  std::string source;  // file it came from, for messages
};

// Reads and validates a decoding library. Throws gt::InputError(file, JSON pointer, what) on malformed
// JSON, unknown fields or fingers, wrong arity, non-numbers, non-finite or out-of-range values, duplicate
// names, gestures without essential fingers.
DecodingLibrary load_decoding_library(const std::string& path);

// The same from JSON text already in memory; `source` names it in errors.
DecodingLibrary parse_decoding_library(const std::string& json_text, const std::string& source);

}  // namespace gt::decode
