// The scene's "skin" material override: random-walk subsurface scattering (render/subsurface.h) on the
// materials of the hand file's skinned meshes, e.g.
//   "skin": {"albedo": [0.8, 0.56, 0.46], "radius_mm": [4, 1.5, 0.8], "ior": 1.4, "roughness": 0.45}
// albedo: the surface colour (linear, 0..1; default: the material's base colour); radius_mm: mean free
// path per channel in millimetres of scene metres (> 0); ior: the coat (1..3, default 1.4); roughness:
// the coat (0..1, default the material's).
#pragma once

#include "common/json_reader.h"
#include "render/scene_geometry.h"

#include <Imath/ImathVec.h>

#include <optional>

namespace gt::pipeline {

struct SkinMaterial {
  std::optional<Imath::V3f> albedo;
  Imath::V3f radius_m{0.004f, 0.0015f, 0.0008f};
  float ior = 1.4f;
  std::optional<float> roughness;
};

SkinMaterial parse_skin_material(const json::Value& v);

// Gives every skinned mesh of geo its own copy of its material with the override applied (rigid meshes
// that shared the material keep the original).
void apply_skin_material(const SkinMaterial& skin, render::SceneGeometry& geo);

}  // namespace gt::pipeline
