// The skin hand of make_hand_model --skin (issue 13 deliverable 4): one closed, smooth surface over the
// same skeleton as hand-bones.glb, from a signed-distance hand (tapered capsules per bone, palm from the
// metacarpals, thenar pad, wrist stub; smooth unions) polygonised by naive surface nets (Gibson 1998;
// vertices projected onto the surface, normals from the distance gradient); finger widths from
// hand-kinematics.md section 3 (Sancho fractions of hand breadth). Weights painted by distance to the bones
// with a Gaussian falloff, restricted to the nearest bone's neighbours in the joint tree so a finger never
// drags its neighbour. Deterministic: equal parameters give equal bytes.
#pragma once

#include "hand_model_bone_mesh.h"
#include "hand_model_layout.h"

#include "hand/joints.h"

#include <Imath/ImathBox.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace gt::handmodel {

struct SkinSpec {
  double cell_m = 0.0015;    // surface-nets grid spacing
  double falloff_m = 0.006;  // weight falloff (Gaussian sigma) beyond the nearest bone's distance
};

struct SkinMesh {
  MeshData mesh;                               // positions, normals (uvs, tangents empty)
  std::vector<std::array<uint8_t, 4>> joints;  // WebXR joint index per influence
  std::vector<std::array<float, 4>> weights;   // sum 1
};

namespace skin_detail {

using V = Imath::V3d;

struct Capsule {
  V a, b;
  double ra, rb;
  double flatten = 1.0;  // scale of the dorsal-palmar extent (1 round)
};

inline double smin(double a, double b, double k) {
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - h * h * k * 0.25;
}

inline double capsule_distance(const Capsule& c, const V& p, const V& dorsal) {
  const V ab = c.b - c.a;
  const double t = std::clamp((p - c.a).dot(ab) / ab.dot(ab), 0.0, 1.0);
  V d = p - (c.a + ab * t);
  if (c.flatten != 1.0) d = d + dorsal * (d.dot(dorsal) * (1.0 / c.flatten - 1.0));
  return d.length() - (c.ra + (c.rb - c.ra) * t);
}

// A bone segment for weight painting: it moves with `joint`.
struct Bone {
  V a, b;
  int joint;
};

inline double segment_distance(const Bone& s, const V& p) {
  const V ab = s.b - s.a;
  const double t = std::clamp((p - s.a).dot(ab) / std::max(ab.dot(ab), 1e-18), 0.0, 1.0);
  return (p - (s.a + ab * t)).length();
}

}  // namespace skin_detail

