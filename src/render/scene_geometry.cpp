// SceneGeometry::append: merges a prop's meshes, materials, textures, lights and cameras into a scene,
// shifting mesh, material and texture indices so they stay valid (render/scene_geometry.h states the contract).
#include "render/scene_geometry.h"

namespace gt::render {

namespace {
int shifted(int index, size_t base) { return index < 0 ? index : index + static_cast<int>(base); }
}  // namespace

void SceneGeometry::append(const SceneGeometry& other) {
  const size_t mesh_base = meshes.size();
  const size_t material_base = materials.size();
  const size_t texture_base = textures.size();
  for (Mesh m : other.meshes) {
    m.material = shifted(m.material, material_base);
    meshes.push_back(std::move(m));
  }
  for (MeshInstance inst : other.instances) {
    inst.mesh = shifted(inst.mesh, mesh_base);
    instances.push_back(std::move(inst));
  }
  const size_t skin_base = skins.size();
  skins.insert(skins.end(), other.skins.begin(), other.skins.end());  // joint nodes stay the other file's
  for (SkinnedInstance s : other.skinned) {
    s.mesh = shifted(s.mesh, mesh_base);
    s.skin = shifted(s.skin, skin_base);
    skinned.push_back(std::move(s));
  }
  for (Material m : other.materials) {
    m.base_color_texture = shifted(m.base_color_texture, texture_base);
    m.metallic_roughness_texture = shifted(m.metallic_roughness_texture, texture_base);
    m.normal_texture = shifted(m.normal_texture, texture_base);
    m.emissive_texture = shifted(m.emissive_texture, texture_base);
    materials.push_back(std::move(m));
  }
  textures.insert(textures.end(), other.textures.begin(), other.textures.end());
  lights.insert(lights.end(), other.lights.begin(), other.lights.end());
  cameras.insert(cameras.end(), other.cameras.begin(), other.cameras.end());
}

}  // namespace gt::render
