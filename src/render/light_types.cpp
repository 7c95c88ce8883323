// The light types of render/light_types.h (pbrt-v4 sections 12.1-12.6; KHR_lights_punctual spot falloff
// and range attenuation as in the extension's README; spherical triangles after Arvo 1995).
#include "render/light_types.h"

#include "common/math.h"
#include "render/material.h"
#include "render/spherical_rectangle.h"
#include "render/spherical_triangle.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gt::render {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

const Material& material_of(const SceneGeometry& g, int inst) {
  static const Material kDefault{};
  const int m = g.meshes[g.instances[inst].mesh].material;
  return (m >= 0 && m < static_cast<int>(g.materials.size())) ? g.materials[m] : kDefault;
}

// glTF range window: smooth falloff to zero at `range` (0 = infinite).
float range_window(float d, float range) {
  if (range <= 0) return 1.0f;
  const float r = d / range;
  return std::clamp(1.0f - r * r * r * r, 0.0f, 1.0f);
}

PunctualLight normalised(PunctualLight l) {
  const float len = l.direction.length();
  l.direction = len > 0 ? l.direction / len : Imath::V3f(0, 0, -1);
  return l;
}

// Toward a point light at `position` from p, with the range window; nullopt at the light itself.
std::optional<LightSample> toward(const PunctualLight& l, const Imath::V3f& p, float pmf, float& atten) {
  const Imath::V3f d = l.position - p;
  const float d2 = d.length2();
  if (!(d2 > 0)) return std::nullopt;
  const float dist = std::sqrt(d2);
  LightSample s;
  s.delta = true;
  s.pdf = pmf;
  s.wi = d / dist;
  s.distance = dist;
  atten = range_window(dist, l.range) / d2;
  return s;
}

// The sample toward the emitter point sp (normal sp.ng) chosen from p on an area light of `area`: direction,
// distance, emitted radiance and pdf. by_solid_angle: the point was sampled uniformly in `solid_angle`;
// otherwise uniformly by area, and the area pdf is converted to solid angle. constant: the emitter's radiance
// where it is constant and known (a rectangle light's), emitted from the front only if one_sided; null: emitted().
std::optional<LightSample> toward_emitter(const TracingScene& scene, int instance, const Imath::V3f& p,
                                          const SurfacePoint& sp, float area, bool by_solid_angle, float solid_angle,
                                          float pmf, const Imath::V3f* constant = nullptr, bool one_sided = false) {
  const Imath::V3f d = sp.p - p;
  const float d2 = d.length2();
  if (!(d2 > 0)) return std::nullopt;
  const float dist = std::sqrt(d2);
  LightSample s;
  s.wi = d / dist;
  s.distance = dist;
  const float cos_l = std::abs(sp.ng.dot(s.wi));
  if (!(cos_l > 0) || !(area > 0)) return std::nullopt;
  if (constant)  // as emitted() for constant emission, without the material's look-up
    s.radiance = one_sided && sp.ng.dot(-s.wi) <= 0 ? Imath::V3f(0.0f) : *constant;
  else
    s.radiance = TriangleLight::emitted(scene, instance, sp, -s.wi);
  s.pdf = by_solid_angle ? pmf / solid_angle : pmf * d2 / (area * cos_l);
  if (!(s.radiance.x > 0 || s.radiance.y > 0 || s.radiance.z > 0)) return std::nullopt;
  return s;
}

// The solid-angle pdf (times pmf) of choosing the point sp (normal ng) by area on an emitter of `area`, seen
// from `from`.
float area_pdf_as_solid_angle(const Imath::V3f& from, const Imath::V3f& p, const Imath::V3f& ng, float area,
                              float pmf) {
  const Imath::V3f d = p - from;
  const float d2 = d.length2();
  const float cos_l = std::abs(ng.dot(d)) / std::sqrt(d2);
  if (!(cos_l > 0) || !(area > 0)) return 0.0f;
  return pmf * d2 / (area * cos_l);
}

}  // namespace

float PointLight::power() const {
  const float li = luminance(desc_.color) * desc_.intensity;
  return 4 * kPiF * li;
}

std::optional<LightSample> PointLight::sample(const Imath::V3f& p, float pmf) const {
  float atten = 0;
  std::optional<LightSample> s = toward(desc_, p, pmf, atten);
  if (!s) return s;
  s->radiance = desc_.color * (desc_.intensity * atten);
  if (!(atten > 0)) return std::nullopt;
  return s;
}

