// Deforming (skinned) instances in TracingScene (issue 13): world vertices per motion step become Embree
// vertex time steps, so a moving skin smears across the shutter (a ray at time t sees the surface where
// it is at t), a still one (one step, or equal steps) is hit exactly as without motion blur, shading
// reads the skinned normals, and the bone id is the dominant joint of the hit's nearest vertex.
#include "render/embree_scene.h"

#include <gtest/gtest.h>

namespace gt::render {
namespace {

using Imath::V3f;

SceneGeometry quad_geometry() {
  SceneGeometry g;
  Mesh m;
  m.name = "skin";
  m.positions = {V3f(-1, -1, 0), V3f(1, -1, 0), V3f(1, 1, 0), V3f(-1, 1, 0)};
  m.normals = {V3f(0, 0, 1), V3f(0, 0, 1), V3f(0, 0, 1), V3f(0, 0, 1)};
  m.indices = {0, 1, 2, 0, 2, 3};
  g.meshes.push_back(m);
  MeshInstance inst;
  inst.mesh = 0;
  inst.deforms = true;
  inst.vertex_joint = {3, 3, 7, 7};
  g.instances.push_back(inst);
  return g;
}

std::vector<V3f> shifted(const std::vector<V3f>& p, float dx) {
  std::vector<V3f> out = p;
  for (V3f& v : out) v.x += dx;
  return out;
}

Ray down(float x, float y, float time) {
  Ray r;
  r.org = V3f(x, y, 1);
  r.dir = V3f(0, 0, -1);
  r.time = time;
  return r;
}

TEST(Deforming, MovingSkinSmearsAcrossTheShutter) {
  EmbreeDevice device;
  const SceneGeometry g = quad_geometry();
  TracingScene scene(device, g);
  scene.set_instance_transforms({{Imath::M44d()}});
  const auto& p = g.meshes[0].positions;
  const std::vector<V3f> n(4, V3f(0, 0, 1));
  scene.set_deformed_vertices(0, {p, shifted(p, 2.0f)}, {n, n});  // moves +2 in x over the shutter
  scene.set_instance_transforms({{Imath::M44d()}});
  EXPECT_FALSE(scene.intersect(down(1.5f, 0, 0.0f))) << "not there yet at shutter open";
  EXPECT_TRUE(scene.intersect(down(1.5f, 0, 0.5f)));
  EXPECT_TRUE(scene.intersect(down(1.5f, 0, 1.0f)));
  EXPECT_FALSE(scene.intersect(down(-0.5f, 0, 1.0f))) << "gone by shutter close";
  const auto h = scene.intersect(down(1.5f, 0.2f, 0.75f));
  ASSERT_TRUE(h);
  const SurfacePoint sp = scene.surface_point(h->instance, h->prim, h->u, h->v, 0.75f);
  EXPECT_NEAR(sp.p.x, 1.5f, 1e-5f);
  EXPECT_NEAR(sp.p.y, 0.2f, 1e-5f);
  EXPECT_NEAR(sp.n.z, 1.0f, 1e-6f);
}

TEST(Deforming, StillSkinIsHitAsWithoutMotionBlur) {
  EmbreeDevice device;
  const SceneGeometry g = quad_geometry();
  TracingScene one(device, g), two(device, g);
  const auto& p = g.meshes[0].positions;
  const std::vector<V3f> q = shifted(p, 0.25f), n(4, V3f(0.6f, 0, 0.8f));
  one.set_deformed_vertices(0, {q}, {n});
  two.set_deformed_vertices(0, {q, q}, {n, n});
  one.set_instance_transforms({{Imath::M44d()}});
  two.set_instance_transforms({{Imath::M44d()}});
  for (float x = -0.9f; x < 1.3f; x += 0.1f)
    for (float t : {0.0f, 0.3f, 1.0f}) {
      const auto a = one.intersect(down(x, 0.1f, t)), b = two.intersect(down(x, 0.1f, t));
      ASSERT_EQ(bool(a), bool(b)) << x;
      if (!a) continue;
      EXPECT_EQ(a->t, b->t);
      const SurfacePoint sa = one.surface_point(a->instance, a->prim, a->u, a->v, t);
      const SurfacePoint sb = two.surface_point(b->instance, b->prim, b->u, b->v, t);
      EXPECT_NEAR((sa.p - sb.p).length(), 0.0f, 1e-6f);
      EXPECT_NEAR((sa.n - V3f(0.6f, 0, 0.8f)).length(), 0.0f, 1e-6f) << "shading reads the skinned normals";
    }
}

TEST(Deforming, BoneIdIsTheNearestVertexsDominantJoint) {
  EmbreeDevice device;
  const SceneGeometry g = quad_geometry();
  TracingScene scene(device, g);
  const std::vector<V3f> n(4, V3f(0, 0, 1));
  scene.set_deformed_vertices(0, {g.meshes[0].positions}, {n});
  scene.set_instance_transforms({{Imath::M44d()}});
  const auto lo = scene.intersect(down(0.1f, -0.9f, 0.5f)), hi = scene.intersect(down(-0.1f, 0.9f, 0.5f));
  ASSERT_TRUE(lo && hi);
  EXPECT_EQ(scene.hit_joint(lo->instance, lo->prim, lo->u, lo->v), 3);  // near vertices 0 / 1
  EXPECT_EQ(scene.hit_joint(hi->instance, hi->prim, hi->u, hi->v), 7);  // near vertices 2 / 3
}

}  // namespace
}  // namespace gt::render
