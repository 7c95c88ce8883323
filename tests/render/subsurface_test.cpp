// Random-walk subsurface scattering (render/subsurface.h) on scenes with known answers: an albedo-1
// object in a white furnace, a thick slab whose reflectance is the requested albedo (the inversion is a
// fit: the measured error is printed), a vanishing radius that becomes the diffuse base, energy bounds,
// and walks that never leave the object they entered.
#include "render/bsdf.h"
#include "render/embree_device.h"
#include "render/embree_scene.h"
#include "render/renderer.h"
#include "render/subsurface.h"
#include "render_test_scenes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace gt::render {
namespace {

using namespace testing;
using Imath::V3f;

Material skin(float albedo, const V3f& radius_m, float roughness = 0.5f, float ior = 1.4f) {
  Material m = diffuse(albedo, roughness);
  m.subsurface.enabled = true;
  m.subsurface.radius = radius_m;
  m.subsurface.ior = ior;
  return m;
}

// Mean weight of n walks entering the top face (y = h) of a box of half size h at its centre, with the
// cosine-weighted inward directions the entry lobe samples. Optionally records the worst exit: how far
// from the entered box's own surface an exit point lies.
struct WalkStats {
  V3f mean{0, 0, 0};
  double exited = 0;   // fraction of walks that left the object
  double off_box = 0;  // largest | max(|x|, |y|, |z|) - h | over exit points (0: on the box's surface)
  int wrong_instance = 0;
};

WalkStats walk_box(const TracingScene& scene, int inst, float h, const V3f& albedo, const V3f& radius, int n) {
  const MediumCoefficients medium = medium_coefficients(albedo, radius);
  // The entry point on the top face, off the face's diagonal, and its triangle.
  const V3f entry(0.3f * h, h, 0.1f * h);
  const auto top = scene.intersect(Ray{entry + V3f(0, h, 0), V3f(0, -1, 0), 0.0f, 2 * h, 0.5f});
  EXPECT_TRUE(top && top->instance == inst);
  if (!top) return {};
  WalkStats st;
  V3f sum(0, 0, 0);
  for (int i = 0; i < n; ++i) {
    PixelSampler sampler(7, 1, static_cast<uint32_t>(i % 1024), static_cast<uint32_t>(i / 1024), 0);
    sampler.set_dimension(0);
    const Imath::V2f u = sampler.next_2d();
    const float r = std::sqrt(u.x), phi = 6.2831853f * u.y;
    const V3f dir(r * std::cos(phi), -std::sqrt(std::max(0.0f, 1.0f - u.x)), r * std::sin(phi));
    uint32_t rays = 0;
    const auto exit = random_walk(scene, inst, top->prim, entry, dir, 0.5f, medium, sampler, 16, rays);
    if (!exit) continue;
    sum += exit->weight;
    st.exited += 1.0 / n;
    const V3f& p = exit->point.p;
    const float m = std::max({std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
    st.off_box = std::max(st.off_box, static_cast<double>(std::fabs(m - h)));
    if (exit->point.ng.dot(p) <= 0) ++st.wrong_instance;  // the normal must point out of the box
  }
  st.mean = sum / static_cast<float>(n);
  return st;
}

TEST(Subsurface, FitInvertsTheAlbedoEnds) {
  EXPECT_NEAR(single_scattering_albedo(1.0f), 1.0f, 1e-5f);
  EXPECT_NEAR(single_scattering_albedo(0.0f), 0.0f, 1e-3f);
  float prev = -1;
  for (float a = 0; a <= 1.0001f; a += 0.05f) {  // monotonic: a brighter surface scatters more
    const float s = single_scattering_albedo(a);
    EXPECT_GT(s, prev) << a;
    prev = s;
  }
}

// A slab 2 m wide and 1 m thick under a 1 mm mean free path is semi-infinite for the walk: the total
// diffuse reflectance of the walk alone must be the albedo asked for.
TEST(Subsurface, ThickSlabReflectanceMatchesRequestedAlbedo) {
  EmbreeDevice device;
  SceneGeometry g;
  add_object(g, make_box(1.0f), skin(0.5f, V3f(1e-3f)));
  TracingScene scene(device, g);
  scene.set_instance_transforms({{Imath::M44d()}});
  std::printf("slab reflectance of the random walk against the requested albedo (Chiang 2016 fit):\n");
  double worst = 0;
  for (float a : {0.05f, 0.2f, 0.4f, 0.6f, 0.8f, 0.95f}) {
    const WalkStats st = walk_box(scene, 0, 1.0f, V3f(a), V3f(1e-3f), 20000);
    const double rel = (st.mean.x - a) / a;
    worst = std::max(worst, std::fabs(rel));
    std::printf("  albedo %.2f: reflectance %.4f (%+.2f%%)\n", a, st.mean.x, 100 * rel);
    EXPECT_NEAR(st.mean.x, a, 0.05 * a) << a;
    EXPECT_NEAR(st.mean.y, st.mean.x, 1e-5) << "grey medium, channels alike";
  }
  std::printf("  worst relative error %.2f%%\n", 100 * worst);
  // Per channel: a red-scattering medium keeps each channel's albedo.
  const V3f albedo(0.8f, 0.5f, 0.3f);
  const WalkStats st = walk_box(scene, 0, 1.0f, albedo, V3f(4e-3f, 1.5e-3f, 0.8e-3f), 20000);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(st.mean[c], albedo[c], 0.05 * albedo[c]) << c;
}

// Confinement: a box entered from the top with a smaller box inside it (a bone in a finger) and another
// touching its side. Every walk must leave through the entered box's own surface.
TEST(Subsurface, WalkNeverExitsIntoAnotherObject) {
  EmbreeDevice device;
  SceneGeometry g;
  add_object(g, make_box(0.01f), skin(0.9f, V3f(5e-3f)));                             // the skin, entered
  add_object(g, make_box(0.004f), diffuse(0.5f));                                     // a bone inside it
  add_object(g, make_box(0.01f), diffuse(0.5f), translate(0.02, 0, 0));               // a neighbour touching it
  add_object(g, make_box(0.003f), skin(0.9f, V3f(5e-3f)), translate(0.0, 0.005, 0));  // SSS object inside too
  TracingScene scene(device, g);
  scene.set_instance_transforms({{Imath::M44d()}, {Imath::M44d()}, {translate(0.02, 0, 0)}, {translate(0, 0.005, 0)}});
  const WalkStats st = walk_box(scene, 0, 0.01f, V3f(0.9f), V3f(5e-3f), 4000);
  EXPECT_GT(st.exited, 0.5);    // most walks come back out (albedo 0.9)
  EXPECT_LT(st.off_box, 2e-6);  // and every exit lies on the entered box's surface
  EXPECT_EQ(st.wrong_instance, 0);
}

// radius -> 0: the walk ends where it began and the surface becomes the diffuse base under the same coat.
// With ior 1.5 the coat is the glTF dielectric's (F0 0.04), so the two materials differ only by the walk.
TEST(Subsurface, VanishingRadiusConvergesToTheDiffuseBase) {
  auto render_mean = [](const Material& m) {
    SceneGeometry g;
    add_object(g, make_sphere(0.05f), m);
    RenderParts p = basic_parts(24, 24, 64);
    set_constant_environment(p, 0.2f);
    AreaLightDesc a = area_light({0.3f, 0.3f, 0.3f}, {0, 0, 0}, {0.1f, 0.1f}, 20.0f);
    p.lights.areas.push_back(a);
    p.camera.position = {0, 0, 0.3};
    p.camera.look_at = {0, 0, 0};
    p.camera.fov_deg = 15;
    p.settings.max_depth = 16;
    Renderer r(g, p);
    FrameBuffers fb;
    r.render(0, fb);
    return V3f(mean_channel(fb, 0, 4, 4, 20, 20), mean_channel(fb, 1, 4, 4, 20, 20), mean_channel(fb, 2, 4, 4, 20, 20));
  };
  const V3f base = render_mean(diffuse(0.6f, 0.5f));
  std::printf("vanishing radius against the diffuse base (mean red %.4f):\n", base.x);
  double prev = 1e9, last = 0;
  for (float r : {1e-2f, 1e-3f, 1e-5f}) {
    const V3f v = render_mean(skin(0.6f, V3f(r), 0.5f, 1.5f));
    const double rel = std::fabs(v.x - base.x) / base.x;
    std::printf("  radius %.0e m: %.4f (%.2f%%)\n", r, v.x, 100 * rel);
    EXPECT_LT(rel, prev + 0.005) << r;  // closer as the radius shrinks (noise allowance)
    prev = rel;
    last = rel;
  }
  EXPECT_LT(last, 0.03);
  // A large radius is visibly different (the test can fail): light goes through the sphere.
  const V3f far = render_mean(skin(0.6f, V3f(1e-1f), 0.5f, 1.5f));
  EXPECT_GT(std::fabs(far.x - base.x) / base.x, 0.05);
}

RenderParts furnace(int spp) {
  RenderParts p = basic_parts(32, 32, spp);
  set_constant_environment(p, 0.5f);
  p.camera.position = {0, 0, 0.1};
  p.camera.look_at = {0, 0, 0};
  p.camera.fov_deg = 14;
  p.settings.max_depth = 256;
  p.settings.rr_start_depth = 256;
  return p;
}

// An albedo-1 walk in a white furnace returns the environment: 1% on the mean of every channel.
TEST(Subsurface, AlbedoOneObjectInWhiteFurnaceReturnsEnvironment) {
  SceneGeometry g;
  add_object(g, make_sphere(0.01f), skin(1.0f, V3f(2e-3f, 1e-3f, 0.5e-3f)));
  Renderer r(g, furnace(64));
  FrameBuffers fb;
  r.render(0, fb);
  int covered = 0;
  for (int i = 0; i < 32 * 32; ++i) covered += fb.depth[i] < FrameBuffers::kBackgroundDepth;
  EXPECT_GT(covered, 500);
  for (int c = 0; c < 3; ++c) {
    const double m = mean_channel(fb, c, 0, 0, 32, 32);
    std::printf("furnace, albedo 1, channel %d: %.5f (environment 0.5)\n", c, m);
    EXPECT_NEAR(m, 0.5, 0.005) << c;
  }
  // The same object with albedo 0.5 absorbs: the check can fail.
  SceneGeometry h;
  add_object(h, make_sphere(0.01f), skin(0.5f, V3f(2e-3f, 1e-3f, 0.5e-3f)));
  Renderer r2(h, furnace(16));
  r2.render(0, fb);
  EXPECT_LT(mean_channel(fb, 0, 0, 0, 32, 32), 0.45);
}

// Energy never above 1: furnaces over albedos and chromatic radii (each channel's mean at most the
// environment, 3 sigma of noise allowed), and the walk's own mean weight at most 1.
TEST(Subsurface, EnergyNeverAboveOne) {
  for (float a : {0.3f, 0.8f, 1.0f})
    for (const V3f& radius : {V3f(1e-2f, 1e-3f, 1e-4f), V3f(1e-4f, 3e-3f, 3e-2f)}) {
      SceneGeometry g;
      add_object(g, make_sphere(0.01f), skin(a, radius, 0.3f));
      Renderer r(g, furnace(128));
      FrameBuffers fb;
      r.render(0, fb);
      for (int c = 0; c < 3; ++c) {
        const double m = mean_channel(fb, c, 0, 0, 32, 32);
        std::printf("albedo %.1f radius %g %g %g channel %d: %.5f\n", a, radius.x, radius.y, radius.z, c, m);
        EXPECT_LT(m, 0.5 * 1.01) << a << " " << c;
      }
    }
  EmbreeDevice device;
  SceneGeometry g;
  add_object(g, make_box(0.01f), skin(1.0f, V3f(1e-3f)));
  TracingScene scene(device, g);
  scene.set_instance_transforms({{Imath::M44d()}});
  const WalkStats st = walk_box(scene, 0, 0.01f, V3f(1.0f, 0.7f, 0.2f), V3f(3e-3f, 1e-3f, 3e-4f), 20000);
  for (int c = 0; c < 3; ++c) EXPECT_LT(st.mean[c], 1.01) << c;
  EXPECT_GT(st.mean.x, 0.97);  // albedo 1 in a finite box: nearly every walk comes out
}

// The entry vertex's coat reflection plus what it sends into the walk equals the white diffuse base's
// albedo, and the exit lobe integrates to 1 (cosine-weighted estimator of eval over the hemisphere).
TEST(Subsurface, EntryAndExitLayersConserveEnergy) {
  for (float rough : {0.2f, 0.5f, 0.9f})
    for (float mu : {0.2f, 0.6f, 1.0f}) {
      const V3f wo(std::sqrt(1 - mu * mu), 0, mu);
      SurfaceSample s;
      s.base_color = V3f(1.0f);
      s.metallic = 0;
      s.roughness = rough;
      s.shading_normal = s.geometric_normal = V3f(0, 0, 1);
      const Bsdf surface(s, wo);
      s.layer = SurfaceSample::Layer::SubsurfaceEntry;
      s.coat_f0 = 0.04f;
      const Bsdf entry(s, wo);
      s.layer = SurfaceSample::Layer::SubsurfaceExit;
      const Bsdf exit(s, V3f(0, 0, 1));
      constexpr int n = 1 << 16;
      double e_surface = 0, e_entry = 0, e_exit = 0;
      for (int i = 0; i < n; ++i) {
        PixelSampler sm(3, 0, static_cast<uint32_t>(i), 0, static_cast<uint32_t>(i));
        const Imath::V2f u = sm.next_2d();
        BsdfSample b;
        if (surface.sample(u, b)) e_surface += b.weight.x;
        if (entry.sample(u, b)) e_entry += b.weight.x;
        if (exit.sample(u, b)) e_exit += b.weight.x;
      }
      e_surface /= n, e_entry /= n, e_exit /= n;
      EXPECT_NEAR(e_entry, e_surface, 0.01) << rough << " " << mu;
      EXPECT_NEAR(e_exit, 1.0, 0.01) << rough;
      EXPECT_GT(entry.subsurface_probability(), 0.5f);
    }
}

}  // namespace
}  // namespace gt::render

namespace gt::render {
namespace {

// A split camera vertex (RenderSettings::indirect_samples) whose directions reach a skinned object: each direction's
// next-vertex direct light there is the coat's alone, the walk's light comes from the main direction at full weight.
// Albedo-1 skin on an albedo-1 floor in a white furnace (the floor's camera vertices split 3 ways, most of their
// directions find the sky or the sphere): every part weighted right, the image reads the sky's 0.5 (1.5%); and the
// image is the same for any thread count.
TEST(Subsurface, SplitCameraVerticesBesideSkinKeepTheFurnace) {
  SceneGeometry g;
  testing::add_object(g, testing::make_floor(0.05f), testing::diffuse(1.0f));
  testing::add_object(g, testing::make_sphere(0.01f), skin(1.0f, V3f(2e-3f, 1e-3f, 0.5e-3f)),
                      testing::translate(0, 0.01, 0));
  RenderParts p = furnace(32);
  p.camera.position = {0.0, 0.03, 0.05};
  p.camera.look_at = {0, 0.005, 0};
  p.camera.fov_deg = 40;
  p.settings.indirect_samples = 3;
  FrameBuffers fb;
  Renderer(g, p).render(0, fb);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(testing::mean_channel(fb, c, 0, 0, 32, 32), 0.5, 0.0075) << c;
  FrameBuffers a, b;
  p.settings.spp = 4;
  p.settings.threads = 1;
  Renderer(g, p).render(2, a);
  p.settings.threads = 2;
  Renderer(g, p).render(2, b);
  EXPECT_EQ(a.rgba, b.rgba);
}

// Walks draw every number from the pixel's sample stream: the image is the same for any thread count.
TEST(Subsurface, SameImageForAnyThreadCount) {
  SceneGeometry g;
  testing::add_object(g, testing::make_sphere(0.01f), skin(0.7f, V3f(3e-3f, 1e-3f, 5e-4f)));
  testing::add_object(g, testing::make_box(0.004f), testing::diffuse(0.5f));  // a bone inside
  RenderParts p = furnace(8);
  p.settings.width = p.settings.height = 24;
  p.lights.areas.push_back(testing::area_light({0.05f, 0.05f, -0.05f}, {0, 0, 0}, {0.02f, 0.02f}, 50.0f));
  FrameBuffers a, b;
  p.settings.threads = 1;
  Renderer(g, p).render(3, a);
  p.settings.threads = 2;
  Renderer(g, p).render(3, b);
  EXPECT_EQ(a.rgba, b.rgba);
}

}  // namespace
}  // namespace gt::render
