// Finger and thumb states (see finger_states.h). Every threshold below is a geometric or anatomical
// boundary, not a value fitted to a data set; each says why. A state is a region bounded by these
// thresholds; its margin is the signed distance to the region's boundary divided by a stated scale and
// clipped to [-1, 1], combined with min (and), max (or) and negation (not), so that the regions tile the
// plane of readings and exactly one state has a margin >= 0.
#include "decode/finger_states.h"
#include "common/math.h"

#include <algorithm>
#include <cmath>

namespace gt::decode {
namespace {

// --- 3-D fingers: the bend at PIP + DIP (docs/reference/hand-kinematics.md sections 1, 4) and reach (below) ---
// The bend is read from the chord: the angle between the proximal phalanx (knuckle -> PIP) and the PIP -> tip
// chord, in the finger's flexion plane, not as the sum of the PIP and DIP hinge angles. Both say how far the
// finger bends beyond its knuckle and agree on exact poses up to a factor (below), but the hinge sum is the
// angle between the proximal and the distal phalanx, and the distal phalanx is the shortest bone (18 mm;
// 13 mm on a small hand), so every millimetre of landmark noise turns it by about 3-4 degrees: under 5 mm
// tracker jitter a straight finger's hinge sum spreads over -60..+100 deg (10th-90th percentile) and reads
// half-curled or hooked one time in five. The chord (45 mm) and the proximal phalanx (47 mm) turn about
// a third as much. Thresholds: the anatomical bounds below, expressed as chord angles by forward kinematics
// on the reference lengths (section 1) with DIP = 2/3 PIP coupling (section 4); the chord angle is then
// 0.76 of PIP + DIP for every finger (index 0.762, middle 0.754, ring 0.755, little 0.777).
// Straight below PIP + DIP = 50 deg: a relaxed extended finger rests at up to about 20-25 deg per joint
// (PIP 30 + DIP 20) -> chord 38 deg.
constexpr double kStraightBendDeg = 38;
// Fully bent (curled or hooked) from PIP + DIP = 100 deg: about half their combined range (PIP 0-100/110,
// DIP 0-90), between the half-curled C/O shapes (PIP ~45-60, DIP ~30-40) and a tight fist (PIP 91-105 +
// DIP 84-102, SteamVR squeeze pose) -> chord 76 deg.
constexpr double kCurledBendDeg = 76;
constexpr double kFlexScaleDeg = 23;  // margin 1 = 30 deg of PIP + DIP inside a boundary (a third of a joint's range)

// --- reach, and the 2-D reading from projection invariants ---
// Under weak perspective (a hand is small against its camera distance) ratios of parallel lengths survive
// projection: an extended finger is parallel to its metacarpal, so its reach (tip advance past the knuckle
// along the projected wrist -> knuckle ray, in units of that ray's projected length) is its length ratio
// (anatomy: index 92 / 90 mm, middle 103 / 95, ring 98 / 83, little 79 / 82, i.e. about 1), whatever the
// tilt. A curled finger folds its tip back to or behind the knuckle line (reach <= 0); and collinear joints
// stay collinear in any projection, so the projected bend at PIP + DIP of a straight finger is only noise.
constexpr double kStraightReach = 0.5;  // half an extended finger's reach: it points on along its metacarpal
constexpr double kCurledReach = 0.25;   // a quarter: the tip has come back to about the PIP's projected place
// A tip behind the knuckle line by more than a tenth of the metacarpal (9 mm, half a finger's thickness)
// cannot end a straight chain (MCP flexion stops at 90 deg): such a finger is curled even when its projected
// bend is small (a fist seen from the front or back folds its fingers along the line of sight).
constexpr double kFoldedBackReach = -0.1;
// Projected PIP + DIP bend below which the chain is straight: a relaxed straight finger's 20-25 deg per joint
// foreshortened, plus landmark noise on 18-30 mm phalanges (a few mm: about 10 deg).
constexpr double kStraightBend2dDeg = 35;
// Projected bend from which PIP + DIP are fully bent (the 3-D threshold less foreshortening of the
// distal phalanges, which point partly into the image when bent).
constexpr double kCurledBend2dDeg = 90;
constexpr double kReachScale = 0.25;
constexpr double kBend2dScaleDeg = 30;

// --- the thumb (in the palm plane; lengths in wrist -> index knuckle units L ~ 90 mm) ---
// Touching the index tip: tip landmarks sit at the very ends of the digits, and touching pads (OK, F) leave
// them up to about two pad lengths (2 x 20 mm) apart; a relaxed open hand keeps them 0.65 L or more apart.
constexpr double kTouchPinch = 0.45;
// Out: the thumb points radial of the index metacarpal, i.e. away from the palm (a thumb adducted against
// the index lies parallel to it, 0 deg; flexed across the palm, negative; thumbs-up, L, call and five open
// it 20-90 deg, docs/reference/hand-kinematics.md section 5; its rest axis is 45 deg) ...
constexpr double kOutAngleDeg = 0;
// ... and its tip stands clear of the index knuckle: a thumb folded alongside the fist (ASL A) ends within
// about its proximal phalanx length (37 mm = 0.4 L) of that knuckle.
constexpr double kOutReach = 0.4;
// ... and, with depth, it is straight: a thumb held out reads -20..+25 deg of MCP + IP flexion on real
// landmarks, a relaxed one rests at about 20 deg each (the render library's pointing hand: 40), a tucked one
// more; the bound MCP + IP = 35 deg is read from the chord as the fingers' bend is (the metacarpal against
// the MCP -> tip chord). No MCP-IP coupling is known for the thumb (their ranges, 0-55 and 0-80, are
// alike), so the bound is split equally: MCP 17.5 + IP 17.5 on the proximal 37 mm and distal 30 mm
// phalanges gives a chord angle of 25 deg (the pointing hand's 20 + 20: 29 deg); the margin scale, 15 deg
// of MCP + IP, is 11 deg of chord. Without depth the thumb's flexion (across the palm, towards the camera)
// does not project reliably.
constexpr double kOutStraightDeg = 25;
constexpr double kThumbBendScaleDeg = 11;
// Across the palm: the tip has crossed the wrist -> index knuckle line to the ulnar side (over the palm or
// the fingers); alongside: it stays on the radial side, laid against the index.
constexpr double kAcrossLateral = 0.0;
// Index and middle together or apart: fingers side by side are parallel, so their tips are about as far
// apart as their knuckles (a fingertip is narrower than a knuckle: U and H measure 0.6-0.7) or crossed
// (R: negative); fingers spread into a V diverge, the tips further apart than the knuckles (2-4). The
// boundary is parallel fingers, 1, with a quarter of it as scale. Ratios along one direction survive weak
// perspective, except with the palm edge-on: below a tenth of the index metacarpal the knuckles' spacing
// is not measurable and nothing is read as together.
constexpr double kTogetherRatio = 1.0;
constexpr double kTogetherScale = 0.25;
constexpr double kKnuckleSpacingMin = 0.1;
// Tucked under the folded fingers (ASL E: the fingertips rest on it; O: the fingers curve down to meet its
// tip) rather than on or beside them (a fist: across the middle phalanges, S, or beside the index, A). With
// the fingers folded the middle phalanges run back from the PIP joints, so a thumb lying on them ends
// within one middle phalanx of the PIP line: the middle finger's 32 mm over its 95 mm wrist -> knuckle
// distance is 0.34 (docs/reference/hand-kinematics.md section 1). Further back it is under the fingers.
constexpr double kTuckedBelowPip = 0.34;
constexpr double kTuckedScale = 0.1;       // 10 mm, half a finger's width
constexpr double kThumbLengthScale = 0.2;  // 18 mm, a fingertip's width
constexpr double kThumbAngleScaleDeg = 15;

// The flexion (deg) from bone a to chord b about the unit axis `lateral`: the angle between their projections
// onto the flexion plane (normal `lateral`), + = flexion. Only the in-plane part counts: a straight digit's
// landmark noise turns the chord sideways as much as along the plane, and a magnitude taken from the full
// cross product would read that sideways part as bend (under 5 mm jitter a straight thumb then read
// flexed past the out bound one time in seven). Nothing hyperextends past -90 deg (section 4), so a reading
// beyond that is flexion that wrapped around.
double chord_bend_deg(const Imath::V3d& a, const Imath::V3d& b, const Imath::V3d& lateral) {
  const Imath::V3d ap = a - lateral * a.dot(lateral), bp = b - lateral * b.dot(lateral);
  double angle = std::atan2(ap.cross(bp).dot(lateral), ap.dot(bp));
  if (angle < -kPi / 2) angle += 2 * kPi;
  return angle * kRadToDeg;
}

double clip(double m) { return std::clamp(m, -1.0, 1.0); }
double above(double v, double threshold, double scale) { return clip((v - threshold) / scale); }
double below(double v, double threshold, double scale) { return clip((threshold - v) / scale); }

using P2 = std::array<double, 2>;
P2 sub(const P2& a, const P2& b) { return {a[0] - b[0], a[1] - b[1]}; }
double dot(const P2& a, const P2& b) { return a[0] * b[0] + a[1] * b[1]; }
double cross(const P2& a, const P2& b) { return a[0] * b[1] - a[1] * b[0]; }
double length(const P2& a) { return std::hypot(a[0], a[1]); }
double angle_deg(const P2& a, const P2& b) { return std::atan2(cross(a, b), dot(a, b)) * kRadToDeg; }

// The five regions in the (reach x, bend y) plane, with two reach thresholds (lo < hi) and two bend
// thresholds: straight: x >= hi, y < bend_lo; knuckle-bent: x < hi, y < bend_lo (a straight chain that does
// not carry on along its metacarpal: bent at the knuckle, or pointing into or out of the image);
// half-curled: bend_lo <= y < bend_hi, x >= lo; hooked: y >= bend_hi, x >= lo (fully bent at PIP and DIP
// with the tip still ahead of the knuckle); curled: x < lo, y >= bend_lo (the tip has come back), or
// x < back whatever the bend; knuckle-bent is then also x >= back.
struct Regions {
  double back, lo, hi, bend_lo, bend_hi, x_scale, y_scale;
};

void classify(FingerReading& f, double x, const Regions& r, double touching) {
  const double straight_x = above(x, r.hi, r.x_scale);
  const double reach_x = above(x, r.lo, r.x_scale);
  const double low = below(f.y, r.bend_lo, r.y_scale), high = above(f.y, r.bend_hi, r.y_scale);
  const double mid = std::min(-low, -high);
  const double ahead = above(x, r.back, r.x_scale);
  auto& m = f.margin;
  m[int(FingerState::Straight)] = std::min(straight_x, low);
  m[int(FingerState::KnuckleBent)] = std::min({-straight_x, low, ahead});
  const double half = std::min(mid, reach_x);
  m[int(FingerState::HalfCurled)] = std::min(half, -touching);
  m[int(FingerState::Held)] = std::min(half, touching);
  m[int(FingerState::Hooked)] = std::min(high, reach_x);
  m[int(FingerState::Curled)] = std::min(-reach_x, std::max(-low, -ahead));
  f.state = FingerState(std::max_element(m.begin(), m.end()) - m.begin());
}

bool folded(FingerState s) {
  return s == FingerState::HalfCurled || s == FingerState::Hooked || s == FingerState::Curled || s == FingerState::Held;
}

void read_thumb(ThumbReading& t, const Landmarks& p, bool planar, double thumb_bend_deg,
                const std::array<FingerReading, kFingers>& fingers) {
  auto xy = [&](int i) { return P2{p[i].x, p[i].y}; };
  const P2 wrist = xy(kWristLandmark), index = xy(chain_landmark(1, 0)), pinky = xy(chain_landmark(4, 0));
  const P2 ray = sub(index, wrist);
  const double L = length(ray);
  if (!(L > 1e-12)) return;
  const P2 u{ray[0] / L, ray[1] / L};
  // Radial = away from the pinky knuckle: the same rule for right, left and mirrored hands, seen from either side.
  const double side = cross(u, sub(pinky, wrist)) < 0 ? 1.0 : -1.0;
  const P2 tip = xy(tip_landmark(0)), mcp = xy(chain_landmark(0, 1));
  t.lateral = side * cross(u, sub(tip, wrist)) / L;
  t.bend = thumb_bend_deg;
  t.reach = length(sub(tip, index)) / L;
  t.angle = side * angle_deg(u, sub(tip, mcp));
  if (planar) {
    t.pinch = length(sub(tip, xy(tip_landmark(1)))) / L;
  } else {
    const double L3 = (p[chain_landmark(1, 0)] - p[kWristLandmark]).length();
    t.pinch = (p[tip_landmark(0)] - p[tip_landmark(1)]).length() / L3;
  }
  const double touching = below(t.pinch, kTouchPinch, kThumbLengthScale);
  const double straight = planar ? 1.0 : below(thumb_bend_deg, kOutStraightDeg, kThumbBendScaleDeg);
  const double out = std::min({-touching, above(t.angle, kOutAngleDeg, kThumbAngleScaleDeg),
                               above(t.reach, kOutReach, kThumbLengthScale), straight});
  // Tucked under the folded fingers: with at least three fingers folded, the tip lies further proximal
  // of their PIP joints (along wrist -> middle knuckle, in units of that length) than kTuckedBelowPip.
  const P2 axis = sub(xy(chain_landmark(2, 0)), wrist);
  const double a2 = dot(axis, axis);
  int count = 0;
  double pip = 0;
  for (int f = 1; f < kFingers; ++f)
    if (folded(fingers[f].state)) {
      ++count;
      pip += dot(sub(xy(chain_landmark(f, 1)), wrist), axis);
    }
  t.below_pips = count > 0 && a2 > 1e-24 ? (pip / count - dot(sub(tip, wrist), axis)) / a2 : 0;
  const double tucked = std::min(count >= 3 ? 1.0 : -1.0, above(t.below_pips, kTuckedBelowPip, kTuckedScale));
  const double across = below(t.lateral, kAcrossLateral, kThumbLengthScale);
  // An if-else chain (out, tucked, touching, across, alongside): each state's margin is its own condition
  // and the negation of every earlier one, so exactly one is >= 0. Out already excludes touching.
  auto& m = t.margin;
  m[int(ThumbState::Out)] = out;
  m[int(ThumbState::Tucked)] = std::min(-out, tucked);
  m[int(ThumbState::Touching)] = std::min({-out, -tucked, touching});
  m[int(ThumbState::Across)] = std::min({-out, -tucked, -touching, across});
  m[int(ThumbState::Alongside)] = std::min({-out, -tucked, -touching, -across});
  t.state = ThumbState(std::max_element(m.begin(), m.end()) - m.begin());
}

}  // namespace

StateReading read_states(const Landmarks& p, bool planar) {
  StateReading s;
  s.planar = planar;
  auto xy = [&](int i) { return P2{p[i].x, p[i].y}; };
  const P2 wrist = xy(kWristLandmark);
  // Tip-to-thumb-tip distances in wrist -> index knuckle units, as the thumb's pinch (read_thumb).
  const double L =
      planar ? length(sub(xy(chain_landmark(1, 0)), wrist)) : (p[chain_landmark(1, 0)] - p[kWristLandmark]).length();
  if (!(L > 1e-12)) return s;
  for (int finger = 1; finger < kFingers; ++finger) {
    FingerReading& f = s.fingers[finger];
    f.thumb_gap = (planar ? length(sub(xy(tip_landmark(finger)), xy(tip_landmark(0))))
                          : (p[tip_landmark(finger)] - p[tip_landmark(0)]).length()) /
                  L;
    // Held by the thumb: the same contact bound as the thumb touching the index tip (kTouchPinch).
    const double touching = below(f.thumb_gap, kTouchPinch, kThumbLengthScale);
    if (planar) {
      const P2 mcp = xy(chain_landmark(finger, 0)), pip = xy(chain_landmark(finger, 1)),
               dip = xy(chain_landmark(finger, 2)), tip = xy(tip_landmark(finger));
      const P2 meta = sub(mcp, wrist);
      const double l2 = dot(meta, meta);
      if (!(l2 > 1e-24)) return s;
      f.x = dot(sub(tip, mcp), meta) / l2;
      f.y = std::fabs(angle_deg(sub(pip, mcp), sub(dip, pip))) + std::fabs(angle_deg(sub(dip, pip), sub(tip, dip)));
      classify(f, f.x,
               {kFoldedBackReach, kCurledReach, kStraightReach, kStraightBend2dDeg, kCurledBend2dDeg, kReachScale,
                kBend2dScaleDeg},
               touching);
    } else {
      // 3-D: the same reach, exact now (the palm frame's wrist -> knuckle ray), and the true PIP + DIP bend.
      // Not MCP flexion: a real curled finger's MCP reads 15-50 deg from landmarks (the knuckle landmark
      // sits on the bone's dorsal side), so only where the tip ends up tells curled from hooked.
      // The bend about the palm's flexion axis for this finger, lateral = m x n (n the palmar normal z made
      // orthogonal to the metacarpal ray m): the palm fixes it, so it stays put when a curled finger's own
      // spread is lost in noise; it ignores the finger's spread (up to 20-25 deg: under 10 % of its bend).
      const Imath::V3d m = p[chain_landmark(finger, 0)] - p[kWristLandmark];
      const double l2 = m.dot(m);
      if (!(l2 > 1e-24)) return s;
      f.x = (p[tip_landmark(finger)] - p[chain_landmark(finger, 0)]).dot(m) / l2;
      const Imath::V3d n = Imath::V3d(0, 0, l2) - m * m.z;  // (z - m^ (z . m^)) |m|^2
      f.y = chord_bend_deg(p[chain_landmark(finger, 1)] - p[chain_landmark(finger, 0)],
                           p[tip_landmark(finger)] - p[chain_landmark(finger, 1)], m.cross(n).normalized());
      classify(f, f.x,
               {kFoldedBackReach, kCurledReach, kStraightReach, kStraightBendDeg, kCurledBendDeg, kReachScale,
                kFlexScaleDeg},
               touching);
    }
  }
  // Index beside the middle finger (both straight): together, else it stays straight.
  {
    FingerReading& index = s.fingers[1];
    const FingerReading& middle = s.fingers[2];
    const P2 k = sub(xy(chain_landmark(2, 0)), xy(chain_landmark(1, 0)));
    const double spacing = length(k);
    double together = -1;
    if (spacing > kKnuckleSpacingMin * length(sub(xy(chain_landmark(1, 0)), wrist))) {
      index.spread_ratio = dot(sub(xy(tip_landmark(2)), xy(tip_landmark(1))), k) / (spacing * spacing);
      together = std::min(middle.margin[int(FingerState::Straight)],
                          below(index.spread_ratio, kTogetherRatio, kTogetherScale));
    }
    const double straight = index.margin[int(FingerState::Straight)];
    index.margin[int(FingerState::Straight)] = std::min(straight, -together);
    index.margin[int(FingerState::Together)] = std::min(straight, together);
    if (index.state == FingerState::Straight && together >= 0) index.state = FingerState::Together;
  }
  // The thumb's MCP + IP bend from the chord. Its flexion axis is the metacarpal's own (CMC -> MCP) crossed
  // with the direction it bends towards, n = z + ulnar of its rest ray (45 deg radial of the index
  // metacarpal; the thumb's axial rotation: hand_shape's thumb axes): the thumb abducts by up to 45 deg
  // either side of that ray, so unlike a finger's a fixed axis would be off by that much; its CMC flexion
  // stays far from 90 deg (0-40), so the cross product is well defined.
  double thumb_bend = 0;
  if (!planar) {
    Imath::V3d idx(p[chain_landmark(1, 0)].x, p[chain_landmark(1, 0)].y, 0);
    const Imath::V3d meta = p[chain_landmark(0, 1)] - p[chain_landmark(0, 0)];
    const double len = idx.length();
    if (len > 1e-12) {
      idx /= len;
      const double c = std::sqrt(0.5);
      const Imath::V3d m(c * (idx.x + idx.y), c * (idx.y - idx.x), 0), z(0, 0, 1);
      Imath::V3d lateral = meta.cross(z + z.cross(m));
      const double l = lateral.length();
      if (l > 1e-12 * meta.length())
        thumb_bend = chord_bend_deg(meta, p[tip_landmark(0)] - p[chain_landmark(0, 1)], lateral / l);
    }
  }
  read_thumb(s.thumb, p, planar, thumb_bend, s.fingers);
  s.valid = true;
  return s;
}

bool states_readable(const Landmarks& p, bool planar) {
  // Exactly the degenerate cases read_states gives up on.
  auto xy = [&](int i) { return P2{p[i].x, p[i].y}; };
  const P2 wrist = xy(kWristLandmark);
  const double L =
      planar ? length(sub(xy(chain_landmark(1, 0)), wrist)) : (p[chain_landmark(1, 0)] - p[kWristLandmark]).length();
  if (!(L > 1e-12)) return false;
  for (int finger = 1; finger < kFingers; ++finger) {
    if (planar) {
      const P2 meta = sub(xy(chain_landmark(finger, 0)), wrist);
      if (!(dot(meta, meta) > 1e-24)) return false;
    } else {
      const Imath::V3d m = p[chain_landmark(finger, 0)] - p[kWristLandmark];
      if (!(m.dot(m) > 1e-24)) return false;
    }
  }
  return true;
}

}  // namespace gt::decode
