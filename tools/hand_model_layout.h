// Rest pose of the procedural skeletal hand written by make_hand_model: the 25 WebXR joint frames
// (docs/reference/hand-kinematics.md §1 Buchholz joint-centre lengths, §2 Buchholz layout + MANO palm arch and thumb
// placement, §5/§6 thumb frame) and a small forward-kinematics routine that follows the Skeleton
// convention of src/hand/skeleton.h (rest rotation, then spread about local Y, then flexion about -X),
// used to check fist / tuck / OK poses before the model is written.
#pragma once

#include "common/math.h"

#include "hand/joints.h"

#include <Imath/ImathVec.h>

#include <array>
#include <cmath>

namespace gt::handmodel {

struct HandModelParams {
  double hand_length_mm = 190.0;  // wrist crease to middle fingertip (Buchholz HL)
  double hand_breadth_mm = 85.0;  // across the MCPs (Buchholz HB)
  bool right = true;
};

// A joint frame in world space: origin and unit axes (column convention: p_world = origin + R p_local,
// R's columns are x, y, z). WebXR: -z along the bone toward the child, +y dorsal, x = y cross z.
struct Frame {
  Imath::V3d origin{0, 0, 0};
  Imath::V3d x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
  Imath::V3d to_world(const Imath::V3d& p) const { return origin + x * p.x + y * p.y + z * p.z; }
  Imath::V3d dir_to_world(const Imath::V3d& d) const { return x * d.x + y * d.y + z * d.z; }
  Imath::V3d to_local(const Imath::V3d& p) const {
    const Imath::V3d d = p - origin;
    return {d.dot(x), d.dot(y), d.dot(z)};
  }
  Imath::V3d dir_to_local(const Imath::V3d& d) const { return {d.dot(x), d.dot(y), d.dot(z)}; }
};

// Rodrigues rotation of v about unit axis a by angle (radians, right-hand rule).
inline Imath::V3d rotate_about(const Imath::V3d& v, const Imath::V3d& a, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return v * c + a.cross(v) * s + a * (a.dot(v) * (1.0 - c));
}

// Frame at `origin` whose -z points along `along` and whose +y is `dorsal_hint` made orthogonal.
inline Frame frame_along(const Imath::V3d& origin, const Imath::V3d& along, const Imath::V3d& dorsal_hint) {
  Frame f;
  f.origin = origin;
  f.z = -along.normalized();
  f.y = (dorsal_hint - f.z * dorsal_hint.dot(f.z)).normalized();
  f.x = f.y.cross(f.z);
  return f;
}

// Thumb tuning (degrees), chosen by forward kinematics so that the tuck lies over the curled fingers in
// front of the palm and the OK pose closes the pinch (see make_hand_model --check-poses). §6: the CMC
// frame is pronated so that CMC flexion sweeps across the palm and abduction (about local Y) lifts the
// thumb off it; the MCP and IP hinges are pronated less, so they curl the pulp toward the index.
struct ThumbLayout {
  double mc_radial_deg = 43.0;          // metacarpal direction: angle from the distal axis toward radial
  double mc_palmar_deg = 1.0;           // ... and elevation toward palmar (out of the palm plane)
  double cmc_pronation_deg = 35.0;      // CMC frame: nail turned from dorsal toward radial about the bone
  double phalanx_pronation_deg = 55.0;  // MCP / IP frames, same measure
  double mcp_rest_flex_deg = 0.0;       // small rest bends of MCP and IP about their flexion axes
  double ip_rest_flex_deg = 15.0;
  double cmc_radial_mm = 20.7;  // CMC position in H at HL 190 / HB 85 (MANO: 26.7, 23.4, 15.2)
  double cmc_distal_mm = 28.0;
  double cmc_palmar_mm = 18.0;
};

// Hand frame H (mm at HL 190 / HB 85): x radial, y distal, z palmar, origin the wrist joint centre.
// World: wrist at the origin, fingers +Y, palm facing +Z; right hand thumb on -X, left on +X.
class HandLayout {
 public:
  explicit HandLayout(const HandModelParams& p, const ThumbLayout& thumb = ThumbLayout{}) : p_(p), thumb_(thumb) {
    build();
  }
  const HandModelParams& params() const { return p_; }
  const std::array<Frame, kJointCount>& rest() const { return rest_; }
  // Joint-centre length from joint j to its child (tips: 0).
  double length(int j) const { return length_[j]; }
  // Scale factors from the reference hand (HL 190, HB 85).
  double sy() const { return p_.hand_length_mm / 190.0; }
  double sxz() const { return p_.hand_breadth_mm / 85.0; }
  // H (mm) -> world (m).
  Imath::V3d world_from_hand(const Imath::V3d& h_mm) const {
    return {(p_.right ? -1.0 : 1.0) * h_mm.x * sxz() * 1e-3, h_mm.y * sy() * 1e-3, h_mm.z * sxz() * 1e-3};
  }
  Imath::V3d world_dir_from_hand(const Imath::V3d& d) const {
    return Imath::V3d((p_.right ? -1.0 : 1.0) * d.x, d.y, d.z).normalized();
  }
  // +1 if a positive rotation about a finger's local Y moves it toward the thumb (Skeleton::radial_sign).
  double radial_sign() const {
    const Frame& f = rest_[flex_joint(1, 0)];
    const Imath::V3d tip_after = rotate_about(-f.z, f.y, 0.1);
    const Imath::V3d to_thumb = rest_[1].origin - f.origin;
    return (tip_after - (-f.z)).dot(to_thumb) > 0 ? 1.0 : -1.0;
  }

