// Finger and thumb states from positions (paper section 6 future work: real hands; docs/reference/hand-kinematics.md
// sections 4, 8 and 9). Beyond the paper's per-joint FIT, real landmarks need whole-finger states: a finger
// is straight, bent at the knuckle only (B's 90 degrees), hooked (X), half-curled (C, O) or curled; the thumb
// is out (L, thumbs-up, call, five), alongside the index (four, B, ASL A), across the palm (S, E) or touching
// the index tip (OK, F). Read from 3-D angles when the input has depth, from projection-invariant length
// ratios and joint order when it has none (2-D keypoints). Each state carries a signed margin: how far
// inside (> 0) or outside (< 0) its region the reading lies, in units of the region's stated tolerance.
#pragma once

#include "decode/landmark_order.h"
#include "decode/landmarks.h"

#include <array>
#include <string_view>

namespace gt::decode {

// Held: half-curled with its tip at the thumb tip, i.e. held down by the thumb (ASL 6 / W's pinky, a V whose
// thumb holds the ring and pinky, O's fingers): the thumb, not the finger, stops the curl.
// Together (the index only): straight, beside a straight middle finger with the tips no further apart than
// the knuckles (ASL U, H; crossed, R), where a V (two) spreads them.
enum class FingerState { Straight, KnuckleBent, Hooked, HalfCurled, Curled, Held, Together };
inline constexpr int kFingerStates = 7;
inline constexpr std::array<std::string_view, kFingerStates> kFingerStateNames = {
    "straight", "knuckle-bent", "hooked", "half-curled", "curled", "held", "together"};

// Tucked: under the folded fingers (ASL E, O), not on or beside them as in a fist.
enum class ThumbState { Out, Alongside, Across, Touching, Tucked };
inline constexpr int kThumbStates = 5;
inline constexpr std::array<std::string_view, kThumbStates> kThumbStateNames = {"out", "alongside", "across",
                                                                                "touching", "tucked"};

// The two numbers a finger's state is read from: x = reach, the tip's advance past the knuckle along the
// metacarpal ray (wrist -> knuckle) in units of that ray's length (2-D: both projected); y = the bend at
// PIP plus DIP, deg (3-D: the angle from the proximal phalanx to the PIP -> tip chord, about 0.76 of PIP +
// DIP flexion, robust to landmark noise; 2-D: the sum of the projected PIP and DIP angles).
struct FingerReading {
  double x = 0, y = 0;
  double thumb_gap = 0;  // tip to thumb tip, in wrist -> index knuckle units (3-D distance with depth)
  // Index only: the index -> middle tip offset along the index -> middle knuckle direction, in units of
  // the knuckles' distance (palm plane or image): about 1 for parallel fingers, < 0 crossed, 2-4 for a V.
  double spread_ratio = 0;
  std::array<double, kFingerStates> margin{};  // signed, per state; exactly one is >= 0
  FingerState state = FingerState::Straight;
};

// The thumb read in the palm plane (3-D: the palm frame's x-y plane; 2-D: the image), all lengths in units of
// the wrist -> index knuckle distance L: pinch = thumb tip to index tip (3-D distance when there is depth),
// angle = direction of thumb MCP -> tip against the index metacarpal ray (deg, + radial), reach = thumb tip
// to index knuckle, lateral = the tip's signed distance from the wrist -> index knuckle line (+ radial).
struct ThumbReading {
  double pinch = 0, angle = 0, reach = 0, lateral = 0;
  double bend = 0;  // 3-D: MCP + IP bend, the metacarpal against the MCP -> tip chord, deg (0 without depth)
  // How far the tip lies proximal of the folded fingers' mean PIP joint, along wrist -> middle knuckle in
  // units of that length (0 when no finger is folded).
  double below_pips = 0;
  std::array<double, kThumbStates> margin{};
  ThumbState state = ThumbState::Alongside;
};

struct StateReading {
  ThumbReading thumb;
  std::array<FingerReading, kFingers> fingers;  // [0] unused (the thumb has its own reading)
  bool planar = false;                          // read from 2-D (no depth)
  bool valid = false;
};

// Palm-frame landmarks (hand_shape: right hand, +z palmar) -> states. `planar`: the input has no depth
// (every z is 0); only the image x, y are then read.
StateReading read_states(const Landmarks& points, bool planar);

// Whether read_states can read these palm-frame landmarks (the lengths it divides by are not degenerate).
bool states_readable(const Landmarks& points, bool planar);

}  // namespace gt::decode
