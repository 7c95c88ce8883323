// Evaluates a glTF 2.0 metallic-roughness material (core spec section 3.9) at a hit: factors times
// textures (metallic = B, roughness = G), tangent-space normal mapping (spec 3.9.3, TBN from the TANGENT
// attribute, bitangent = w * cross(n, t)), emission times KHR_materials_emissive_strength, and the side
// flip that puts both normals on the viewer's side.
#include "render/material.h"

#include <algorithm>
#include <cmath>

namespace gt::render {

using Imath::V2f;
using Imath::V3f;
using Imath::V4f;

Material Material::white_clay() {
  Material m;
  m.name = "white_clay";
  m.base_color_factor = V4f(0.8f, 0.8f, 0.8f, 1.0f);
  m.metallic_factor = 0.0f;
  m.roughness_factor = 0.6f;
  m.double_sided = true;
  return m;
}

Material Material::lambert() {
  Material m = white_clay();
  m.name = "lambert";
  m.specular_factor = 0.0f;
  return m;
}

namespace {

bool usable(const V3f& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && v.length2() > 1e-20f;
}

V4f lookup(const std::vector<Texture>& textures, int index, const V2f& uv) {
  if (index < 0 || index >= static_cast<int>(textures.size())) return V4f(1, 1, 1, 1);
  return textures[index].sample(uv);
}

V3f any_perpendicular(const V3f& n) {
  const V3f a = std::fabs(n.x) < 0.9f ? V3f(1, 0, 0) : V3f(0, 1, 0);
  return (a - n * n.dot(a)).normalized();
}

}  // namespace

SurfaceSample evaluate_material(const Material& m, const std::vector<Texture>& textures, const V2f& uv, const V3f& n_in,
                                const V4f& tangent, const V3f& ng_in, const V3f& wo) {
  SurfaceSample s;
  const V4f bc = lookup(textures, m.base_color_texture, uv);
  s.base_color = V3f(m.base_color_factor.x * bc.x, m.base_color_factor.y * bc.y, m.base_color_factor.z * bc.z);
  const V4f mr = lookup(textures, m.metallic_roughness_texture, uv);
  s.metallic = std::clamp(m.metallic_factor * mr.z, 0.0f, 1.0f);
  s.specular = std::clamp(m.specular_factor, 0.0f, 1.0f);
  s.roughness = std::clamp(m.roughness_factor * mr.y, 0.0f, 1.0f);
  if (m.subsurface.enabled) {
    s.layer = SurfaceSample::Layer::SubsurfaceEntry;
    const float r = (m.subsurface.ior - 1.0f) / (m.subsurface.ior + 1.0f);
    s.coat_f0 = r * r;
  }
  if (m.is_emissive()) {
    const V4f e = lookup(textures, m.emissive_texture, uv);
    s.emission =
        V3f(m.emissive_factor.x * e.x, m.emissive_factor.y * e.y, m.emissive_factor.z * e.z) * m.emissive_strength;
  }

  V3f ng = usable(ng_in) ? ng_in.normalized() : V3f(0, 0, 1);
  V3f n = usable(n_in) ? n_in.normalized() : ng;
  // The authored normal says which side is the front; the winding-derived ng must agree with it.
  if (ng.dot(n) < 0.0f) ng = -ng;

  V3f ns = n;
  if (m.normal_texture >= 0 && m.normal_texture < static_cast<int>(textures.size())) {
    const V4f t = textures[m.normal_texture].sample(uv);
    V3f tn(2.0f * t.x - 1.0f, 2.0f * t.y - 1.0f, 2.0f * t.z - 1.0f);
    tn.x *= m.normal_scale;
    tn.y *= m.normal_scale;
    if (usable(tn)) {
      tn.normalize();
      V3f T(tangent.x, tangent.y, tangent.z);
      T = T - n * n.dot(T);
      float sign = tangent.w < 0.0f ? -1.0f : 1.0f;
      if (!usable(T) || T.length() < 1e-6f) {
        T = any_perpendicular(n);
        sign = 1.0f;
      } else {
        T.normalize();
      }
      const V3f B = sign * n.cross(T);
      const V3f mapped = tn.x * T + tn.y * B + tn.z * n;
      if (usable(mapped)) ns = mapped.normalized();
    }
  }

  // Put both normals on the viewer's side; the flip is the same for both so a back face sees the
  // mirror image of the front's shading.
  if (ng.dot(wo) < 0.0f) {
    ng = -ng;
    ns = -ns;
  }
  s.geometric_normal = ng;
  s.shading_normal = ns;
  return s;
}

V4f triangle_tangent(const V3f& p0, const V3f& p1, const V3f& p2, const V2f& uv0, const V2f& uv1, const V2f& uv2,
                     const V3f& n) {
  const V3f e1 = p1 - p0, e2 = p2 - p0;
  const float du1 = uv1.x - uv0.x, dv1 = uv1.y - uv0.y, du2 = uv2.x - uv0.x, dv2 = uv2.y - uv0.y;
  const float det = du1 * dv2 - du2 * dv1;
  if (!(std::fabs(det) > 1e-20f)) return V4f(0, 0, 0, 0);
  const V3f dpdu = (dv2 * e1 - dv1 * e2) / det;
  const V3f dpdv = (du1 * e2 - du2 * e1) / det;
  V3f t = dpdu - n * n.dot(dpdu);
  if (!usable(t)) return V4f(0, 0, 0, 0);
  t.normalize();
  const float w = n.cross(t).dot(-dpdv) < 0.0f ? -1.0f : 1.0f;
  return V4f(t.x, t.y, t.z, w);
}

}  // namespace gt::render
