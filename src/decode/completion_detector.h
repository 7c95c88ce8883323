// Completion detection (paper sections 4-5): the decoder compares current and previous positions, follows
// each joint's direction of motion and signals a completed gesture when any joint reverses direction or
// stops. Rates are joint-angle rates (radians per observation), so the unit is independent of hand size.
#pragma once

#include "decode/hand_shape.h"

#include <array>

namespace gt::decode {

struct DetectorSettings {
  // A joint counts as moving once its rate exceeds this (deg per observation): the dead band that keeps
  // tracker noise from starting a movement.
  double moving_deg_per_frame = 0.5;
  // A moving joint has stopped when its rate falls below this fraction of its peak rate in the current
  // movement. Relative, so every joint of one eased movement stops at the same moment whatever its range.
  double stop_fraction = 0.1;
  // Weight of the newest rate in an exponential average of rates (1 = raw differences; lower for noisy
  // trackers, at the cost of about (1 - w) / w observations of delay).
  double smoothing = 1.0;
  // For noisy trackers: when > 0, a stop or reversal is only reported once the whole hand is quiet (the sum
  // of all joint rates below this fraction of its peak since the last snapshot), so a noise-only joint
  // cannot snapshot a hand in mid-motion. 0 = off (the paper's rule as written; exact input).
  double quiet_fraction = 0.0;
  // For noisy trackers (issue 16; StreamDecoder): when > 0, completions are read from the answers rather
  // than from joint rates. Every observation is decoded after a median of the last three observations per
  // coordinate (a single outlier frame cannot pass a 3-median), and a gesture is complete once one answer
  // has held in settle_frames - 1 of the last settle_frames observations, differs from the answer last
  // reported, and the hand was still at one of those observations (no digit moved by more than 4 noise
  // sigmas in 3 observations, the noise read from bone-length spread: stream_decoder.cpp); unknown must
  // hold, with the hand still, for 2 x settle_frames in a row (a moving hand passes through shapes that
  // are no gesture). 0 = the paper's detector above (joint stops, reversals, speed changes).
  int settle_frames = 0;
};

// Stop: a joint stopped. Reversal: a joint reversed direction. SpeedChange: a joint moving at a steady rate
// changed rate abruptly (by over 10 %) while still moving the same way, or a joint started while others
// moved steadily: with the paper's linear timing this is a gesture boundary that neither stops nor
// reverses any joint (e.g. four -> OK -> call: every moving joint carries on, the others start).
// Start: the first observation (issue 16). Before anything moves, the hand shown is a gesture already: the
// paper's Fig. 1 labels the hand it shows, and a counting demo that opens on a held fist shows "fist" from
// its first frame. If the hand is in fact mid-movement, the next completion replaces the label.
enum class CompletionCause { None, Stop, Reversal, SpeedChange, Start };

class CompletionDetector {
 public:
  explicit CompletionDetector(DetectorSettings settings = {});

  // One observation. Returns the cause when a completion is detected here: the change happened between
  // the previous observation and this one, so the previous shape is the completed gesture.
  CompletionCause observe(const HandShape& shape);
  void reset();

  static constexpr int kTrackedJoints = kFingers * 4;  // three flexions and the spread of each finger

 private:
  struct JointMotion {
    double value = 0, rate = 0, peak = 0;
    int sign = 0, steady = 0;
    bool moving = false;
  };
  DetectorSettings settings_;
  std::array<JointMotion, kTrackedJoints> joints_{};
  bool primed_ = false;
  bool pending_ = false;  // a stop or reversal waiting for the hand to become quiet
  CompletionCause pending_cause_ = CompletionCause::None;
  double hand_peak_ = 0;    // peak of the summed joint rates since the last snapshot
  double hand_floor_ = -1;  // their noise floor (-1: not yet seen)
};

}  // namespace gt::decode
