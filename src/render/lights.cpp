// Light sampling for next-event estimation (pbrt-v4 sections 12.1-12.6; KHR_lights_punctual spot falloff
// and range attenuation as in the extension's README).
#include "render/lights.h"

#include "render/material.h"
#include "render/spherical_triangle.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gt::render {

namespace {
constexpr float kPi = 3.14159265358979f;

const Material& material_of(const SceneGeometry& g, int inst) {
  static const Material kDefault{};
  const int m = g.meshes[g.instances[inst].mesh].material;
  return (m >= 0 && m < static_cast<int>(g.materials.size())) ? g.materials[m] : kDefault;
}

float range_window(float d, float range) {
  if (range <= 0) return 1.0f;
  const float r = d / range;
  return std::clamp(1.0f - r * r * r * r, 0.0f, 1.0f);
}
}  // namespace

LightSet::LightSet(const TracingScene& scene, const std::vector<PunctualLight>& punctual,
                   const Environment& environment)
    : scene_(scene), punctual_(punctual), environment_(environment) {
  const SceneGeometry& g = scene.geometry();
  for (PunctualLight& l : punctual_) {
    const float len = l.direction.length();
    l.direction = len > 0 ? l.direction / len : Imath::V3f(0, 0, -1);
  }
  tri_begin_ = static_cast<int>(punctual_.size());
  int next = tri_begin_;
  tri_base_.assign(g.instances.size(), -1);
  inst_group_.assign(g.instances.size(), -1);
  for (int i = 0; i < tri_begin_; ++i) groups_.push_back(Group{i, i + 1, {}});
  for (size_t i = 0; i < g.instances.size(); ++i) {
    if (!material_of(g, static_cast<int>(i)).is_emissive()) continue;
    const Mesh& mesh = g.meshes[g.instances[i].mesh];
    const unsigned tris = static_cast<unsigned>(mesh.indices.size() / 3);
    if (tris == 0) continue;
    tri_base_[i] = next;
    inst_group_[i] = static_cast<int>(groups_.size());
    groups_.push_back(Group{next, next + static_cast<int>(tris), {}});
    for (unsigned t = 0; t < tris; ++t) {
      tri_instance_.push_back(static_cast<int>(i));
      tri_prim_.push_back(t);
    }
    next += static_cast<int>(tris);
  }
  tri_end_ = next;
  env_index_ = environment_.is_black() ? -1 : next;
  count_ = next + (env_index_ >= 0 ? 1 : 0);
  // A constant environment is left to BSDF sampling when splitting: uniform sphere samples of it would
  // get MIS weights near zero against any cosine or glossy lobe, one wasted shadow ray per vertex.
  env_split_ = env_index_ >= 0 && !environment_.is_constant();
  if (env_split_) groups_.push_back(Group{env_index_, env_index_ + 1, {}});
  update();
}

void LightSet::update() {
  const Imath::Box3f b = scene_.bounds();
  scene_radius_ = b.isEmpty() ? 1.0f : std::max(0.5f * (b.max - b.min).length(), 1e-3f);
  std::vector<float> power(count_, 0.0f);
  for (size_t i = 0; i < punctual_.size(); ++i) {
    const PunctualLight& l = punctual_[i];
    const float li = luminance(l.color) * l.intensity;
    switch (l.type) {
      case PunctualLight::Type::Point: power[i] = 4 * kPi * li; break;
      case PunctualLight::Type::Spot:
        power[i] = 2 * kPi * li * (1 - 0.5f * (std::cos(l.inner_cone_rad) + std::cos(l.outer_cone_rad)));
        break;
      case PunctualLight::Type::Directional: power[i] = kPi * scene_radius_ * scene_radius_ * li; break;
    }
  }
  const SceneGeometry& g = scene_.geometry();
  for (int k = tri_begin_; k < tri_end_; ++k) {
    const int inst = tri_instance_[k - tri_begin_];
    const unsigned prim = tri_prim_[k - tri_begin_];
    const Material& m = material_of(g, inst);
    const SurfacePoint sp = scene_.surface_point(inst, prim, 1.0f / 3, 1.0f / 3, 0.5f);
    const float area = scene_.object_area(g.instances[inst].mesh, prim) * sp.area_scale;
    power[k] = kPi * luminance(m.emissive_factor) * m.emissive_strength * area * (m.double_sided ? 2.0f : 1.0f);
  }
  if (env_index_ >= 0)
    // Irradiance pi L on a disc of the scene's radius (one side), not pbrt's full-sphere 4 pi^2 r^2 L: in
    // studio scenes most of the environment is hidden by the backdrop, and this only steers variance.
    power[env_index_] = kPi * kPi * scene_radius_ * scene_radius_ * environment_.mean_luminance();
  select_ = Distribution1D(power);
  world_tri_.assign(static_cast<size_t>(tri_end_ - tri_begin_), WorldTriangle{});
  for (int k = tri_begin_; k < tri_end_; ++k) {
    const int inst = tri_instance_[k - tri_begin_];
    if (scene_.instance_moves(inst) || material_of(g, inst).emissive_texture >= 0) continue;
    WorldTriangle& w = world_tri_[k - tri_begin_];
    scene_.triangle_vertices(inst, tri_prim_[k - tri_begin_], 0.5f, w.v);
    const Imath::V3f c = (w.v[1] - w.v[0]).cross(w.v[2] - w.v[0]);
    const float len = c.length();
    if (!(len > 0)) continue;
    w.ng = c / len;
    w.area = 0.5f * len;
    w.valid = true;
  }
  for (Group& gr : groups_)
    gr.within = Distribution1D(std::vector<float>(power.begin() + gr.first, power.begin() + gr.end));
}

