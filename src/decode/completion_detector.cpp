// Completion detector (paper section 4: "a finger changes its direction, or a finger stops moving").
// Per joint: rest -> moving above the dead band; moving -> stopped below stop_fraction of its peak rate;
// moving -> reversed when the rate changes sign and exceeds the dead band again; a steady rate that changes
// by over 10 %, or a joint starting while others move steadily, is a SpeedChange (linear timing only:
// eased or noisy rates are never steady). A finger's spread is only
// followed while its flexion A is below 45 deg: on a curled finger spread is ill-defined
// (docs/reference/hand-kinematics.md section 8), and dropping it silently there keeps it from faking a stop.
#include "decode/completion_detector.h"
#include "common/math.h"

#include <cmath>

namespace gt::decode {
namespace {
constexpr double kSpreadTrackedBelow = 45 * kDegToRad;
// Observations a rate must hold within 2 % to count as steady: three equal rates in a row, which an eased
// movement only shows around its peak, and never followed there by a 10 % jump.
constexpr int kSteady = 2;
}  // namespace

CompletionDetector::CompletionDetector(DetectorSettings settings) : settings_(settings) {}

void CompletionDetector::reset() {
  joints_ = {};
  primed_ = false;
  pending_ = false;
  hand_peak_ = 0;
  hand_floor_ = -1;
}

CompletionCause CompletionDetector::observe(const HandShape& shape) {
  std::array<double, kTrackedJoints> value;
  for (int f = 0; f < kFingers; ++f) {
    for (int k = 0; k < 3; ++k) value[4 * f + k] = shape.fingers[f].flex[k];
    value[4 * f + 3] = shape.fingers[f].spread;
  }
  if (!primed_) {
    for (int j = 0; j < kTrackedJoints; ++j) joints_[j].value = value[j];
    primed_ = true;
    return CompletionCause::Start;
  }
  const double moving = settings_.moving_deg_per_frame * kDegToRad;
  const double w = settings_.smoothing;
  bool stopped = false, reversed = false, kinked = false;
  double hand_speed = 0;
  bool steady_motion = false;  // some joint was moving at a constant rate (the paper's linear stepping)
  for (const JointMotion& m : joints_) steady_motion = steady_motion || (m.moving && m.steady >= kSteady);
  for (int j = 0; j < kTrackedJoints; ++j) {
    JointMotion& m = joints_[j];
    const bool flexion = j % 4 != 3;
    const double step = value[j] - m.value;
    m.value = value[j];
    if (j % 4 == 3 && std::fabs(shape.fingers[j / 4].flex[0]) > kSpreadTrackedBelow) {
      m.moving = false;
      m.rate = 0;
      continue;
    }
    m.rate = w * step + (1 - w) * m.rate;
    const double previous_rate = m.rate;
    m.rate = w * step + (1 - w) * m.rate;
    const double speed = std::fabs(m.rate);
    const int sign = m.rate > 0 ? 1 : -1;
    if (flexion) hand_speed += speed;
    if (!m.moving) {
      if (speed > moving) {
        m.moving = true;
        m.sign = sign;
        m.peak = speed;
        m.steady = 0;
        // A flexion joint starting abruptly (not easing in) while others move steadily: a gesture boundary
        // where the moving joints carry on.
        kinked = kinked || (flexion && steady_motion && speed > 3 * moving);
      }
      continue;
    }
    if (speed < settings_.stop_fraction * m.peak) {
      m.moving = false;
      stopped = true;
    } else if (sign != m.sign) {
      if (speed > moving) {
        reversed = true;
        m.sign = sign;
        m.peak = speed;
        m.steady = 0;
      } else {
        m.moving = false;
        stopped = true;
      }
    } else {
      const double change = std::fabs(m.rate - previous_rate);
      if (change <= 0.02 * std::fabs(previous_rate)) {
        ++m.steady;
      } else {
        if (flexion && m.steady >= kSteady && change > 0.1 * std::fabs(previous_rate)) kinked = true;
        m.steady = 0;
      }
      m.peak = std::fmax(m.peak, speed);
    }
  }
  const CompletionCause cause = reversed  ? CompletionCause::Reversal
                                : stopped ? CompletionCause::Stop
                                : kinked  ? CompletionCause::SpeedChange
                                          : CompletionCause::None;
  if (settings_.quiet_fraction <= 0) return cause;
  hand_peak_ = std::fmax(hand_peak_, hand_speed);
  // The noise floor of the summed rates: follows every new low at once, creeps up slowly otherwise.
  hand_floor_ = hand_floor_ < 0 ? hand_speed : std::fmin(hand_floor_ * 1.02 + 1e-9, hand_speed);
  if (cause != CompletionCause::None && !pending_) {
    pending_ = true;
    pending_cause_ = cause == CompletionCause::SpeedChange ? CompletionCause::Stop : cause;
  }
  if (pending_ && hand_speed < hand_floor_ + settings_.quiet_fraction * (hand_peak_ - hand_floor_)) {
    pending_ = false;
    hand_peak_ = hand_speed;
    return CompletionCause::Stop;  // the quiet hand itself is the snapshot
  }
  return CompletionCause::None;
}

}  // namespace gt::decode
