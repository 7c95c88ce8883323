// The paper's best-fit search (section 4): FIT per essential finger (every listed angle within T), then
// n = 1; walk the n-finger group; on the first FIT record it as the best guess and jump to the n+1 group;
// a group with no FIT is passed over (the literal reading, paper-notes.md): the search ends only when the
// library is exhausted. The last recorded guess wins; none -> "unknown".
#pragma once

#include "decode/decoding_library.h"
#include "decode/hand_shape.h"

#include <array>
#include <string>

namespace gt::decode {

inline const std::string kUnknownGesture = "unknown";

// The paper's FIT for one finger: |target - measured| < T for every value the condition lists (the paper's
// own entries list A, B, C and R). error_deg receives the largest difference, in degrees.
bool finger_fits(const FingerCondition& c, const FingerShape& shape, double gap, double& error_deg);

// All essential fingers FIT (and the pinch, when the gesture has one). errors_deg[f] = finger f's largest
// difference in degrees, NaN for fingers the gesture does not compare by angle.
bool gesture_fits(const DecodingGesture& g, const HandShape& shape, std::array<double, kFingers>& errors_deg);

struct BestFit {
  std::string label = kUnknownGesture;
  int gesture = -1;         // index into DecodingLibrary::gestures, -1 for unknown
  int fingers_matched = 0;  // essential fingers of the best guess (the n it was recorded at)
  std::array<double, kFingers> finger_error_deg;  // of the best guess; NaN when not compared
  double pinch = 0;         // measured thumb-index tip distance, palm units
  int gestures_examined = 0;
};

BestFit best_fit(const DecodingLibrary& lib, const HandShape& shape);

}  // namespace gt::decode
