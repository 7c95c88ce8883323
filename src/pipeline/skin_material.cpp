// The scene's "skin" material override (pipeline/skin_material.h).
#include "pipeline/skin_material.h"

#include <map>

namespace gt::pipeline {

SkinMaterial parse_skin_material(const json::Value& v) {
  if (!v.is_object())
    v.fail("expected {\"albedo\": [r, g, b], \"radius_mm\": [r, g, b], \"ior\": 1.4, \"roughness\": 0.45}");
  json::Object o(v);
  const auto albedo = o.find("albedo"), radius = o.find("radius_mm"), ior = o.find("ior"),
             roughness = o.find("roughness");
  o.finish();
  SkinMaterial s;
  if (albedo) s.albedo = Imath::V3f(albedo->vec3(json::Range::closed(0, 1)));
  if (radius) {
    const Imath::V3d r = radius->vec3(json::Range::open_closed(0, 1000));
    s.radius_m = Imath::V3f(r * 1e-3);
  }
  if (ior) s.ior = static_cast<float>(ior->number(json::Range::closed(1, 3)));
  if (roughness) s.roughness = static_cast<float>(roughness->number(json::Range::closed(0, 1)));
  return s;
}

void apply_skin_material(const SkinMaterial& skin, render::SceneGeometry& geo) {
  std::map<int, int> copy_of;  // original material (-1 default) -> its skin copy
  for (const render::SkinnedInstance& si : geo.skinned) {
    if (si.mesh < 0 || si.mesh >= static_cast<int>(geo.meshes.size())) continue;
    render::Mesh& mesh = geo.meshes[si.mesh];
    auto it = copy_of.find(mesh.material);
    if (it == copy_of.end()) {
      const bool has = mesh.material >= 0 && mesh.material < static_cast<int>(geo.materials.size());
      render::Material m = has ? geo.materials[mesh.material] : render::Material{};
      if (!has) m.metallic_factor = 0.0f;
      m.name = (m.name.empty() ? std::string("skin") : m.name) + " (scene skin)";
      if (skin.albedo) m.base_color_factor = Imath::V4f(skin.albedo->x, skin.albedo->y, skin.albedo->z, 1.0f);
      if (skin.roughness) m.roughness_factor = *skin.roughness;
      m.subsurface.enabled = true;
      m.subsurface.radius = skin.radius_m;
      m.subsurface.ior = skin.ior;
      geo.materials.push_back(m);
      it = copy_of.emplace(mesh.material, static_cast<int>(geo.materials.size()) - 1).first;
    }
    mesh.material = it->second;
  }
}

}  // namespace gt::pipeline
