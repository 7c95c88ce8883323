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

// Two squares in one skin, their triangles interleaved (A0 B0 A1 B1): what holds still over the shutter is
// Embree's refitted part, what moves its motion-blurred part. Hits report mesh triangles either way, at
// the same distance and barycentrics as a skin that holds still entirely, and the subsurface walk's
// "never this triangle" names mesh triangles too.
SceneGeometry two_squares() {
  SceneGeometry g;
  Mesh m;
  m.name = "skin";
  m.positions = {V3f(-3, -1, 0), V3f(-1, -1, 0), V3f(-1, 1, 0), V3f(-3, 1, 0),
                 V3f(1, -1, 0),  V3f(3, -1, 0),  V3f(3, 1, 0),  V3f(1, 1, 0)};
  m.normals.assign(8, V3f(0, 0, 1));
  m.indices = {0, 1, 2, 4, 5, 6, 0, 2, 3, 4, 6, 7};
  g.meshes.push_back(m);
  MeshInstance inst;
  inst.mesh = 0;
  inst.deforms = true;
  inst.vertex_joint = {1, 1, 1, 1, 2, 2, 2, 2};
  g.instances.push_back(inst);
  return g;
}

TEST(Deforming, StillTrianglesOfAMovingSkinAreHitAsWithoutMotionBlur) {
  EmbreeDevice device;
  const SceneGeometry g = two_squares();
  const auto& p = g.meshes[0].positions;
  const std::vector<V3f> n(8, V3f(0, 0, 1));
  std::vector<V3f> b_moved = p;  // square B (vertices 4..7) moves +2 in x, square A holds still
  for (int k = 4; k < 8; ++k) b_moved[k].x += 2.0f;
  std::vector<V3f> a_moved = p;  // the other way round
  for (int k = 0; k < 4; ++k) a_moved[k].x -= 2.0f;
  TracingScene still(device, g), split(device, g);
  still.set_deformed_vertices(0, {p}, {n});
  still.set_instance_transforms({{Imath::M44d()}});
  for (int round = 0; round < 3; ++round) {  // B moves; then A moves (the parts regroup); then B again
    const bool b_moves = round != 1;
    split.set_deformed_vertices(0, {p, b_moves ? b_moved : a_moved}, {n, n});
    split.set_instance_transforms({{Imath::M44d()}});
    const float sx = b_moves ? 1.0f : -1.0f;  // the moving square's side
    for (float x = 0.05f; x < 2.0f; x += 0.1f)
      for (float y : {-0.7f, 0.3f, 0.8f})
        for (float t : {0.0f, 0.4f, 1.0f}) {
          // The still square: exactly as in the skin that holds still.
          const Ray r = down(-sx * (1 + x), y, t);
          const auto a = still.intersect(r), b = split.intersect(r);
          ASSERT_TRUE(a && b) << round << " " << x << " " << y;
          EXPECT_EQ(a->prim, b->prim);
          EXPECT_EQ(a->t, b->t);
          EXPECT_EQ(a->u, b->u);
          EXPECT_EQ(a->v, b->v);
          // The moving square at time t: a mesh triangle that contains the point.
          const Ray m = down(sx * (1 + x + 2.0f * t), y, t);
          const auto h = split.intersect(m);
          ASSERT_TRUE(h) << round << " " << x << " " << y << " " << t;
          EXPECT_EQ(h->prim % 2, b_moves ? 1u : 0u) << "A0 / A1 are mesh triangles 0 / 2, B0 / B1 1 / 3";
          EXPECT_EQ(h->prim >= 2, y > (b_moves ? x - 1 : 1 - x));  // the second triangle: above the diagonal
          const SurfacePoint sp = split.surface_point(h->instance, h->prim, h->u, h->v, t);
          EXPECT_NEAR(sp.p.x, m.org.x, 1e-5f);
          EXPECT_NEAR(sp.p.y, y, 1e-5f);
          EXPECT_EQ(split.hit_joint(h->instance, h->prim, h->u, h->v), b_moves ? 2 : 1);
          // Skipping the hit's own mesh triangle leaves nothing; skipping another one keeps the hit.
          EXPECT_FALSE(split.intersect_instance(m, 0, static_cast<int>(h->prim)));
          const auto k = split.intersect_instance(m, 0, static_cast<int>(h->prim ^ 1u));
          ASSERT_TRUE(k);
          EXPECT_EQ(k->prim, h->prim);
          EXPECT_FALSE(split.intersect_instance(r, 0, static_cast<int>(b->prim)));
          EXPECT_TRUE(split.occluded(m));
        }
    EXPECT_FALSE(split.intersect(down(sx * 3.5f, 0, 0.0f))) << "the moving square is not there yet";
  }
}

// One vertex of square B moves: its triangle B0 alone moves (a lone triangle among Embree's quads), B1 and
// square A hold still. Each is hit where it is at the ray's time, as its mesh triangle.
TEST(Deforming, ALoneMovingTriangleIsHitAsItsMeshTriangle) {
  EmbreeDevice device;
  const SceneGeometry g = two_squares();
  const auto& p = g.meshes[0].positions;
  const std::vector<V3f> n(8, V3f(0, 0, 1));
  std::vector<V3f> moved = p;
  moved[5].y -= 1.0f;  // B0 = (4 5 6) stretches down to (3, -2)
  TracingScene still(device, g), split(device, g);
  still.set_deformed_vertices(0, {p}, {n});
  still.set_instance_transforms({{Imath::M44d()}});
  split.set_deformed_vertices(0, {p, moved}, {n, n});
  split.set_instance_transforms({{Imath::M44d()}});
  for (float t : {0.0f, 0.5f, 1.0f}) {
    const auto below = split.intersect(down(2.9f, -0.95f - 0.9f * t, t));  // inside B0 at time t
    ASSERT_TRUE(below) << t;
    EXPECT_EQ(below->prim, 1u);
    const SurfacePoint sp = split.surface_point(below->instance, below->prim, below->u, below->v, t);
    EXPECT_NEAR(sp.p.x, 2.9f, 1e-5f);
    EXPECT_NEAR(sp.p.y, -0.95f - 0.9f * t, 1e-5f);
    EXPECT_FALSE(split.intersect_instance(down(2.9f, -0.95f - 0.9f * t, t), 0, 1));
    for (float x : {-2.5f, -1.5f, 1.2f, 1.7f}) {  // square A and B1 (above B's diagonal)
      const auto a = still.intersect(down(x, 0.9f, t)), b = split.intersect(down(x, 0.9f, t));
      ASSERT_TRUE(a && b);
      EXPECT_EQ(a->prim, b->prim);
      EXPECT_EQ(a->t, b->t);
      EXPECT_EQ(a->u, b->u);
      EXPECT_EQ(a->v, b->v);
    }
  }
  EXPECT_FALSE(split.intersect(down(2.9f, -1.5f, 0.0f))) << "B0 has not stretched there yet";
}

}  // namespace
}  // namespace gt::render
