// Default studio lighting (three-point key / fill / rim with area lights) and the cyclorama backdrop.
// Values were tuned by rendering the skeletal hand at the origin (renderer helper report).
#include "render/studio_rig.h"

#include "common/math.h"

#include <cmath>

namespace gt::render {

StudioRig default_studio_rig() {
  StudioRig rig;
  AreaLightDesc key;
  key.name = "studio-key";
  key.position = {-0.40f, 0.42f, 0.42f};
  key.look_at = {0.0f, 0.09f, 0.0f};
  key.size = {0.5f, 0.5f};
  key.color = {1.0f, 0.88f, 0.74f};
  key.intensity = 6.5f;
  rig.areas.push_back(key);
  AreaLightDesc fill;
  fill.name = "studio-fill";
  fill.position = {0.55f, 0.14f, 0.32f};
  fill.look_at = {0.0f, 0.09f, 0.0f};
  fill.size = {0.4f, 0.4f};
  fill.color = {0.75f, 0.85f, 1.0f};
  fill.intensity = 1.6f;
  rig.areas.push_back(fill);
  AreaLightDesc rim;
  rim.name = "studio-rim";
  rim.position = {0.12f, 0.40f, -0.28f};
  rim.look_at = {0.0f, 0.12f, 0.0f};
  rim.size = {0.3f, 0.15f};
  rim.color = {1.0f, 1.0f, 1.0f};
  rim.intensity = 7.0f;
  rig.areas.push_back(rim);
  rig.environment.type = EnvironmentDesc::Type::Constant;
  rig.environment.color = {0.035f, 0.038f, 0.045f};
  rig.environment.strength = 1.0f;
  return rig;
}

namespace {
// Adds a static (world-space) mesh with its own material; returns the new instance's index.
int append_static_mesh(SceneGeometry& g, Mesh m, const Material& mat) {
  m.material = static_cast<int>(g.materials.size());
  g.materials.push_back(mat);
  MeshInstance inst;
  inst.mesh = static_cast<int>(g.meshes.size());
  inst.joint = -1;
  inst.node_name = m.name;
  g.meshes.push_back(std::move(m));
  g.instances.push_back(inst);
  return static_cast<int>(g.instances.size()) - 1;
}
}  // namespace

int append_area_light(SceneGeometry& g, const AreaLightDesc& a) {
  Imath::V3f n = a.look_at - a.position;
  n = n.length() > 0 ? n.normalized() : Imath::V3f(0, -1, 0);
  Imath::V3f right = a.up.cross(n);
  if (right.length() < 1e-6f) right = Imath::V3f(1, 0, 0).cross(n);
  right.normalize();
  const Imath::V3f up = n.cross(right);  // right x up = n, so the winding faces the target
  const Imath::V3f hx = right * (0.5f * a.size.x), hy = up * (0.5f * a.size.y);
  Mesh m;
  m.name = a.name.empty() ? "area-light" : a.name;
  m.positions = {a.position - hx - hy, a.position + hx - hy, a.position + hx + hy, a.position - hx + hy};
  m.normals.assign(4, n);
  m.uvs = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  m.indices = {0, 1, 2, 0, 2, 3};
  Material mat;
  mat.name = m.name;
  mat.base_color_factor = {0, 0, 0, 1};
  mat.metallic_factor = 0;
  mat.roughness_factor = 1;
  mat.emissive_factor = a.color;
  mat.emissive_strength = a.intensity;
  mat.double_sided = a.two_sided;
  return append_static_mesh(g, std::move(m), mat);
}

int append_cyclorama(SceneGeometry& g) {
  // Profile in (y, z): floor at y0 from the front to z_curve, a quarter circle of radius r, then the wall.
  constexpr float y0 = -0.06f, z_front = 1.2f, z_curve = -0.18f, r = 0.25f, wall_top = 1.4f, half_w = 1.6f;
  std::vector<Imath::V2f> prof;  // (y, z)
  std::vector<Imath::V2f> pn;    // normals (y, z)
  prof.push_back({y0, z_front});
  pn.push_back({1, 0});
  constexpr int kArc = 16;
  for (int i = 0; i <= kArc; ++i) {
    const float a = 0.5f * kPiF * static_cast<float>(i) / kArc;  // 0 = floor, pi/2 = wall
    prof.push_back({y0 + r - r * std::cos(a), z_curve - r * std::sin(a)});
    pn.push_back({std::cos(a), std::sin(a)});
  }
  prof.push_back({wall_top, z_curve - r});
  pn.push_back({0, 1});
  Mesh m;
  m.name = "studio-cyclorama";
  for (size_t i = 0; i < prof.size(); ++i) {
    for (float x : {-half_w, half_w}) {
      m.positions.push_back({x, prof[i].x, prof[i].y});
      m.normals.push_back({0, pn[i].x, pn[i].y});
      m.uvs.push_back({x > 0 ? 1.0f : 0.0f, static_cast<float>(i) / static_cast<float>(prof.size() - 1)});
    }
  }
  for (uint32_t i = 0; i + 1 < prof.size(); ++i) {
    const uint32_t a = 2 * i, b = 2 * i + 1, c = 2 * i + 3, d = 2 * i + 2;
    m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
  }
  Material mat;
  mat.name = "studio-cyclorama";
  mat.base_color_factor = {0.42f, 0.42f, 0.43f, 1};
  mat.metallic_factor = 0;
  mat.roughness_factor = 0.85f;
  return append_static_mesh(g, std::move(m), mat);
}

}  // namespace gt::render