SpotLight::SpotLight(const PunctualLight& desc) : desc_(normalised(desc)) {}

float SpotLight::power() const {
  const float li = luminance(desc_.color) * desc_.intensity;
  const float ci = std::cos(desc_.inner_cone_rad), co = std::cos(desc_.outer_cone_rad);
  return 2 * kPiF * li * ((1 - ci) + (ci - co) / 3);
}

std::optional<LightSample> SpotLight::sample(const Imath::V3f& p, float pmf) const {
  float atten = 0;
  std::optional<LightSample> s = toward(desc_, p, pmf, atten);
  if (!s) return s;
  const float cos_outer = std::cos(desc_.outer_cone_rad), cos_inner = std::cos(desc_.inner_cone_rad);
  const float scale = 1.0f / std::max(0.001f, cos_inner - cos_outer);
  const float cd = desc_.direction.dot(-s->wi);
  const float a = std::clamp(cd * scale - cos_outer * scale, 0.0f, 1.0f);
  atten *= a * a;
  s->radiance = desc_.color * (desc_.intensity * atten);
  if (!(atten > 0)) return std::nullopt;
  return s;
}

DirectionalLight::DirectionalLight(const PunctualLight& desc) : desc_(normalised(desc)) {}

float DirectionalLight::power(float scene_radius) const {
  return kPiF * scene_radius * scene_radius * (luminance(desc_.color) * desc_.intensity);
}

std::optional<LightSample> DirectionalLight::sample(float pmf) const {
  LightSample s;
  s.delta = true;
  s.pdf = pmf;
  s.wi = -desc_.direction;
  s.distance = kInf;
  s.radiance = desc_.color * desc_.intensity;
  return s;
}

void TriangleLight::update(const TracingScene& scene) {
  world_valid_ = false;
  if (scene.instance_moves(instance_) || material_of(scene.geometry(), instance_).emissive_texture >= 0) return;
  scene.triangle_vertices(instance_, prim_, 0.5f, world_);
  const Imath::V3f c = (world_[1] - world_[0]).cross(world_[2] - world_[0]);
  const float len = c.length();
  if (!(len > 0)) return;
  world_ng_ = c / len;
  world_area_ = 0.5f * len;
  world_valid_ = true;
  const Material& m = material_of(scene.geometry(), instance_);
  one_sided_ = !m.double_sided;
  radiance_ = m.emissive_factor * m.emissive_strength;  // untextured: constant
}

float TriangleLight::power(const TracingScene& scene) const {
  const SceneGeometry& g = scene.geometry();
  const Material& m = material_of(g, instance_);
  const SurfacePoint sp = scene.surface_point(instance_, prim_, 1.0f / 3, 1.0f / 3, 0.5f);
  const float area = scene.object_area(g.instances[instance_].mesh, prim_) * sp.area_scale;
  return kPiF * luminance(m.emissive_factor) * m.emissive_strength * area * (m.double_sided ? 2.0f : 1.0f);
}

void TriangleLight::vertices(const TracingScene& scene, float time, Imath::V3f v[3]) const {
  if (world_valid_) {
    v[0] = world_[0], v[1] = world_[1], v[2] = world_[2];
    return;
  }
  scene.triangle_vertices(instance_, prim_, time, v);
}