bool LightSet::sample_group(int gi, const Imath::V3f& p, const Imath::V2f& u, float time, LightSample& out) const {
  const Group& gr = groups_[gi];
  if (gr.end - gr.first == 1) return sample_chosen(gr.first, 1.0f, p, u, time, out);
  float pmf, x;
  const int k = gr.within.sample_discrete(u.x, &pmf, &x);
  return sample_chosen(gr.first + k, pmf, p, Imath::V2f(x, u.y), time, out);
}

bool LightSet::sample(const Imath::V3f& p, const Imath::V2f& u, float time, LightSample& out) const {
  if (count_ == 0) return false;
  float pmf, x;
  const int k = select_.sample_discrete(u.x, &pmf, &x);
  return sample_chosen(k, pmf, p, Imath::V2f(x, u.y), time, out);
}

bool LightSet::sample_chosen(int k, float pmf, const Imath::V3f& p, const Imath::V2f& u, float time,
                             LightSample& out) const {
  if (!(pmf > 0)) return false;
  if (k < tri_begin_) {
    const PunctualLight& l = punctual_[k];
    out.delta = true;
    out.pdf = pmf;
    if (l.type == PunctualLight::Type::Directional) {
      out.wi = -l.direction;
      out.distance = std::numeric_limits<float>::infinity();
      out.radiance = l.color * l.intensity;
      return true;
    }
    Imath::V3f d = l.position - p;
    const float d2 = d.length2();
    if (!(d2 > 0)) return false;
    const float dist = std::sqrt(d2);
    out.wi = d / dist;
    out.distance = dist;
    float atten = range_window(dist, l.range) / d2;
    if (l.type == PunctualLight::Type::Spot) {
      const float cos_outer = std::cos(l.outer_cone_rad), cos_inner = std::cos(l.inner_cone_rad);
      const float scale = 1.0f / std::max(0.001f, cos_inner - cos_outer);
      const float cd = l.direction.dot(-out.wi);
      float a = std::clamp(cd * scale - cos_outer * scale, 0.0f, 1.0f);
      atten *= a * a;
    }
    out.radiance = l.color * (l.intensity * atten);
    return atten > 0;
  }
  out.delta = false;
  if (k == env_index_) {
    float pdf;
    out.radiance = environment_.sample(u, out.wi, pdf);
    out.distance = std::numeric_limits<float>::infinity();
    out.pdf = pdf * pmf;
    return pdf > 0;
  }
  const int inst = tri_instance_[k - tri_begin_];
  const unsigned prim = tri_prim_[k - tri_begin_];
  const WorldTriangle& wt = world_tri_[k - tri_begin_];
  Imath::V3f v[3];
  light_vertices(k, time, v);
  const SphericalTriangle st = spherical_triangle(p, v[0], v[1], v[2]);
  float b1, b2;
  if (st.usable) {
    // Solid-angle sampling: the direction, then the triangle point it sees (Moller-Trumbore).
    const Imath::V3f w = sample_spherical_triangle(st, u);
    const Imath::V3f e1 = v[1] - v[0], e2 = v[2] - v[0], pv = w.cross(e2);
    const float det = e1.dot(pv);
    if (!(std::abs(det) > 0)) return false;
    const Imath::V3f tv = p - v[0], qv = tv.cross(e1);
    b1 = std::clamp(tv.dot(pv) / det, 0.0f, 1.0f);
    b2 = std::clamp(w.dot(qv) / det, 0.0f, 1.0f - b1);
  } else {
    const float su = std::sqrt(u.x);
    b1 = u.y * su;
    b2 = su * (1.0f - u.y);
  }
  SurfacePoint sp;
  float area;
  if (wt.valid) {
    // Constant emission: the point and the normal are all emitted() reads.
    sp.p = v[0] * (1.0f - b1 - b2) + v[1] * b1 + v[2] * b2;
    sp.ng = wt.ng;
    area = wt.area;
  } else {
    sp = scene_.surface_point(inst, prim, b1, b2, time);
    area = scene_.object_area(scene_.geometry().instances[inst].mesh, prim) * sp.area_scale;
  }
  const Imath::V3f d = sp.p - p;
  const float d2 = d.length2();
  if (!(d2 > 0)) return false;
  const float dist = std::sqrt(d2);
  out.wi = d / dist;
  out.distance = dist;
  const float cos_l = std::abs(sp.ng.dot(out.wi));
  if (!(cos_l > 0) || !(area > 0)) return false;
  out.radiance = emitted(inst, sp, -out.wi);
  out.pdf = st.usable ? pmf / st.solid_angle : pmf * d2 / (area * cos_l);
  return out.radiance.x > 0 || out.radiance.y > 0 || out.radiance.z > 0;
}