 private:
  void build() {
    using V = Imath::V3d;
    const V dorsal(0, 0, -1);
    for (auto& l : length_) l = 0.0;
    // Wrist: +Y dorsal (world -Z), -Z toward the middle finger (world +Y).
    rest_[kWrist] = frame_along(V(0, 0, 0), V(0, 1, 0), dorsal);

    // Fingers (§2): Buchholz 2-D layout 10 mm distal of the wrist centre (the MANO wrist sits ~10 mm
    // proximal of the distal crease: MANO middle MCP at 94.7 vs Buchholz 84.7), MANO arch depth.
    const double HL = p_.hand_length_mm, HB = p_.hand_breadth_mm;
    const double crease = 10.0;
    struct Ray {
      double cmc_x, mcp_x, mcp_y, cmc_z, mcp_z;
      double mc_a, mc_b;
      double pp, mp, dp;
    };
    const std::array<Ray, 4> rays = {{
        {10.7, 21.3, 84.9, 1.0, 3.8, 0.374, 0.126, 0.245, 0.143, 0.097},
        {0.0, 0.0, 84.7, 0.0, 0.0, 0.373, 0.0, 0.266, 0.170, 0.108},
        {-11.0, -17.5, 77.7, 1.5, 2.7, 0.336, 0.077, 0.244, 0.165, 0.107},
        {-19.0, -34.2, 69.9, 4.0, 8.8, 0.295, 0.179, 0.204, 0.117, 0.093},
    }};
    for (int f = 1; f <= 4; ++f) {
      const Ray& r = rays[f - 1];
      const int j0 = finger_first_joint(f);
      const V cmc = world_from_hand(V(r.cmc_x, 13.9 + crease, r.cmc_z));
      V mcp_guess = world_from_hand(V(r.mcp_x, r.mcp_y + crease, r.mcp_z));
      const double mc_len = std::hypot(r.mc_a * HL, r.mc_b * HB) * 1e-3;  // §1 footnote
      const V mc_dir = (mcp_guess - cmc).normalized();
      const V mcp = cmc + mc_dir * mc_len;
      // Fingers straight, in the palm plane, with a small natural spread: 40% of the metacarpal fan angle.
      const double fan = std::atan2(r.mcp_x - r.cmc_x, r.mcp_y - 13.9);
      const V ph_dir = world_dir_from_hand(V(std::sin(0.4 * fan), std::cos(0.4 * fan), 0.0));
      const std::array<double, 3> ph_len = {r.pp * HL * 1e-3, r.mp * HL * 1e-3, r.dp * HL * 1e-3};
      rest_[j0] = frame_along(cmc, mc_dir, dorsal);
      length_[j0] = mc_len;
      V at = mcp;
      for (int k = 0; k < 3; ++k) {
        rest_[j0 + 1 + k] = frame_along(at, ph_dir, dorsal);
        length_[j0 + 1 + k] = ph_len[k];
        at = at + ph_dir * ph_len[k];
      }
      rest_[j0 + 4] = rest_[j0 + 3];
      rest_[j0 + 4].origin = at;
    }

    // Thumb (§2 MANO CMC placement, §1 Buchholz lengths, §6 pronated frames).
    const double d2r = kPi / 180.0;
    const double a = thumb_.mc_radial_deg * d2r, b = thumb_.mc_palmar_deg * d2r;
    const V radial_world = world_dir_from_hand(V(1, 0, 0));
    // Frame along `dir` with +Y turned from dorsal toward radial-outward by `pronation` about the bone.
    auto pronated = [&](const V& origin, const V& dir, double pronation_deg) {
      Frame f = frame_along(origin, dir, dorsal);
      const double turn = (f.x.dot(radial_world) > 0 ? 1.0 : -1.0) * pronation_deg * d2r;
      f.y = rotate_about(f.y, -f.z, turn);
      f.x = f.y.cross(f.z);
      return f;
    };
    const V cmc = world_from_hand(V(thumb_.cmc_radial_mm, thumb_.cmc_distal_mm, thumb_.cmc_palmar_mm));
    const V mc_dir = world_dir_from_hand(V(std::sin(a) * std::cos(b), std::cos(a) * std::cos(b), std::sin(b)));
    rest_[1] = pronated(cmc, mc_dir, thumb_.cmc_pronation_deg);
    const std::array<double, 3> th_len = {0.251 * HL * 1e-3, 0.196 * HL * 1e-3, 0.158 * HL * 1e-3};
    const std::array<double, 2> bend = {thumb_.mcp_rest_flex_deg * d2r, thumb_.ip_rest_flex_deg * d2r};
    V at = cmc + mc_dir * th_len[0];
    V dir = mc_dir;
    length_[1] = th_len[0];
    for (int k = 0; k < 2; ++k) {
      // Rest bend = a flexion about the hinge's own -X (toward its palmar -Y).
      Frame f = pronated(at, dir, thumb_.phalanx_pronation_deg);
      dir = rotate_about(-f.z, -f.x, bend[k]);
      f = pronated(at, dir, thumb_.phalanx_pronation_deg);
      rest_[2 + k] = f;
      length_[2 + k] = th_len[1 + k];
      at = at + dir * th_len[1 + k];
    }
    rest_[4] = rest_[3];
    rest_[4].origin = at;
  }

