// Skinning with analytic answers (issue 13): a vertex weighted 100% to one joint moves rigidly with it,
// weights that sum to 0.5 are normalised (not doubled), bad weights are found, and on a 90 degree twist
// dual-quaternion skinning keeps a tube's volume where linear blend skinning collapses it (measured).
#include "render/skinning.h"

#include <Imath/ImathMatrix.h>
#include <gtest/gtest.h>

#include <cmath>

namespace gt::render {
namespace {

using Imath::M44d;
using Imath::V3d;
using Imath::V3f;

M44d rigid(const V3d& axis, double angle, const V3d& pivot, const V3d& move = V3d(0, 0, 0)) {
  M44d to, r, back, t;
  to.setTranslation(-pivot);
  r.setAxisAngle(axis, angle);
  back.setTranslation(pivot + move);
  return to * r * back;
}

V3f apply(const M44d& m, const V3f& p) {
  V3d q;
  m.multVecMatrix(V3d(p.x, p.y, p.z), q);
  return V3f(float(q.x), float(q.y), float(q.z));
}

TEST(Skinning, FullWeightMovesRigidlyWithItsJoint) {
  SkinWeights w;
  w.per_vertex = 4;
  const std::vector<V3f> p = {V3f(0.1f, 0.2f, 0.3f), V3f(-0.4f, 0.0f, 0.05f)};
  const std::vector<V3f> n = {V3f(0, 0, 1), V3f(1, 0, 0)};
  w.joint = {1, 0, 0, 0, 0, 0, 0, 0};
  w.weight = {1, 0, 0, 0, 1, 0, 0, 0};
  const std::vector<M44d> jm = {rigid(V3d(0, 1, 0), 0.7, V3d(0.3, 0, 0), V3d(0.01, 0.02, 0)),
                                rigid(V3d(1, 1, 0).normalized(), -1.1, V3d(0, 0.1, 0), V3d(0, 0, 0.2))};
  for (SkinningMethod m : {SkinningMethod::Linear, SkinningMethod::DualQuaternion}) {
    std::vector<V3f> op, on;
    skin_vertices(w, jm, m, p, n, op, on);
    for (size_t i = 0; i < p.size(); ++i) {
      const M44d& j = jm[w.joint[4 * i]];
      EXPECT_NEAR((op[i] - apply(j, p[i])).length(), 0.0f, 1e-6f) << i;
      V3d nd;
      j.multDirMatrix(V3d(n[i].x, n[i].y, n[i].z), nd);
      EXPECT_NEAR((on[i] - V3f(float(nd.x), float(nd.y), float(nd.z))).length(), 0.0f, 1e-6f) << i;
    }
  }
}

TEST(Skinning, WeightsAreNormalisedNotDoubledAndBadOnesFound) {
  SkinWeights w;
  w.per_vertex = 4;
  w.joint = {0, 1, 0, 0};
  w.weight = {0.25f, 0.25f, 0, 0};  // sums to 0.5
  ASSERT_EQ(normalise_skin_weights(w), -1);
  EXPECT_FLOAT_EQ(w.weight[0], 0.5f);
  EXPECT_FLOAT_EQ(w.weight[1], 0.5f);
  const std::vector<M44d> jm = {M44d(), rigid(V3d(0, 0, 1), 0, V3d(0, 0, 0), V3d(1, 0, 0))};
  std::vector<V3f> op, on;
  skin_vertices(w, jm, SkinningMethod::Linear, {V3f(0, 0, 0)}, {}, op, on);
  EXPECT_NEAR(op[0].x, 0.5f, 1e-6f) << "halfway between a still joint and one moved by 1, not 1 (doubled)";
  for (const std::vector<float>& bad : {std::vector<float>{0, 0, 0, 0}, {0.5f, -0.1f, 0, 0}, {NAN, 1, 0, 0}}) {
    SkinWeights b;
    b.per_vertex = 4;
    b.joint = {0, 0, 0, 0, 0, 0, 0, 0};
    b.weight = {1, 0, 0, 0};
    b.weight.insert(b.weight.end(), bad.begin(), bad.end());
    EXPECT_EQ(normalise_skin_weights(b), 1);
  }
}

TEST(Skinning, DualQuaternionKeepsAPivotFixedUnderBlendedRotation) {
  // Both joints fix the pivot (rotations about the same axis through it): any blend must fix it too.
  SkinWeights w;
  w.per_vertex = 4;
  w.joint = {0, 1, 0, 0};
  w.weight = {0.5f, 0.5f, 0, 0};
  const V3d pivot(0.2, -0.1, 0.3);
  const std::vector<M44d> jm = {rigid(V3d(0, 0, 1), 0.3, pivot), rigid(V3d(0, 0, 1), 1.4, pivot)};
  std::vector<V3f> op, on;
  skin_vertices(w, jm, SkinningMethod::DualQuaternion, {V3f(0.2f, -0.1f, 0.3f)}, {}, op, on);
  EXPECT_NEAR((op[0] - V3f(0.2f, -0.1f, 0.3f)).length(), 0.0f, 1e-6f);
  // and a point off the pivot turns by the mean angle at its radius
  skin_vertices(w, jm, SkinningMethod::DualQuaternion, {V3f(0.3f, -0.1f, 0.3f)}, {}, op, on);
  EXPECT_NEAR((op[0] - apply(rigid(V3d(0, 0, 1), 0.85, pivot), V3f(0.3f, -0.1f, 0.3f))).length(), 0.0f, 1e-6f);
}

// A closed tube along X from 0 to 1, radius 0.1, weights blending joint 0 (x = 0) into joint 1 (x = 1)
// linearly; joint 1 twisted 90 degrees about the tube's axis. Enclosed volume by the divergence theorem.
TEST(Skinning, DualQuaternionKeepsVolumeOnA90DegreeTwistWhereLinearBlendCollapses) {
  const int rings = 41, seg = 48;
  std::vector<V3f> p;
  std::vector<uint32_t> idx;
  SkinWeights w;
  w.per_vertex = 4;
  for (int r = 0; r < rings; ++r) {
    const float x = float(r) / (rings - 1);
    for (int s = 0; s < seg; ++s) {
      const float a = 2.0f * float(M_PI) * s / seg;
      p.emplace_back(x, 0.1f * std::cos(a), 0.1f * std::sin(a));
      w.joint.insert(w.joint.end(), {0, 1, 0, 0});
      w.weight.insert(w.weight.end(), {1 - x, x, 0, 0});
    }
  }
  for (int r = 0; r + 1 < rings; ++r)
    for (int s = 0; s < seg; ++s) {
      const uint32_t a = r * seg + s, b = r * seg + (s + 1) % seg, c = a + seg, d = b + seg;
      idx.insert(idx.end(), {a, c, b, b, c, d});
    }
  // caps: centre vertices fully weighted to their end joint
  const uint32_t c0 = p.size(), c1 = c0 + 1;
  p.emplace_back(0, 0, 0);
  p.emplace_back(1, 0, 0);
  w.joint.insert(w.joint.end(), {0, 1, 0, 0, 1, 0, 0, 0});
  w.weight.insert(w.weight.end(), {1, 0, 0, 0, 1, 0, 0, 0});
  for (int s = 0; s < seg; ++s) {
    idx.insert(idx.end(), {c0, uint32_t(s), uint32_t((s + 1) % seg)});
    const uint32_t base = (rings - 1) * seg;
    idx.insert(idx.end(), {c1, base + (s + 1) % seg, base + s});
  }
  auto volume = [&](const std::vector<V3f>& q) {
    double v = 0;
    for (size_t t = 0; t < idx.size(); t += 3) {
      const V3d a(q[idx[t]].x, q[idx[t]].y, q[idx[t]].z), b(q[idx[t + 1]].x, q[idx[t + 1]].y, q[idx[t + 1]].z),
          c(q[idx[t + 2]].x, q[idx[t + 2]].y, q[idx[t + 2]].z);
      v += a.dot(b.cross(c)) / 6.0;
    }
    return v;
  };
  const double v0 = std::abs(volume(p));  // (the winding's sign is the same before and after)
  ASSERT_NEAR(v0, M_PI * 0.01 * 1.0, 0.002) << "a tube of radius 0.1 and length 1";
  const std::vector<M44d> jm = {M44d(), rigid(V3d(1, 0, 0), M_PI / 2, V3d(0, 0, 0))};
  std::vector<V3f> lbs, dqs, n;
  skin_vertices(w, jm, SkinningMethod::Linear, p, {}, lbs, n);
  skin_vertices(w, jm, SkinningMethod::DualQuaternion, p, {}, dqs, n);
  const double vl = std::abs(volume(lbs)) / v0, vd = std::abs(volume(dqs)) / v0;
  std::printf("90 deg twist of a tube: volume LBS %.4f, DQS %.4f of the rest volume\n", vl, vd);
  EXPECT_LT(vl, 0.90) << "LBS shrinks a twisted tube (its midsection radius falls to cos 45 deg)";
  EXPECT_NEAR(vd, 1.0, 0.01) << "DQS keeps the volume";
  // Midsection radius: LBS 0.1 * cos(45 deg) = 0.0707, DQS 0.1.
  const int mid = (rings / 2) * seg;
  EXPECT_NEAR(std::hypot(lbs[mid].y, lbs[mid].z), 0.1 * std::cos(M_PI / 4), 1e-4);
  EXPECT_NEAR(std::hypot(dqs[mid].y, dqs[mid].z), 0.1, 1e-5);
}

}  // namespace
}  // namespace gt::render
