// glTF metallic-roughness materials and their textures (glTF 2.0 spec section 3.9; KHR_materials_
// emissive_strength; KHR_materials_specular's specularFactor) as render::Material and render::Texture:
// base colour and emissive textures are sRGB-decoded, each (image, colour space) becomes one texture.
#pragma once

#include "render/scene_geometry.h"

#include <tiny_gltf.h>

#include <string>

namespace gt::formats {

// Appends the model's materials (in glTF order) and the textures they use to `geometry`.
void read_gltf_materials(const tinygltf::Model& model, const std::string& path, render::SceneGeometry& geometry);

}  // namespace gt::formats
