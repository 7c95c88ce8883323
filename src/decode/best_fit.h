// The paper's best-fit search (section 4): FIT per essential finger (every listed angle within T), then
// n = 1; walk the n-finger group; on the first FIT record it as the best guess and jump to the n+1 group;
// a group with no FIT is passed over (the literal reading, docs/reference/paper-notes.md): the search ends only when
// the library is exhausted. The last recorded guess wins; none -> "unknown". Confidence (issue 16): every condition
// also gives a signed margin (how far inside its tolerance the reading is, 1 = at the target, 0 = on the boundary, < 0
// outside); a gesture's margin is its worst condition's. The answer's margin less that of the best other gesture it
// does not refine is the confidence.
#pragma once

#include "decode/decoding_library.h"
#include "decode/hand_shape.h"

#include <array>
#include <string>

namespace gt::decode {

inline const std::string kUnknownGesture = "unknown";

// The paper's FIT for one finger: |target - measured| < T for every value the condition lists (the paper's
// own entries list A, B, C and R). error_deg receives the largest difference, in degrees. Angle values only:
// state and pointing conditions need the whole hand (gesture_fits).
bool finger_fits(const FingerCondition& c, const FingerShape& shape, double gap, double& error_deg);

// All essential fingers FIT (angles, states, pointing; and the pinch, when the gesture has one).
// errors_deg[f] = finger f's largest angle difference in degrees, NaN for fingers not compared by angle.
// margin (optional) receives the gesture's signed margin.
bool gesture_fits(const DecodingGesture& g, const HandShape& shape, std::array<double, kFingers>& errors_deg,
                  double* margin = nullptr);

struct BestFit {
  std::string label = kUnknownGesture;
  int gesture = -1;                               // index into DecodingLibrary::gestures, -1 for unknown
  int fingers_matched = 0;                        // essential fingers of the best guess (the n it was recorded at)
  std::array<double, kFingers> finger_error_deg;  // of the best guess; NaN when not compared
  double pinch = 0;                               // measured thumb-index tip distance, palm units
  int gestures_examined = 0;
  double fit_margin = 0;         // the answer's own margin (0 for unknown)
  std::string runner_up;         // the best-scoring other answer the answer does not refine ("" if none)
  double runner_up_margin = -1;  // its margin (> 0: it fits too)
  // fit_margin less the runner-up's margin when that is positive: how clearly this answer, and no rival,
  // fits. For unknown: the closest gesture's margin (how near it came), <= 0.
  double margin = 0;
};

// A shape read without angles (ShapeDetail::States) fits no angle condition: read it with
// shape_detail_for(lib).
BestFit best_fit(const DecodingLibrary& lib, const HandShape& shape);

// The least a shape must read for best_fit on this library to answer as with ShapeDetail::Full: States when
// no gesture has an angle condition (flex, spread, curl, gap), else Full.
ShapeDetail shape_detail_for(const DecodingLibrary& lib);

// --min-margin: an answer whose margin is below min_margin becomes unknown (the margin is kept).
void apply_min_margin(BestFit& fit, double min_margin);

}  // namespace gt::decode
