// Small procedural meshes and scene set-ups shared by the renderer tests (spheres, boxes, quads), so
// each test states only what it checks.
#pragma once

#include "render/frame_buffers.h"
#include "render/render_settings.h"
#include "render/renderer.h"
#include "render/scene_geometry.h"

#include <Imath/ImathMatrix.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace gt::render::testing {

// UV sphere of radius r centred at the origin, outward winding and normals (inward if inward == true).
inline Mesh make_sphere(float r, int rings = 48, int segments = 96, bool inward = false) {
  Mesh m;
  m.name = "sphere";
  for (int i = 0; i <= rings; ++i) {
    const float th = 3.14159265f * static_cast<float>(i) / rings;
    for (int j = 0; j <= segments; ++j) {
      const float ph = 2 * 3.14159265f * static_cast<float>(j) / segments;
      const Imath::V3f n(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
      m.positions.push_back(n * r);
      m.normals.push_back(inward ? -n : n);
    }
  }
  const uint32_t w = static_cast<uint32_t>(segments) + 1;
  for (uint32_t i = 0; i < static_cast<uint32_t>(rings); ++i)
    for (uint32_t j = 0; j < static_cast<uint32_t>(segments); ++j) {
      const uint32_t a = i * w + j, b = a + 1, c = a + w, d = c + 1;
      // With y up and phi growing toward +z, (a, b, c) winds outward... checked by the tests' normals.
      if (!inward)
        m.indices.insert(m.indices.end(), {a, b, c, b, d, c});
      else
        m.indices.insert(m.indices.end(), {a, c, b, b, c, d});
    }
  return m;
}

// Axis-aligned box [-h, h]^3, outward winding.
inline Mesh make_box(float h) {
  Mesh m;
  m.name = "box";
  const Imath::V3f axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int a = 0; a < 3; ++a)
    for (int s = -1; s <= 1; s += 2) {
      const Imath::V3f n = axes[a] * static_cast<float>(s);
      const Imath::V3f u = axes[(a + 1) % 3], v = axes[(a + 2) % 3];
      const Imath::V3f uu = s > 0 ? u : v, vv = s > 0 ? v : u;  // uu x vv = n
      const uint32_t base = static_cast<uint32_t>(m.positions.size());
      for (int k = 0; k < 4; ++k) {
        const float cu = (k == 1 || k == 2) ? 1.0f : -1.0f, cv = (k >= 2) ? 1.0f : -1.0f;
        m.positions.push_back((n + uu * cu + vv * cv) * h);
        m.normals.push_back(n);
      }
      m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
  return m;
}

// Quad in the y = 0 plane, [-h, h] in x and z, normal +y.
inline Mesh make_floor(float h) {
  Mesh m;
  m.name = "floor";
  m.positions = {{-h, 0, h}, {h, 0, h}, {h, 0, -h}, {-h, 0, -h}};
  m.normals.assign(4, {0, 1, 0});
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

inline Material diffuse(float albedo, float roughness = 1.0f) {
  Material mat;
  mat.base_color_factor = {albedo, albedo, albedo, 1};
  mat.metallic_factor = 0;
  mat.roughness_factor = roughness;
  mat.double_sided = true;
  return mat;
}

inline Imath::M44d translate(double x, double y, double z) {
  Imath::M44d m;
  m.setTranslation(Imath::V3d(x, y, z));
  return m;
}

// Adds mesh with material and one static instance at `world`; returns the instance index.
inline int add_object(SceneGeometry& g, Mesh mesh, const Material& mat, const Imath::M44d& world = Imath::M44d(),
                      int joint = -1) {
  mesh.material = static_cast<int>(g.materials.size());
  g.materials.push_back(mat);
  MeshInstance inst;
  inst.mesh = static_cast<int>(g.meshes.size());
  inst.offset = world;
  inst.joint = joint;
  g.meshes.push_back(std::move(mesh));
  g.instances.push_back(inst);
  return static_cast<int>(g.instances.size()) - 1;
}

// A white rectangular area light (studio_rig.h append_area_light describes the quad it becomes).
inline AreaLightDesc area_light(const Imath::V3f& position, const Imath::V3f& look_at, const Imath::V2f& size,
                                float intensity, const Imath::V3f& up = {0, 1, 0}) {
  AreaLightDesc a;
  a.position = position;
  a.look_at = look_at;
  a.up = up;
  a.size = size;
  a.color = {1, 1, 1};
  a.intensity = intensity;
  return a;
}

// Render parts with explicit (empty) lights, black environment, small image.
inline RenderParts basic_parts(int w, int h, int spp) {
  RenderParts p;
  p.lights.use_studio_rig = false;
  p.settings.width = w;
  p.settings.height = h;
  p.settings.spp = spp;
  p.settings.shutter = 0;
  p.settings.threads = 2;
  return p;
}

inline void set_constant_environment(RenderParts& p, float radiance) {
  p.environment.type = EnvironmentDesc::Type::Constant;
  p.environment.color = {radiance, radiance, radiance};
  p.environment.strength = 1;
  p.environment_given = true;
}

// Renders frame 1 of g with p.
inline FrameBuffers render_frame(const SceneGeometry& g, const RenderParts& p) {
  Renderer r(g, p);
  FrameBuffers fb;
  r.render(1, fb);
  return fb;
}

// Mean of channel c over pixels whose alpha coverage is 1 (all samples hit) or, if want_all, all.
inline double mean_channel(const FrameBuffers& fb, int c, int x0, int y0, int x1, int y1) {
  double s = 0;
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      s += fb.rgba[4 * (static_cast<size_t>(y) * fb.width + x) + c];
      ++n;
    }
  return n ? s / n : 0.0;
}

// Renders p twice with seeds seed and seed + 1: the frame mean of channel c over both, and the rms of
// the two frames' per-pixel difference (seed-to-seed noise; twice the variance of one frame).
struct SeedPairNoise {
  double mean = 0, rms = 0;
};
inline SeedPairNoise seed_pair_noise(const SceneGeometry& g, RenderParts p, uint32_t seed, int c = 1) {
  FrameBuffers fb[2];
  for (int k = 0; k < 2; ++k) {
    p.settings.seed = seed + static_cast<uint32_t>(k);
    Renderer r(g, p);
    r.render(0, fb[k]);
  }
  const int w = fb[0].width, h = fb[0].height;
  double se = 0;
  for (size_t i = 0; i < static_cast<size_t>(w) * h; ++i) {
    const double d = fb[0].rgba[4 * i + c] - fb[1].rgba[4 * i + c];
    se += d * d;
  }
  return {0.5 * (mean_channel(fb[0], c, 0, 0, w, h) + mean_channel(fb[1], c, 0, 0, w, h)),
          std::sqrt(se / (static_cast<double>(w) * h))};
}

}  // namespace gt::render::testing