class SkinField {
 public:
  explicit SkinField(const HandLayout& L) {
    using namespace skin_detail;
    const auto& r = L.rest();
    const double s = L.sxz() * 1e-3;  // mm at HB 85 -> m
    dorsal_ = V(0, 0, -1);
    auto P = [&](int j) { return r[j].origin; };
    // Sancho widths (mm at HB 85): proximal, distal phalanx; middle phalanx between them.
    const double prox[4] = {19.5, 18.4, 17.3, 15.6}, dist[4] = {15.0, 15.3, 14.2, 12.7};
    for (int f = 1; f < 5; ++f) {
      const int b = finger_first_joint(f);
      std::vector<Capsule> chain;
      const double rp = 0.5 * prox[f - 1] * s, rd = 0.5 * dist[f - 1] * s, rm = 0.5 * (rp + rd);
      chain.push_back({P(b + 1), P(b + 2), rp, 0.5 * (rp + rm), 0.85});
      chain.push_back({P(b + 2), P(b + 3), 0.5 * (rp + rm), rm * 0.97, 0.85});
      const V tipdir = (P(b + 4) - P(b + 3)).normalized();
      chain.push_back({P(b + 3), P(b + 4) - tipdir * (rd * 0.9), rm * 0.95, rd * 0.9, 0.8});
      fingers_.push_back(chain);
      // Palm: the metacarpals, thick and flattened, up to the knuckles.
      palm_.push_back({P(b) + (P(b + 1) - P(b)) * 0.1, P(b + 1), 10.5 * s, 9.5 * s, 0.75});
    }
    {  // Thumb and its thenar pad.
      std::vector<Capsule> chain;
      const V tipdir = (P(4) - P(3)).normalized();
      chain.push_back({P(2), P(3), 10.0 * s, 9.0 * s, 0.85});
      chain.push_back({P(3), P(4) - tipdir * (8.0 * s), 9.0 * s, 8.0 * s, 0.8});
      fingers_.insert(fingers_.begin(), chain);
      palm_.push_back({P(1), P(2), 13.0 * s, 10.5 * s, 0.9});
      palm_.push_back({P(1), P(6) + (P(1) - P(6)) * 0.35, 12.0 * s, 10.0 * s, 0.8});  // thenar eminence
    }
    // Hypothenar edge and the carpus under the palm's heel; wrist and a forearm stub.
    palm_.push_back({P(20) + (P(21) - P(20)) * 0.15, P(21) + (P(20) - P(21)) * 0.2, 11.0 * s, 10.0 * s, 0.8});
    palm_.push_back({P(0) + V(0, 0.012, 0) * L.sy(), P(10) + (P(11) - P(10)) * 0.5, 20.0 * s, 18.0 * s, 0.62});
    wrist_ = {P(0) - V(0, 0.055, 0) * L.sy(), P(0) + V(0, 0.012, 0) * L.sy(), 26.0 * s, 25.0 * s, 0.66};

    // Bones for the weights: every joint with a child (segment joint -> child), the wrist's stub.
    for (int j = 1; j < kJointCount; ++j) {
      const int f = j <= 4 ? 0 : (j - 5) / 5 + 1;
      const int last = finger_first_joint(f) + finger_joint_count(f) - 1;
      if (j < last) bones_.push_back({P(j), P(j + 1), j});
    }
    bones_.push_back({wrist_.a, P(0), kWrist});
  }

  double operator()(const Imath::V3d& p) const {
    using namespace skin_detail;
    double palm = capsule_distance(wrist_, p, dorsal_);
    for (const Capsule& c : palm_) palm = smin(palm, capsule_distance(c, p, dorsal_), 0.010);
    double d = palm;
    for (const auto& chain : fingers_) {
      double f = 1e9;
      for (const Capsule& c : chain) f = smin(f, capsule_distance(c, p, dorsal_), 0.003);
      d = smin(d, f, 0.006);
    }
    return d;
  }

  Imath::V3d gradient(const Imath::V3d& p, double h) const {
    using V = Imath::V3d;
    const V ex(h, 0, 0), ey(0, h, 0), ez(0, 0, h);
    return V((*this)(p + ex) - (*this)(p - ex), (*this)(p + ey) - (*this)(p - ey), (*this)(p + ez) - (*this)(p - ez)) /
           (2 * h);
  }

  const std::vector<skin_detail::Bone>& bones() const { return bones_; }

  // A box holding the whole surface: every capsule's end spheres, and `margin` around them. The surface
  // nets must not meet the box's faces, or the mesh is cut open there (a fixed box clipped the thumb's
  // tip and the wrist stub: 148 open edges, through which subsurface walks escaped).
  Imath::Box3d bounds(double margin) const {
    Imath::Box3d box;
    auto add = [&](const skin_detail::Capsule& c) {
      const double r = std::max(c.ra, c.rb) + margin;
      for (const Imath::V3d& e : {c.a, c.b}) {
        box.extendBy(e - Imath::V3d(r, r, r));
        box.extendBy(e + Imath::V3d(r, r, r));
      }
    };
    add(wrist_);
    for (const auto& c : palm_) add(c);
    for (const auto& chain : fingers_)
      for (const auto& c : chain) add(c);
    return box;
  }