  HandModelParams p_;
  ThumbLayout thumb_;
  std::array<Frame, kJointCount> rest_{};
  std::array<double, kJointCount> length_{};
};

// Per-finger angles in degrees (flex A, B, C; spread, + toward the radial/thumb side).
struct FingerDeg {
  double flex[3] = {0, 0, 0};
  double spread = 0;
};
using PoseDeg = std::array<FingerDeg, kFingerCount>;

// Forward kinematics (same convention as gt::Skeleton): child origin = parent origin + parent rotation *
// rest translation; joint rotation = parent * rest * Ry(spread * radial_sign) * Rx(-flex).
inline std::array<Frame, kJointCount> solve_pose(const HandLayout& layout, const PoseDeg& pose) {
  const auto& rest = layout.rest();
  const double rs = layout.radial_sign();
  const double d2r = kPi / 180.0;
  std::array<Frame, kJointCount> out = rest;
  for (int j = 1; j < kJointCount; ++j) {
    const int p = joint_parent(j);
    const Frame& rp = rest[p];
    const Frame& wp = out[p];
    // Rest frame of j expressed in the rest frame of its parent, then re-expressed under the posed parent.
    const Imath::V3d t = rp.to_local(rest[j].origin);
    Frame f;
    f.origin = wp.to_world(t);
    f.x = wp.dir_to_world(rp.dir_to_local(rest[j].x));
    f.y = wp.dir_to_world(rp.dir_to_local(rest[j].y));
    f.z = wp.dir_to_world(rp.dir_to_local(rest[j].z));
    // Which finger / flex slot does j drive?
    for (int finger = 0; finger < kFingerCount; ++finger) {
      for (int k = 0; k < 3; ++k) {
        if (flex_joint(finger, k) != j) continue;
        if (k == 0) {
          const double s = pose[finger].spread * d2r * rs;
          f.x = rotate_about(f.x, f.y, s);
          f.z = rotate_about(f.z, f.y, s);
        }
        const double fl = pose[finger].flex[k] * d2r;
        f.y = rotate_about(f.y, -f.x, fl);
        f.z = rotate_about(f.z, -f.x, fl);
      }
    }
    out[j] = f;
  }
  return out;
}

}  // namespace gt::handmodel