std::optional<LightSample> TriangleLight::sample(const TracingScene& scene, const Imath::V3f& p, const Imath::V2f& u,
                                                 float time, float pmf) const {
  Imath::V3f v[3];
  vertices(scene, time, v);
  // A one-sided emitter lights only its front (emitted() is 0 behind it): skip the set-up behind it.
  if (world_valid_ && one_sided_ && !((p - v[0]).dot(world_ng_) > 0.0f)) return std::nullopt;
  const SphericalTriangle st = spherical_triangle(p, v[0], v[1], v[2]);
  float b1, b2;
  if (st.usable) {
    // Solid-angle sampling: the direction, then the triangle point it sees (Moller-Trumbore).
    const Imath::V3f w = sample_spherical_triangle(st, u);
    const Imath::V3f e1 = v[1] - v[0], e2 = v[2] - v[0], pv = w.cross(e2);
    const float det = e1.dot(pv);
    if (!(std::abs(det) > 0)) return std::nullopt;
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
  if (world_valid_) {
    // Constant emission: the point and the normal are all emitted() reads.
    sp.p = v[0] * (1.0f - b1 - b2) + v[1] * b1 + v[2] * b2;
    sp.ng = world_ng_;
    area = world_area_;
    return toward_emitter(scene, instance_, p, sp, area, st.usable, st.solid_angle, pmf, &radiance_, one_sided_);
  }
  sp = scene.surface_point(instance_, prim_, b1, b2, time);
  area = scene.object_area(scene.geometry().instances[instance_].mesh, prim_) * sp.area_scale;
  return toward_emitter(scene, instance_, p, sp, area, st.usable, st.solid_angle, pmf);
}

float TriangleLight::pdf(const TracingScene& scene, const Imath::V3f& from, const SurfacePoint& sp, float time,
                         float pmf) const {
  Imath::V3f v[3];
  vertices(scene, time, v);
  const SphericalTriangle st = spherical_triangle(from, v[0], v[1], v[2]);
  if (st.usable) return pmf / st.solid_angle;
  const float area = scene.object_area(scene.geometry().instances[instance_].mesh, prim_) * sp.area_scale;
  return area_pdf_as_solid_angle(from, sp.p, sp.ng, area, pmf);
}

Imath::V3f TriangleLight::emitted(const TracingScene& scene, int instance, const SurfacePoint& sp,
                                  const Imath::V3f& wo) {
  const SceneGeometry& g = scene.geometry();
  const Material& m = material_of(g, instance);
  if (!m.is_emissive()) return {0, 0, 0};
  if (!m.double_sided && sp.ng.dot(wo) <= 0) return {0, 0, 0};
  if (m.emissive_texture < 0) return m.emissive_factor * m.emissive_strength;  // no texture: constant
  const SurfaceSample s = evaluate_material(m, g.textures, sp.uv, sp.n, sp.tangent, sp.ng, wo);
  return s.emission;
}

bool RectangleLight::is_rectangle(const Mesh& m) {
  if (m.positions.size() != 4 || m.indices.size() != 6) return false;
  const uint32_t a = m.indices[0], b = m.indices[1], c = m.indices[2], d = m.indices[5];
  if (m.indices[3] != a || m.indices[4] != c || a == b || b == c || c == d || d == a || b == d) return false;
  const Imath::V3f ex = m.positions[b] - m.positions[a], ey = m.positions[d] - m.positions[a];
  const float scale = std::max(ex.length(), ey.length());
  if (!(scale > 0)) return false;
  const Imath::V3f opposite = m.positions[a] + ex + ey - m.positions[c];
  return opposite.length() <= 1e-5f * scale && std::abs(ex.dot(ey)) <= 1e-5f * ex.length() * ey.length();
}

void RectangleLight::update(const TracingScene& scene) {
  Imath::V3f t0[3], t1[3];
  scene.triangle_vertices(instance_, 0, 0.5f, t0);  // (a, b, c)
  scene.triangle_vertices(instance_, 1, 0.5f, t1);  // (a, c, d)
  corner_ = t0[0];
  ex_ = t0[1] - t0[0];
  ey_ = t1[2] - t0[0];
  const Imath::V3f c = ex_.cross(ey_);
  area_ = c.length();
  ng_ = area_ > 0 ? c / area_ : Imath::V3f(0, 0, 1);
  rectangular_ = std::abs(ex_.dot(ey_)) <= 1e-4f * ex_.length() * ey_.length();
  const Material& m = material_of(scene.geometry(), instance_);
  one_sided_ = !m.double_sided;
  radiance_ = m.emissive_factor * m.emissive_strength;  // untextured (is_rectangle's callers): constant
}

float RectangleLight::power(const TracingScene& scene) const {
  const Material& m = material_of(scene.geometry(), instance_);
  return kPi * luminance(m.emissive_factor) * m.emissive_strength * area_ * (m.double_sided ? 2.0f : 1.0f);
}

bool RectangleLight::view(const Imath::V3f& p, const Imath::V3f& n, View& v) const {
  if (!(area_ > 0)) return false;
  // A one-sided emitter lights only its front (emitted() is 0 behind it).
  if (one_sided_ && !((p - corner_).dot(ng_) > 0.0f)) return false;
  // n . (c - p) for the corners c = corner, +ex, +ey, +ex+ey. Every point of the rectangle is a convex combination
  // of its corners: with all of them below the tangent plane, the BSDF is 0 toward all of it.
  v.warp = n != Imath::V3f(0.0f);
  float h[4] = {0, 0, 0, 0};
  if (v.warp) {
    const float nx = n.dot(ex_), ny = n.dot(ey_);
    h[0] = n.dot(corner_ - p);
    h[1] = h[0] + nx;
    h[2] = h[0] + ny;
    h[3] = h[1] + ny;
    if (!(h[0] > 0.0f || h[1] > 0.0f || h[2] > 0.0f || h[3] > 0.0f)) return false;
  }
  v.sr = rectangular_ ? spherical_rectangle(p, corner_, ex_, ey_) : SphericalRectangle{};
  if (v.warp && v.sr.usable) {
    // The warp's weights max(kMinCornerWeight, cos theta), at u = (0,0), (1,0), (0,1), (1,1): corner, +ex, +ey,
    // +ex+ey (sr.dist runs corner, +ex, +ex+ey, +ey).
    v.w[0] = std::max(kMinCornerWeight, h[0] / v.sr.dist[0]);
    v.w[1] = std::max(kMinCornerWeight, h[1] / v.sr.dist[1]);
    v.w[2] = std::max(kMinCornerWeight, h[2] / v.sr.dist[3]);
    v.w[3] = std::max(kMinCornerWeight, h[3] / v.sr.dist[2]);
  }
  return true;
}

std::optional<LightSample> RectangleLight::sample(const TracingScene& scene, const Imath::V3f& p, const Imath::V3f& n,
                                                  const Imath::V2f& u, float pmf) const {
  View v;
  if (!view(p, n, v)) return std::nullopt;
  SurfacePoint sp;
  float solid_angle = v.sr.solid_angle;
  if (v.sr.usable) {
    Imath::V2f uw = u;
    if (v.warp) {
      uw = sample_bilinear(u, v.w);
      solid_angle /= bilinear_pdf(uw, v.w);  // toward_emitter's pmf / solid_angle is then the warped pdf
    }
    sp.p = sample_spherical_rectangle(v.sr, uw);
  } else {
    sp.p = corner_ + ex_ * u.x + ey_ * u.y;
  }
  sp.ng = ng_;
  return toward_emitter(scene, instance_, p, sp, area_, v.sr.usable, solid_angle, pmf, &radiance_, one_sided_);
}

float RectangleLight::pdf(const Imath::V3f& from, const Imath::V3f& n, const SurfacePoint& sp, float pmf) const {
  View v;
  if (!view(from, n, v)) return 0.0f;  // sample() gives no sample from there
  if (v.sr.usable) {
    const float scale = v.warp ? bilinear_pdf(invert_spherical_rectangle(v.sr, sp.p), v.w) : 1.0f;
    return pmf * scale / v.sr.solid_angle;
  }
  return area_pdf_as_solid_angle(from, sp.p, ng_, area_, pmf);
}

float EnvironmentLight::power(float scene_radius) const {
  return kPiF * kPiF * scene_radius * scene_radius * env_->mean_luminance() * env_->part_share(part_);
}

std::optional<LightSample> EnvironmentLight::sample(const Imath::V2f& u, float pmf) const {
  const EnvironmentSample e = part_ < 0 ? env_->sample(u) : env_->sample_part(u, part_);
  if (!(e.pdf > 0)) return std::nullopt;
  LightSample s;
  s.radiance = e.radiance;
  s.wi = e.dir;
  s.distance = kInf;
  s.pdf = e.pdf * pmf;
  return s;
}

float EnvironmentLight::pdf(const Imath::V3f& dir) const {
  if (part_ < 0) return env_->pdf(dir);
  int part;
  const float p = env_->pdf_part(dir, part);
  return part == part_ ? p : 0.0f;
}

Light make_punctual_light(const PunctualLight& desc) {
  switch (desc.type) {
    case PunctualLight::Type::Spot:
      return SpotLight(desc);
    case PunctualLight::Type::Directional:
      return DirectionalLight(desc);
    default:
      return PointLight(normalised(desc));
  }
}

}  // namespace gt::render