 private:
  std::vector<std::vector<skin_detail::Capsule>> fingers_;
  std::vector<skin_detail::Capsule> palm_;
  skin_detail::Capsule wrist_;
  skin_detail::V dorsal_;
  std::vector<skin_detail::Bone> bones_;
};

// Naive surface nets over `field` in the box [lo, hi] with spacing h: one vertex per cell the surface
// crosses (mean of its edge crossings, then projected onto the surface), two triangles per crossed edge.
inline MeshData surface_nets(const SkinField& field, const Imath::V3d& lo, const Imath::V3d& hi, double h) {
  using V = Imath::V3d;
  const int nx = static_cast<int>(std::ceil((hi.x - lo.x) / h)) + 1,
            ny = static_cast<int>(std::ceil((hi.y - lo.y) / h)) + 1,
            nz = static_cast<int>(std::ceil((hi.z - lo.z) / h)) + 1;
  auto at = [&](int i, int j, int k) { return lo + V(i * h, j * h, k * h); };
  std::vector<double> f(static_cast<size_t>(nx) * ny * nz);
  auto fi = [&](int i, int j, int k) -> double& { return f[(static_cast<size_t>(k) * ny + j) * nx + i]; };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) fi(i, j, k) = field(at(i, j, k));
  MeshData m;
  std::unordered_map<size_t, uint32_t> cell_vertex;
  auto cell_key = [&](int i, int j, int k) { return (static_cast<size_t>(k) * ny + j) * nx + i; };
  static const int corner[8][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0},
                                   {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
  static const int edge[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                                  {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  for (int k = 0; k + 1 < nz; ++k)
    for (int j = 0; j + 1 < ny; ++j)
      for (int i = 0; i + 1 < nx; ++i) {
        double v[8];
        int inside = 0;
        for (int c = 0; c < 8; ++c) {
          v[c] = fi(i + corner[c][0], j + corner[c][1], k + corner[c][2]);
          inside += v[c] < 0;
        }
        if (inside == 0 || inside == 8) continue;
        V sum(0, 0, 0);
        int n = 0;
        for (const auto& e : edge) {
          const double a = v[e[0]], b = v[e[1]];
          if ((a < 0) == (b < 0)) continue;
          const double t = a / (a - b);
          const V pa = at(i + corner[e[0]][0], j + corner[e[0]][1], k + corner[e[0]][2]);
          const V pb = at(i + corner[e[1]][0], j + corner[e[1]][1], k + corner[e[1]][2]);
          sum += pa + (pb - pa) * t;
          ++n;
        }
        V p = sum / n;
        for (int it = 0; it < 3; ++it) {  // onto the surface
          const V g = field.gradient(p, 0.25 * h);
          const double g2 = g.dot(g);
          if (g2 < 1e-12) break;
          const V step = g * (field(p) / g2);
          if (step.length() > h) break;
          p -= step;
        }
        V nrm = field.gradient(p, 0.25 * h);
        nrm = nrm.length() > 0 ? nrm.normalized() : V(0, 0, 1);
        cell_vertex[cell_key(i, j, k)] = static_cast<uint32_t>(m.positions.size());
        m.positions.emplace_back(float(p.x), float(p.y), float(p.z));
        m.normals.emplace_back(float(nrm.x), float(nrm.y), float(nrm.z));
      }
  // Quads around each crossed grid edge (the four cells sharing it), wound so normals face outward.
  for (int k = 1; k + 1 < nz; ++k)
    for (int j = 1; j + 1 < ny; ++j)
      for (int i = 1; i + 1 < nx; ++i) {
        const double a = fi(i, j, k);
        for (int axis = 0; axis < 3; ++axis) {
          const int di = axis == 0, dj = axis == 1, dk = axis == 2;
          const double b = fi(i + di, j + dj, k + dk);
          if ((a < 0) == (b < 0)) continue;
          // The four cells around edge (i,j,k)->(+axis): offsets in the two other axes.
          int c[4][3];
          const int u = (axis + 1) % 3, w = (axis + 2) % 3;
          const int du[4] = {0, -1, -1, 0}, dw[4] = {0, 0, -1, -1};
          for (int q = 0; q < 4; ++q) {
            int o[3] = {i, j, k};
            o[u] += du[q];
            o[w] += dw[q];
            c[q][0] = o[0], c[q][1] = o[1], c[q][2] = o[2];
          }
          uint32_t id[4];
          bool ok = true;
          for (int q = 0; q < 4 && ok; ++q) {
            const auto it = cell_vertex.find(cell_key(c[q][0], c[q][1], c[q][2]));
            ok = it != cell_vertex.end();
            if (ok) id[q] = it->second;
          }
          if (!ok) continue;
          const bool flip = a < 0;  // inside -> outside along +axis
          if (flip) {
            m.indices.insert(m.indices.end(), {id[0], id[1], id[2], id[0], id[2], id[3]});
          } else {
            m.indices.insert(m.indices.end(), {id[0], id[2], id[1], id[0], id[3], id[2]});
          }
        }
      }
  // Wind every triangle by the field's outward normal (robust whatever the axis orientation above).
  for (size_t t = 0; t < m.indices.size(); t += 3) {
    const Imath::V3f& p0 = m.positions[m.indices[t]];
    const Imath::V3f fn = (m.positions[m.indices[t + 1]] - p0).cross(m.positions[m.indices[t + 2]] - p0);
    const Imath::V3f n = m.normals[m.indices[t]] + m.normals[m.indices[t + 1]] + m.normals[m.indices[t + 2]];
    if (fn.dot(n) < 0) std::swap(m.indices[t + 1], m.indices[t + 2]);
  }
  return m;
}

// Joint tree neighbours of joint j (itself, its parent, its children): the bones a vertex near j may follow.
inline bool near_in_tree(int a, int b) {
  if (a == b) return true;
  if (joint_parent(a) == b || joint_parent(b) == a) return true;
  return false;
}

inline SkinMesh make_skin(const HandLayout& L, const SkinSpec& spec = SkinSpec{}) {
  const SkinField field(L);
  const Imath::Box3d box = field.bounds(3 * spec.cell_m);
  SkinMesh out;
  out.mesh = surface_nets(field, box.min, box.max, spec.cell_m);
  const auto& bones = field.bones();
  for (const Imath::V3f& pf : out.mesh.positions) {
    const Imath::V3d p(pf.x, pf.y, pf.z);
    std::vector<double> d(bones.size());
    size_t nearest = 0;
    for (size_t b = 0; b < bones.size(); ++b) {
      d[b] = skin_detail::segment_distance(bones[b], p);
      if (d[b] < d[nearest]) nearest = b;
    }
    std::vector<std::pair<double, int>> cand;  // (weight, joint)
    for (size_t b = 0; b < bones.size(); ++b) {
      if (!near_in_tree(bones[b].joint, bones[nearest].joint)) continue;
      const double x = (d[b] - d[nearest]) / spec.falloff_m;
      cand.push_back({std::exp(-x * x), bones[b].joint});
    }
    std::stable_sort(cand.begin(), cand.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    cand.resize(std::min<size_t>(cand.size(), 4));
    // Influences below 1e-4 of the strongest are dropped (a zero weight must not name a joint: glTF validator).
    while (cand.size() > 1 && cand.back().first < 1e-4 * cand.front().first) cand.pop_back();
    double sum = 0;
    for (auto& c : cand) sum += c.first;
    std::array<uint8_t, 4> j{0, 0, 0, 0};
    std::array<float, 4> w{0, 0, 0, 0};
    for (size_t k = 0; k < cand.size(); ++k) {
      j[k] = static_cast<uint8_t>(cand[k].second);
      w[k] = static_cast<float>(cand[k].first / sum);
    }
    out.joints.push_back(j);
    out.weights.push_back(w);
  }
  return out;
}

}  // namespace gt::handmodel
