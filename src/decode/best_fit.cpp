// Best-fit matcher (paper section 4, FIT equation and steps 0-3), read literally: see best_fit.h.
#include "decode/best_fit.h"

#include <cmath>
#include <limits>

namespace gt::decode {
namespace {
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

bool finger_fits(const FingerCondition& c, const FingerShape& s, double gap, double& error_deg) {
  bool fit = true;
  double worst = 0;
  auto check = [&](double target, double measured, double tolerance) {
    const double d = std::fabs(target - measured);
    fit = fit && d < tolerance;  // strict, as the paper writes it
    worst = std::fmax(worst, d);
  };
  for (int k = 0; k < 3; ++k)
    if (c.flex[k]) check(*c.flex[k], s.flex[k], c.flex_tolerance[k]);
  if (c.spread) check(*c.spread, s.spread, c.spread_tolerance);
  if (c.curl) check(*c.curl, s.curl, c.curl_tolerance);
  if (c.gap) check(*c.gap, gap, c.gap_tolerance);
  error_deg = worst * kRadToDeg;
  return fit;
}

bool gesture_fits(const DecodingGesture& g, const HandShape& shape, std::array<double, kFingers>& errors) {
  errors.fill(kNaN);
  bool fit = true;
  for (int f = 0; f < kFingers; ++f) {
    if (!g.fingers[f]) continue;
    fit = finger_fits(*g.fingers[f], shape.fingers[f], shape.gap[f], errors[f]) && fit;
  }
  if (g.pinch_max) fit = fit && shape.pinch < *g.pinch_max;
  return fit;
}

BestFit best_fit(const DecodingLibrary& lib, const HandShape& shape) {
  BestFit best;
  best.finger_error_deg.fill(kNaN);
  best.pinch = shape.pinch;
  if (!shape.valid) return best;
  std::array<double, kFingers> errors;
  for (int n = 1; n <= kFingers; ++n) {
    for (int i = lib.group_begin[n]; i < lib.group_begin[n + 1]; ++i) {
      ++best.gestures_examined;
      if (gesture_fits(lib.gestures[i], shape, errors)) {
        best.label = lib.gestures[i].name;
        best.gesture = i;
        best.fingers_matched = n;
        best.finger_error_deg = errors;
        break;  // jump to the n + 1 group
      }
    }
    // No FIT in this group: the literal reading goes on to the next group all the same.
  }
  return best;
}

}  // namespace gt::decode
