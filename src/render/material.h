// glTF 2.0 metallic-roughness material (core spec section 3.9) and its evaluation at a surface point:
// factors times textures, tangent-space normal mapping, emission. Also the white-clay override used
// for look development and tests.
#pragma once

#include "render/texture.h"

#include <Imath/ImathVec.h>

#include <string>
#include <vector>

namespace gt::render {

// Random-walk subsurface scattering (Chiang, Kutz, Burley 2016; Cycles' Principled "random walk"): the
// base colour is the surface (multiple-scattering) albedo the artist sees, radius the mean free path per
// channel, under a dielectric coat of index ior (render/subsurface.h).
struct Subsurface {
  bool enabled = false;
  Imath::V3f radius{0.005f, 0.001f,
                    0.0005f};  // mean free path per channel, metres (Cycles' default 1, 0.2, 0.1 x 0.05)
  float ior = 1.4f;            // the coat's index of refraction
};

struct Material {
  std::string name;
  Imath::V4f base_color_factor{1, 1, 1, 1};
  int base_color_texture = -1;  // index into the scene's textures, -1 none
  float metallic_factor = 1.0f;
  float roughness_factor = 1.0f;
  int metallic_roughness_texture = -1;  // B = metallic, G = roughness (glTF)
  int normal_texture = -1;
  float normal_scale = 1.0f;
  Imath::V3f emissive_factor{0, 0, 0};
  int emissive_texture = -1;
  float emissive_strength = 1.0f;  // KHR_materials_emissive_strength
  float specular_factor = 1.0f;    // KHR_materials_specular specularFactor: scales the dielectric
                                   // Fresnel (0 = no specular layer: a pure Lambertian base)
  bool double_sided = false;
  Subsurface subsurface;  // scene "skin" override, glTF extras "gesturetrace_subsurface", KHR_materials_volume

  bool is_emissive() const { return emissive_factor.x > 0 || emissive_factor.y > 0 || emissive_factor.z > 0; }
  static Material white_clay();  // base colour 0.8, roughness 0.6, dielectric
  static Material lambert();     // base colour 0.8, no specular layer: Lambertian (benchmarks)
};

// A material evaluated at one hit point, in world space.
struct SurfaceSample {
  Imath::V3f base_color{0.8f, 0.8f, 0.8f};
  float metallic = 0.0f;
  float roughness = 0.5f;
  float specular = 1.0f;                 // Material::specular_factor
  Imath::V3f emission{0, 0, 0};          // emitted radiance, W / (sr m^2)
  Imath::V3f shading_normal{0, 0, 1};    // unit, after normal mapping, facing the incoming ray's side
  Imath::V3f geometric_normal{0, 0, 1};  // unit, same side as shading_normal
  // Subsurface: the diffuse base becomes a random walk into the object (SubsurfaceEntry); at the walk's
  // exit the surface is the coat's transmission lobe alone (SubsurfaceExit, white: the walk carries the
  // colour). coat_f0 is the coat's normal-incidence Fresnel ((ior - 1) / (ior + 1))^2.
  enum class Layer { Surface, SubsurfaceEntry, SubsurfaceExit } layer = Layer::Surface;
  float coat_f0 = 0.04f;
};

// uv: TEXCOORD_0; n: interpolated unit vertex normal (world); tangent: xyz world tangent, w = bitangent
// sign (glTF), ignored if zero; ng: unit geometric normal (world); wo: unit direction toward the viewer.
SurfaceSample evaluate_material(const Material& m, const std::vector<Texture>& textures, const Imath::V2f& uv,
                                const Imath::V3f& n, const Imath::V4f& tangent, const Imath::V3f& ng,
                                const Imath::V3f& wo);

// Tangent of a triangle from its uv derivatives, in glTF's convention (xyz = dP/du orthogonalised
// against n, w = sign so that w * cross(n, t) = -dP/dv, i.e. toward the image's top row as in
// MikkTSpace-exported glTF). Returns zero if the uv mapping is degenerate. The glTF loader uses it
// to fill Mesh::tangents when a normal-mapped primitive has none; the renderer may use it per hit.
Imath::V4f triangle_tangent(const Imath::V3f& p0, const Imath::V3f& p1, const Imath::V3f& p2, const Imath::V2f& uv0,
                            const Imath::V2f& uv1, const Imath::V2f& uv2, const Imath::V3f& n);

}  // namespace gt::render
