// Linear-blend and dual-quaternion skinning (render/skinning.h).
#include "render/skinning.h"

#include <Imath/ImathMatrixAlgo.h>
#include <Imath/ImathQuat.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <stdexcept>

namespace gt::render {
namespace {

using Imath::M44d;
using Imath::Quatd;
using Imath::V3d;

// A rigid motion with uniform scale as a unit dual quaternion (real q, dual d) plus the scale:
// p' = s * (p rotated by q) + t, t = 2 d q*.
struct DualQuat {
  Quatd q{0, 0, 0, 0}, d{0, 0, 0, 0};
  double scale = 0.0;
};

DualQuat to_dual_quat(const M44d& m) {
  M44d r = m;
  r[3][0] = r[3][1] = r[3][2] = 0;
  const double det = r.determinant();
  const double s = std::cbrt(det);
  DualQuat out;
  out.scale = s;
  if (std::abs(s) > 1e-300) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r[i][j] /= s;
  }
  out.q = Imath::extractQuat(r).normalized();
  const Quatd t(0, V3d(m[3][0], m[3][1], m[3][2]));
  // Imath: v * q.toMatrix44() = q v q* (Hamilton product), so p' = q p q* + t and d = t q / 2.
  out.d = (t * out.q) * 0.5;
  return out;
}

// The cofactor of the linear part (det * inverse transpose) applied to a normal, row vectors: rows a_i
// are the images of the axes, so the normal of the image plane of axes (1, 2) is a1 x a2, etc.
V3d cofactor_normal(const M44d& m, const V3d& n) {
  const V3d a0(m[0][0], m[0][1], m[0][2]), a1(m[1][0], m[1][1], m[1][2]), a2(m[2][0], m[2][1], m[2][2]);
  return a1.cross(a2) * n.x + a2.cross(a0) * n.y + a0.cross(a1) * n.z;
}

}  // namespace

int SkinWeights::dominant(size_t v) const {
  int best = 0;
  float bw = -1;
  for (int k = 0; k < per_vertex; ++k) {
    const float x = weight[v * per_vertex + k];
    if (x > bw) bw = x, best = joint[v * per_vertex + k];
  }
  return best;
}

long long normalise_skin_weights(SkinWeights& w) {
  const size_t n = w.vertex_count();
  for (size_t v = 0; v < n; ++v) {
    double sum = 0;
    for (int k = 0; k < w.per_vertex; ++k) {
      const float x = w.weight[v * w.per_vertex + k];
      if (!std::isfinite(x) || x < 0) return static_cast<long long>(v);
      sum += x;
    }
    if (!(sum > 0)) return static_cast<long long>(v);
    for (int k = 0; k < w.per_vertex; ++k)
      w.weight[v * w.per_vertex + k] = static_cast<float>(w.weight[v * w.per_vertex + k] / sum);
  }
  return -1;
}

void skin_vertices(const SkinWeights& w, const std::vector<M44d>& jm, SkinningMethod method,
                   const std::vector<Imath::V3f>& positions, const std::vector<Imath::V3f>& normals,
                   std::vector<Imath::V3f>& out_p, std::vector<Imath::V3f>& out_n) {
  const size_t n = positions.size();
  if (w.vertex_count() != n) throw std::invalid_argument("skin_vertices: weights and positions differ in count");
  if (!normals.empty() && normals.size() != n) throw std::invalid_argument("skin_vertices: normals count");
  for (uint16_t j : w.joint)
    if (j >= jm.size()) throw std::invalid_argument("skin_vertices: joint index out of range");
  out_p.resize(n);
  out_n.resize(normals.empty() ? 0 : n);
  std::vector<DualQuat> dq;
  if (method == SkinningMethod::DualQuaternion) {
    dq.reserve(jm.size());
    for (const M44d& m : jm) dq.push_back(to_dual_quat(m));
  }
  // Each vertex on its own (the same arithmetic in any order, so the result does not depend on the
  // thread count); blocks of 2048 vertices over TBB.
  const auto one = [&](size_t v) {
    const V3d p(positions[v].x, positions[v].y, positions[v].z);
    const V3d nn = normals.empty() ? V3d(0, 0, 1) : V3d(normals[v].x, normals[v].y, normals[v].z);
    const size_t base = v * w.per_vertex;
    if (method == SkinningMethod::Linear) {
      M44d m(0.0);
      for (int k = 0; k < w.per_vertex; ++k) {
        const double x = w.weight[base + k];
        if (x == 0) continue;
        const M44d& a = jm[w.joint[base + k]];
        for (int r = 0; r < 4; ++r)
          for (int c = 0; c < 4; ++c) m[r][c] += x * a[r][c];
      }
      V3d q;
      m.multVecMatrix(p, q);
      out_p[v] = Imath::V3f(float(q.x), float(q.y), float(q.z));
      if (!normals.empty()) {
        V3d t = cofactor_normal(m, nn);
        const double len = t.length();
        t = len > 0 ? t / len : nn;
        out_n[v] = Imath::V3f(float(t.x), float(t.y), float(t.z));
      }
      return;
    }
    // Dual quaternions: antipodality against the first influence, blend, normalise.
    Quatd bq(0, 0, 0, 0), bd(0, 0, 0, 0);
    double bs = 0;
    const Quatd& q0 = dq[w.joint[base]].q;
    for (int k = 0; k < w.per_vertex; ++k) {
      const double x = w.weight[base + k];
      if (x == 0) continue;
      const DualQuat& a = dq[w.joint[base + k]];
      const double sign = (a.q ^ q0) < 0 ? -1.0 : 1.0;
      bq += a.q * (x * sign);
      bd += a.d * (x * sign);
      bs += x * a.scale;
    }
    const double len = bq.length();
    bq = bq * (1.0 / len);
    bd = bd * (1.0 / len);
    const V3d t = ((bd * ~bq) * 2.0).v;
    // The vector part of 2 d q* ignores the blend's component of d along q (not a rigid motion).
    const V3d rp = (bq * Quatd(0, p * bs) * ~bq).v;
    const V3d out = rp + t;
    out_p[v] = Imath::V3f(float(out.x), float(out.y), float(out.z));
    if (!normals.empty()) {
      V3d rn = (bq * Quatd(0, nn) * ~bq).v;
      if (bs < 0) rn = -rn;
      rn.normalize();
      out_n[v] = Imath::V3f(float(rn.x), float(rn.y), float(rn.z));
    }
  };
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 2048), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t v = r.begin(); v < r.end(); ++v) one(v);
  });
}

}  // namespace gt::render