Imath::V3f LightSet::emitted(int inst, const SurfacePoint& sp, const Imath::V3f& wo) const {
  const SceneGeometry& g = scene_.geometry();
  const Material& m = material_of(g, inst);
  if (!m.is_emissive()) return {0, 0, 0};
  if (!m.double_sided && sp.ng.dot(wo) <= 0) return {0, 0, 0};
  if (m.emissive_texture < 0) return m.emissive_factor * m.emissive_strength;  // no texture: constant
  const SurfaceSample s = evaluate_material(m, g.textures, sp.uv, sp.n, sp.tangent, sp.ng, wo);
  return s.emission;
}

float LightSet::pdf_emitter(int inst, unsigned prim, const Imath::V3f& from, const SurfacePoint& sp, float time,
                            bool split) const {
  const int base = tri_base_[inst];
  if (base < 0) return 0.0f;
  const float pmf = split ? groups_[inst_group_[inst]].within.pmf(static_cast<int>(prim))
                          : select_.pmf(base + static_cast<int>(prim));
  Imath::V3f v[3];
  light_vertices(base + static_cast<int>(prim), time, v);
  const SphericalTriangle st = spherical_triangle(from, v[0], v[1], v[2]);
  if (st.usable) return pmf / st.solid_angle;
  const Imath::V3f d = sp.p - from;
  const float d2 = d.length2();
  const float cos_l = std::abs(sp.ng.dot(d)) / std::sqrt(d2);
  const float area = scene_.object_area(scene_.geometry().instances[inst].mesh, prim) * sp.area_scale;
  if (!(cos_l > 0) || !(area > 0)) return 0.0f;
  return pmf * d2 / (area * cos_l);
}

void LightSet::light_vertices(int k, float time, Imath::V3f v[3]) const {
  const WorldTriangle& w = world_tri_[k - tri_begin_];
  if (w.valid) {
    v[0] = w.v[0], v[1] = w.v[1], v[2] = w.v[2];
    return;
  }
  scene_.triangle_vertices(tri_instance_[k - tri_begin_], tri_prim_[k - tri_begin_], time, v);
}

float LightSet::pdf_environment(const Imath::V3f& dir, bool split) const {
  if (env_index_ < 0) return 0.0f;
  if (split) return env_split_ ? environment_.pdf(dir) : 0.0f;
  return select_.pmf(env_index_) * environment_.pdf(dir);
}

}  // namespace gt::render
