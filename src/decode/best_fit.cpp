// Best-fit matcher (paper section 4, FIT equation and steps 0-3), read literally: see best_fit.h.
#include "decode/best_fit.h"
#include "common/math.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gt::decode {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double clip(double m) { return std::clamp(m, -1.0, 1.0); }
// fmin / fmax for a running value that is never NaN: a NaN candidate leaves it as it is, as fmin does,
// without a libm call per condition.
double lesser(double running, double candidate) { return candidate < running ? candidate : running; }
double greater(double running, double candidate) { return candidate > running ? candidate : running; }

// Angle values of one finger: FIT and margin (1 - |target - measured| / T, worst value).
bool angle_fits(const FingerCondition& c, const FingerShape& s, double gap, double& error_deg, double& margin) {
  bool fit = true;
  double worst = 0;
  margin = 1;
  auto check = [&](double target, double measured, double tolerance) {
    const double d = std::fabs(target - measured);
    fit = fit && d < tolerance;  // strict, as the paper writes it
    worst = greater(worst, d);
    margin = lesser(margin, clip(1 - d / tolerance));
  };
  for (int k = 0; k < 3; ++k)
    if (c.flex[k]) check(*c.flex[k], s.flex[k], c.flex_tolerance[k]);
  if (c.spread) check(*c.spread, s.spread, c.spread_tolerance);
  if (c.curl) check(*c.curl, s.curl, c.curl_tolerance);
  if (c.gap) check(*c.gap, gap, c.gap_tolerance);
  error_deg = worst * kRadToDeg;
  return fit;
}

bool state_fits(const FingerCondition& c, const HandShape& h, int finger, double& margin) {
  margin = -1;
  if (!h.states.valid) return false;
  const int measured = finger == 0 ? int(h.states.thumb.state) : int(h.states.fingers[finger].state);
  const double* margins = finger == 0 ? h.states.thumb.margin.data() : h.states.fingers[finger].margin.data();
  const unsigned valid = finger == 0 ? (1u << kThumbStates) - 1 : (1u << kFingerStates) - 1;
  for (unsigned bits = c.state_mask & valid; bits; bits &= bits - 1)
    margin = greater(margin, margins[__builtin_ctz(bits)]);
  return (c.state_mask >> measured) & 1u;
}

bool pointing_fits(const FingerCondition& c, const HandShape& h, int finger, double& margin) {
  margin = -1;
  if (!h.up) return false;
  const double along = std::clamp(h.direction[finger].dot(*h.up), -1.0, 1.0);
  double off = 0;  // angle from the asked direction
  switch (*c.pointing) {
    case Pointing::Up:
      off = std::acos(along);
      break;
    case Pointing::Down:
      off = std::acos(-along);
      break;
    case Pointing::Sideways:
      off = std::fabs(std::asin(along));
      break;
  }
  margin = clip(1 - off / c.pointing_tolerance);
  return off < c.pointing_tolerance;
}

}  // namespace

bool finger_fits(const FingerCondition& c, const FingerShape& s, double gap, double& error_deg) {
  double margin;
  return angle_fits(c, s, gap, error_deg, margin);
}

bool gesture_fits(const DecodingGesture& g, const HandShape& shape, std::array<double, kFingers>& errors,
                  double* margin_out) {
  errors.fill(kNaN);
  bool fit = true;
  double margin = 1;
  for (int f = 0; f < kFingers; ++f) {
    if (!g.fingers[f]) continue;
    const FingerCondition& c = *g.fingers[f];
    double m;
    const bool angles = c.flex[0] || c.flex[1] || c.flex[2] || c.spread || c.curl || c.gap;
    if (angles && !shape.angles) {  // read without angles (ShapeDetail::States): cannot fit
      fit = false;
      margin = -1;
    } else if (angles) {
      fit = angle_fits(c, shape.fingers[f], shape.gap[f], errors[f], m) && fit;
      margin = lesser(margin, m);
    }
    if (c.state_mask) {
      fit = state_fits(c, shape, f, m) && fit;
      margin = lesser(margin, m);
    }
    if (c.pointing) {
      fit = pointing_fits(c, shape, f, m) && fit;
      margin = lesser(margin, m);
    }
  }
  if (g.pinch_max) {
    fit = fit && shape.pinch < *g.pinch_max;
    margin = lesser(margin, clip(1 - shape.pinch / *g.pinch_max));
  }
  if (margin_out) *margin_out = margin;
  return fit;
}

BestFit best_fit(const DecodingLibrary& lib, const HandShape& shape) {
  BestFit best;
  best.finger_error_deg.fill(kNaN);
  best.pinch = shape.pinch;
  best.margin = best.runner_up_margin = -1;
  if (!shape.valid) return best;
  std::array<double, kFingers> errors;
  const int count = int(lib.gestures.size());
  // Every gesture's margin is needed for the runner-up; the paper's search order decides the answer.
  double margins[64];
  std::vector<double> many;
  double* m = margins;
  if (count > 64) {
    many.resize(count);
    m = many.data();
  }
  for (int n = 1; n <= kFingers; ++n) {
    bool recorded = false;
    for (int i = lib.group_begin[n]; i < lib.group_begin[n + 1]; ++i) {
      const bool fit = gesture_fits(lib.gestures[i], shape, errors, &m[i]);
      if (recorded) continue;  // the paper's search has jumped to the n + 1 group; margins only
      ++best.gestures_examined;
      if (fit) {
        best.label = lib.gestures[i].label;
        best.gesture = i;
        best.fingers_matched = n;
        best.finger_error_deg = errors;
        recorded = true;  // jump to the n + 1 group
      }
    }
    // No FIT in this group: the literal reading goes on to the next group all the same.
  }
  // Runner-up: the best margin among gestures with another answer that the answer does not refine.
  int runner = -1;
  for (int i = 0; i < count; ++i) {
    if (i == best.gesture) continue;
    if (best.gesture >= 0 && (lib.gestures[best.gesture].refines[i] || lib.gestures[i].label == best.label)) continue;
    if (runner < 0 || m[i] > m[runner]) runner = i;
  }
  if (runner >= 0) {
    best.runner_up = lib.gestures[runner].label;
    best.runner_up_margin = m[runner];
  }
  if (best.gesture >= 0) {
    best.fit_margin = m[best.gesture];
    best.margin = best.fit_margin - std::fmax(0.0, best.runner_up_margin);
  } else {
    best.fit_margin = 0;
    best.margin = runner >= 0 ? std::fmin(0.0, best.runner_up_margin) : -1;
  }
  return best;
}

ShapeDetail shape_detail_for(const DecodingLibrary& lib) {
  for (const auto& g : lib.gestures)
    for (const auto& c : g.fingers)
      if (c && (c->flex[0] || c->flex[1] || c->flex[2] || c->spread || c->curl || c->gap)) return ShapeDetail::Full;
  return ShapeDetail::States;
}

void apply_min_margin(BestFit& fit, double min_margin) {
  if (fit.gesture < 0 || fit.margin >= min_margin) return;
  fit.label = kUnknownGesture;
  fit.gesture = -1;
  fit.fingers_matched = 0;
  fit.finger_error_deg.fill(kNaN);
}

}  // namespace gt::decode
