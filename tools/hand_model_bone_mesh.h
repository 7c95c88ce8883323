// Procedural bone meshes for make_hand_model: lofted long bones (elliptical cross-section, shaft
// flaring about 1.5x into a wide base and a bicondylar head, rounded caps; distal phalanges taper to a
// tuft; docs/reference/hand-kinematics.md §3 diameters), rounded carpal bones, and the studio cyclorama prop.
// Every surface is a ring grid with smooth area-weighted normals, TEXCOORD_0 and TANGENT.
#pragma once

#include "common/math.h"

#include <Imath/ImathVec.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

namespace gt::handmodel {

struct MeshData {
  std::vector<Imath::V3f> positions, normals;
  std::vector<Imath::V2f> uvs;
  std::vector<Imath::V4f> tangents;
  std::vector<uint32_t> indices;
  void append(const MeshData& o) {
    const uint32_t base = static_cast<uint32_t>(positions.size());
    positions.insert(positions.end(), o.positions.begin(), o.positions.end());
    normals.insert(normals.end(), o.normals.begin(), o.normals.end());
    uvs.insert(uvs.end(), o.uvs.begin(), o.uvs.end());
    tangents.insert(tangents.end(), o.tangents.begin(), o.tangents.end());
    for (uint32_t i : o.indices) indices.push_back(base + i);
  }
  size_t triangle_count() const { return indices.size() / 3; }
};

// A (rings x (cols+1)) grid of points P(ring, col); col == cols repeats col 0 when `wrap` (the UV seam).
// Rings flagged as poles collapse to one point: their degenerate triangles are dropped and their
// normals are shared. `closed_solid`: winding is flipped if needed so the enclosed volume is positive
// (outward normals); otherwise `up_hint` chooses the side the first triangle's normal faces.
struct GridSpec {
  int rings = 2, cols = 1;
  bool wrap = true, first_pole = false, last_pole = false, closed_solid = true;
  Imath::V3d up_hint{0, 1, 0};
};

inline MeshData build_grid(const GridSpec& g, const std::function<Imath::V3d(int, int)>& point) {
  using V = Imath::V3d;
  const int R = g.rings, C = g.cols, W = C + 1;
  std::vector<V> p(static_cast<size_t>(R) * W);
  for (int r = 0; r < R; ++r)
    for (int c = 0; c <= C; ++c) p[r * W + c] = point(r, (g.wrap && c == C) ? 0 : c);
  // Welded vertex id for normal accumulation (seam and poles shared).
  auto weld = [&](int r, int c) {
    if ((r == 0 && g.first_pole) || (r == R - 1 && g.last_pole)) c = 0;
    if (g.wrap && c == C) c = 0;
    return r * W + c;
  };
  std::vector<uint32_t> idx;
  for (int r = 0; r + 1 < R; ++r)
    for (int c = 0; c < C; ++c) {
      const uint32_t a = r * W + c, b = r * W + c + 1, d = (r + 1) * W + c, e = (r + 1) * W + c + 1;
      if (!(r == 0 && g.first_pole)) idx.insert(idx.end(), {a, b, e});
      if (!(r + 1 == R - 1 && g.last_pole)) idx.insert(idx.end(), {a, e, d});
    }
  bool flip = false;
  if (g.closed_solid) {
    double vol = 0;
    for (size_t t = 0; t < idx.size(); t += 3) vol += p[idx[t]].dot(p[idx[t + 1]].cross(p[idx[t + 2]]));
    flip = vol < 0;
  } else {
    const V n = (p[idx[1]] - p[idx[0]]).cross(p[idx[2]] - p[idx[0]]);
    flip = n.dot(g.up_hint) < 0;
  }
  if (flip)
    for (size_t t = 0; t < idx.size(); t += 3) std::swap(idx[t + 1], idx[t + 2]);
  std::vector<V> acc(p.size(), V(0, 0, 0));
  for (size_t t = 0; t < idx.size(); t += 3) {
    const V n = (p[idx[t + 1]] - p[idx[t]]).cross(p[idx[t + 2]] - p[idx[t]]);  // area weighted
    for (int k = 0; k < 3; ++k) {
      const int v = static_cast<int>(idx[t + k]);
      acc[weld(v / W, v % W)] += n;
    }
  }
  MeshData m;
  for (int r = 0; r < R; ++r)
    for (int c = 0; c <= C; ++c) {
      V n = acc[weld(r, c)];
      n = n.length() > 0 ? n.normalized() : V(0, 1, 0);
      // Tangent along increasing u (columns), bitangent sign from increasing v (rings).
      const int rr = (r == 0 && g.first_pole) ? 1 : (r == R - 1 && g.last_pole) ? R - 2 : r;
      const int c0 = g.wrap ? (c + C - 1) % C : std::max(c - 1, 0);
      const int c1 = g.wrap ? (c + 1) % C : std::min(c + 1, C);
      V du = p[rr * W + c1] - p[rr * W + c0];
      V t = du - n * du.dot(n);
      if (t.length() < 1e-12) t = std::abs(n.x) < 0.9 ? n.cross(V(1, 0, 0)) : n.cross(V(0, 1, 0));
      t.normalize();
      const V dv = p[std::min(r + 1, R - 1) * W + c] - p[std::max(r - 1, 0) * W + c];
      const float w = (n.cross(t)).dot(dv) * (flip ? -1.0 : 1.0) >= 0 ? 1.0f : -1.0f;
      const V& q = p[r * W + c];
      m.positions.emplace_back(float(q.x), float(q.y), float(q.z));
      m.normals.emplace_back(float(n.x), float(n.y), float(n.z));
      m.uvs.emplace_back(float(c) / float(C), float(r) / float(R - 1));
      m.tangents.emplace_back(float(t.x), float(t.y), float(t.z), w);
    }
  m.indices = std::move(idx);
  return m;
}

// A long bone in its joint frame (metres): it runs along -Z from z = -start to z = -end, width along X,
// depth along Y (dorsal +Y).
struct LongBoneSpec {
  double start = 0, end = 0.04;
  double shaft_radius = 0.004;  // half the mid-shaft width
  double depth_ratio = 0.85;    // dorsal-palmar / radial-ulnar
  double palmar_flatten = 0.8;  // palmar half of the section is flatter than the dorsal half
  double base_flare = 1.5, head_flare = 1.4;
  double taper = 1.0;                       // shaft radius at the head end / at the base end (distal phalanx < 1)
  double base_cap = 0.35, head_cap = 0.75;  // cap length / end radius
  double condyle_notch = 0.25;              // intercondylar notch depth / head cap length
  double dorsal_bow = 0.015;                // centre-line bow toward dorsal / length
};

inline MeshData make_long_bone(const LongBoneSpec& s, int around = 32, int shaft_rings = 24, int cap_rings = 8) {
  using V = Imath::V3d;
  const double len = s.end - s.start;
  const double w = 0.22;
  auto shaft_scale = [&](double u) {  // u in [0,1] base -> head
    const double base = std::exp(-(u / w) * (u / w)), head = std::exp(-((1 - u) / w) * ((1 - u) / w));
    return (1.0 + (s.taper - 1.0) * u) * (1.0 + (s.base_flare - 1.0) * base + (s.head_flare - 1.0) * head);
  };
  const double r_base = s.shaft_radius * shaft_scale(0), r_head = s.shaft_radius * shaft_scale(1);
  const double c0 = s.base_cap * r_base, c1 = s.head_cap * r_head;
  const double shaft_len = len - c0 - c1;
  // Ring table: axial distance from the base pole, radius scale, cap progress for the notch.
  struct Ring {
    double axial, radius;
    double head_phi;
  };
  std::vector<Ring> rings;
  for (int k = 0; k <= cap_rings; ++k) {  // base pole -> base of shaft (quarter ellipse)
    const double phi = (kPi / 2) * k / cap_rings;
    rings.push_back({c0 * (1 - std::cos(phi)), r_base * std::sin(phi), -1});
  }
  for (int k = 1; k < shaft_rings; ++k) {
    const double u = double(k) / shaft_rings;
    rings.push_back({c0 + shaft_len * u, s.shaft_radius * shaft_scale(u), -1});
  }
  for (int k = 0; k <= cap_rings; ++k) {  // head: join -> pole
    const double phi = (kPi / 2) * k / cap_rings;
    rings.push_back({c0 + shaft_len + c1 * std::sin(phi), r_head * std::cos(phi), phi});
  }
  GridSpec g;
  g.rings = static_cast<int>(rings.size());
  g.cols = around;
  g.first_pole = g.last_pole = true;
  return build_grid(g, [&](int r, int c) {
    const Ring& ring = rings[r];
    const double th = 2 * kPi * c / around;
    const double cs = std::cos(th), sn = std::sin(th);
    double x = ring.radius * cs;
    double y = ring.radius * s.depth_ratio * sn * (sn < 0 ? s.palmar_flatten : 1.0);
    double axial = ring.axial;
    if (ring.head_phi >= 0) {
      // Bicondylar head: pull the middle of the end face back between two condyles.
      const double lateral = cs * std::cos(ring.head_phi);
      axial -= s.condyle_notch * c1 * std::sin(ring.head_phi) * std::exp(-(lateral / 0.35) * (lateral / 0.35));
    }
    const double u = axial / len;
    y += s.dorsal_bow * len * std::sin(kPi * u);
    return V(x, y, -(s.start + axial));
  });
}

// A rounded carpal bone: a squared-off ellipsoid with gentle deterministic lumps, given by a map from the unit
// sphere's parameters to final (joint-local) coordinates.
inline MeshData make_blob(const std::function<Imath::V3d(const Imath::V3d&)>& place, double lump_phase, int around = 24,
                          int rings = 16) {
  GridSpec g;
  g.rings = rings + 1;
  g.cols = around;
  g.first_pole = g.last_pole = true;
  return build_grid(g, [&](int r, int c) {
    const double phi = kPi * r / rings, th = 2 * kPi * c / around;
    const double lump = 1.0 + 0.07 * std::sin(2 * th + lump_phase) * std::sin(phi) * std::sin(phi) +
                        0.05 * std::cos(3 * phi + 1.7 * lump_phase);
    // Superellipsoid exponent < 1 squares the ellipsoid off: carpals are rounded blocks, not eggs.
    auto boxy = [](double v) { return std::copysign(std::pow(std::abs(v), 0.7), v); };
    const Imath::V3d unit(boxy(std::sin(phi) * std::cos(th)), boxy(std::sin(phi) * std::sin(th)), boxy(std::cos(phi)));
    return place(unit * lump);
  });
}

// Photo-studio cyclorama (world coordinates, metres): floor at `floor_y` from z_front back to the
// cove, a quarter-circle cove of radius `cove`, then the wall at z = wall_z up to `top`.
struct BackdropSpec {
  double floor_y = -0.02, wall_z = -0.25, cove = 0.15, z_front = 0.75, top = 0.75, half_width = 0.9;
};

inline MeshData make_cyclorama(const BackdropSpec& b, int cove_segments = 32, int floor_segments = 12,
                               int wall_segments = 12, int width_segments = 16) {
  using V = Imath::V3d;
  std::vector<Imath::V2d> profile;  // (z, y), front of the floor to the top of the wall
  const double z_cove = b.wall_z + b.cove, y_cove = b.floor_y + b.cove;
  for (int k = 0; k < floor_segments; ++k)
    profile.emplace_back(b.z_front + (z_cove - b.z_front) * k / floor_segments, b.floor_y);
  for (int k = 0; k < cove_segments; ++k) {
    const double a = (kPi / 2) * k / cove_segments;
    profile.emplace_back(z_cove - b.cove * std::sin(a), y_cove - b.cove * std::cos(a));
  }
  for (int k = 0; k <= wall_segments; ++k)
    profile.emplace_back(b.wall_z, y_cove + (b.top - y_cove) * k / wall_segments);
  GridSpec g;
  g.rings = static_cast<int>(profile.size());
  g.cols = width_segments;
  g.wrap = false;
  g.closed_solid = false;
  g.up_hint = V(0, 1, 0);  // the first triangle is on the floor: face up, toward the hand
  return build_grid(g, [&](int r, int c) {
    return V(-b.half_width + 2 * b.half_width * c / width_segments, profile[r].y, profile[r].x);
  });
}

}  // namespace gt::handmodel
