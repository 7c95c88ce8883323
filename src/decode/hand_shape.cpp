// Angle recovery from landmark positions (paper sections 2 and 4; docs/reference/hand-kinematics.md sections 8-9).
// Each chain (thumb CMC->MCP->IP->tip, finger MCP->PIP->DIP->tip) is read against a base direction m and a
// palmar normal n: the first bone gives spread (rotation about n) then flexion A (about the spread-turned
// lateral axis), the next bones give hinge flexions B and C about that same axis. This is the inverse of
// the spread-then-flex forward kinematics the render side uses, so exact poses come back exactly.
#include "decode/hand_shape.h"
#include "common/math.h"

#include <cmath>

namespace gt::decode {
namespace {

using Imath::V3d;

bool normalise(V3d& v) {
  const double len = v.length();
  if (!(len > 1e-12)) return false;
  v /= len;
  return true;
}

double wrap(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a < -kPi) a += 2 * kPi;
  return a;
}

// One chain read against base direction m and palmar normal n (both unit, orthogonal).
FingerShape read_chain(const V3d& base, const V3d& p1, const V3d& p2, const V3d& p3, const V3d& m, const V3d& n) {
  FingerShape s;
  V3d u1 = p1 - base, u2 = p2 - p1, u3 = p3 - p2;
  if (!normalise(u1) || !normalise(u2) || !normalise(u3)) return s;
  const V3d lateral = m.cross(n);  // + radial; flexion about it turns m towards n
  const V3d q = u1 - n * u1.dot(n);
  if (q.length() > 1e-9) s.spread = std::atan2(q.dot(lateral), q.dot(m));
  // A against the spread-turned base direction q/|q|: atan2(u1.n, |q|) stays well defined as A nears 90 deg.
  s.flex[0] = std::atan2(u1.dot(n), q.length());
  // B and C: the hinge angle between consecutive bones, signed by the finger's lateral axis. Taking the
  // magnitude from the full cross product keeps a curled finger's angles stable when its spread (and with
  // it the spread-turned axis) is lost in tracker noise; exact poses with |spread| < 90 deg come back exactly.
  auto hinge = [&](const V3d& a, const V3d& b) {
    const V3d c = a.cross(b);
    const double angle = std::atan2(c.length(), a.dot(b));
    return c.dot(lateral) < 0 ? -angle : angle;
  };
  s.flex[1] = hinge(u1, u2);
  s.flex[2] = hinge(u2, u3);
  // A joint folded flat back on its parent reads near +-180 deg; no joint hyperextends past -90 deg
  // (docs/reference/hand-kinematics.md section 4), so anything beyond that is flexion that wrapped around.
  for (double& a : s.flex)
    if (a < -kPi / 2) a += 2 * kPi;
  return s;
}

// Direction angle in the palm plane, + radial from +y.
double plane_angle(const V3d& v) { return std::atan2(v.x, v.y); }

}  // namespace

namespace {
// The palm frame and, when it is valid, the landmarks in it (computed once: the handedness cue needs them).
PalmFrame palm_frame_with_local(const Landmarks& p, Landmarks& local) {
  PalmFrame f;
  f.origin = p[kWristLandmark];
  double size = 0;
  for (int finger = 1; finger < kFingers; ++finger) size += (p[chain_landmark(finger, 0)] - f.origin).length();
  size /= 4;
  V3d d = p[chain_landmark(2, 0)] - f.origin;
  V3d a = p[chain_landmark(1, 0)] - p[chain_landmark(4, 0)];
  if (!(size > 1e-12) || !std::isfinite(size) || !normalise(d)) return f;
  V3d r = a - d * a.dot(d);
  if (!normalise(r) || r.length() < 0.5) return f;
  f.radial = r;
  f.distal = d;
  f.palmar = r.cross(d);
  f.size = size;
  f.valid = true;
  // Handedness (which side is palmar): the thumb's CMC, MCP and IP sit palmar of the knuckle plane in
  // every pose, and curled fingers bend palmar. Sum both cues; a negative sum means a mirrored hand.
  local = to_palm_frame(p, f);
  double cue = 0;
  for (int k = 0; k < 3; ++k) cue += local[chain_landmark(0, k)].z;
  for (int finger = 1; finger < kFingers; ++finger)
    cue += 0.5 * (local[tip_landmark(finger)].z - local[chain_landmark(finger, 0)].z);
  if (cue < 0) {
    f.mirrored = true;
    f.palmar = -f.palmar;
    for (Imath::V3d& v : local) v.z = -v.z;  // exactly to_palm_frame with the flipped palmar axis
  }
  return f;
}
}  // namespace

PalmFrame palm_frame(const Landmarks& p) {
  Landmarks local;
  return palm_frame_with_local(p, local);
}

Landmarks to_palm_frame(const Landmarks& p, const PalmFrame& f) {
  Landmarks out;
  const double inv = 1.0 / f.size;
  for (int i = 0; i < kLandmarks; ++i) {
    const V3d v = p[i] - f.origin;
    out[i] = V3d(v.dot(f.radial), v.dot(f.distal), v.dot(f.palmar)) * inv;
  }
  return out;
}

bool is_planar(const Landmarks& points) {
  for (const V3d& v : points)
    if (v.z != 0) return false;
  return true;
}

HandShape hand_shape(const Landmarks& points, const std::optional<V3d>& up, ShapeDetail detail) {
  HandShape h;
  h.planar = is_planar(points);
  h.up = up;
  Landmarks p;
  h.frame = palm_frame_with_local(points, p);
  if (!h.frame.valid) return h;
  const bool angles = detail != ShapeDetail::States;
  const bool states = detail != ShapeDetail::Angles;
  // States read no angle of their own (finger_states.cpp reads bends from chords).
  const bool chains = angles;
  const V3d z(0, 0, 1);
  for (int finger = 1; finger < kFingers && chains; ++finger) {
    const V3d& base = p[chain_landmark(finger, 0)];
    V3d m = base;  // metacarpal direction: wrist to knuckle (the tracker gives no metacarpal base)
    if (!normalise(m)) return h;
    V3d n = z - m * z.dot(m);
    if (!normalise(n)) return h;
    h.fingers[finger] =
        read_chain(base, p[chain_landmark(finger, 1)], p[chain_landmark(finger, 2)], p[tip_landmark(finger)], m, n);
  }
  // Thumb: landmark 0 is the wrist centre, not the thumb's base (section 9), so its rest ray is fixed in the
  // palm frame instead: 45 deg radial of the index metacarpal in the palm plane, bending across the palm
  // (palmar normal tilted 45 deg towards the ulnar side: the thumb's axial rotation, section 6).
  if (chains) {
    V3d idx(p[chain_landmark(1, 0)].x, p[chain_landmark(1, 0)].y, 0);
    if (!normalise(idx)) return h;
    const double c = std::cos(kPi / 4), s = std::sin(kPi / 4);
    const V3d m(idx.x * c + idx.y * s, -idx.x * s + idx.y * c, 0);
    const V3d ulnar = z.cross(m);
    const V3d n = (z + ulnar).normalized();
    h.fingers[0] =
        read_chain(p[chain_landmark(0, 0)], p[chain_landmark(0, 1)], p[chain_landmark(0, 2)], p[tip_landmark(0)], m, n);
  }
  if (angles) {
    for (int finger = 0; finger < kFingers; ++finger) {
      const auto& f = h.fingers[finger].flex;
      h.fingers[finger].curl = finger == 0 ? f[1] + f[2] : f[0] + f[1] + f[2];
    }
    // Neighbour-relative spread (section 9) between the fingers' proximal phalanges. The thumb (MCP -> tip)
    // is measured against the index metacarpal ray instead: the thumb matters most when the index is curled,
    // and a curled proximal phalanx projects onto the palm plane as a few noisy millimetres.
    std::array<double, kFingers> dir{};
    for (int finger = 1; finger < kFingers; ++finger)
      dir[finger] = plane_angle(p[chain_landmark(finger, 1)] - p[chain_landmark(finger, 0)]);
    for (int finger = 1; finger + 1 < kFingers; ++finger) h.gap[finger] = wrap(dir[finger] - dir[finger + 1]);
    h.gap[0] = wrap(plane_angle(p[tip_landmark(0)] - p[chain_landmark(0, 1)]) - plane_angle(p[chain_landmark(1, 0)]));
    h.angles = true;
  }
  h.pinch = (p[tip_landmark(0)] - p[tip_landmark(1)]).length();
  if (states) {
    h.states = read_states(p, h.planar);
    if (!h.states.valid) return h;
  } else if (!states_readable(p, h.planar)) {
    return h;  // the same hands Full rejects
  }
  for (int finger = 0; finger < kFingers; ++finger) {
    V3d d = points[tip_landmark(finger)] - points[chain_landmark(finger, finger == 0 ? 1 : 0)];
    if (!normalise(d)) return h;
    h.direction[finger] = d;
  }
  h.valid = true;
  return h;
}

}  // namespace gt::decode
