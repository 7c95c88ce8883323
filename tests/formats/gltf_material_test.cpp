// Subsurface parameters of glTF materials (issue 13): extras.subsurface, and KHR_materials_diffuse_
// transmission with KHR_materials_volume (and KHR_materials_ior) become the random-walk material of
// render/subsurface.h; a plain material stays a surface; bad values name the material's field.
#include "common/input_error.h"
#include "formats/gltf_material.h"
#include "render/scene_geometry.h"

#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <string>

namespace gt::formats {
namespace {

tinygltf::Material plain() {
  tinygltf::Material m;
  m.pbrMetallicRoughness.baseColorFactor = {0.8, 0.5, 0.4, 1};
  m.emissiveFactor = {0, 0, 0};
  return m;
}

tinygltf::Value object(const tinygltf::Value::Object& o) { return tinygltf::Value(o); }
tinygltf::Value triple(double a, double b, double c) {
  return tinygltf::Value(tinygltf::Value::Array{tinygltf::Value(a), tinygltf::Value(b), tinygltf::Value(c)});
}

TEST(GltfMaterial, SubsurfaceFromExtrasAndFromVolumeExtensions) {
  tinygltf::Model model;
  model.materials.push_back(plain());
  tinygltf::Material extras = plain();
  extras.extras =
      object({{"subsurface", object({{"radius_mm", triple(4, 1.5, 0.8)}, {"ior", tinygltf::Value(1.33)}})}});
  model.materials.push_back(extras);
  tinygltf::Material khr = plain();
  khr.extensions["KHR_materials_diffuse_transmission"] = object({{"diffuseTransmissionFactor", tinygltf::Value(1.0)}});
  khr.extensions["KHR_materials_volume"] =
      object({{"attenuationDistance", tinygltf::Value(0.01)}, {"attenuationColor", triple(0.5, 0.2, 0.1)}});
  khr.extensions["KHR_materials_ior"] = object({{"ior", tinygltf::Value(1.45)}});
  model.materials.push_back(khr);
  tinygltf::Material volume_only = plain();  // a volume without diffuse transmission is no walk
  volume_only.extensions["KHR_materials_volume"] = object({{"attenuationDistance", tinygltf::Value(0.01)}});
  model.materials.push_back(volume_only);

  render::SceneGeometry g;
  read_gltf_materials(model, "hand.gltf", g);
  ASSERT_EQ(g.materials.size(), 4u);
  EXPECT_FALSE(g.materials[0].subsurface.enabled);
  EXPECT_TRUE(g.materials[1].subsurface.enabled);
  EXPECT_NEAR(g.materials[1].subsurface.radius.x, 0.004f, 1e-7f);
  EXPECT_NEAR(g.materials[1].subsurface.radius.z, 0.0008f, 1e-7f);
  EXPECT_FLOAT_EQ(g.materials[1].subsurface.ior, 1.33f);
  EXPECT_TRUE(g.materials[2].subsurface.enabled);
  EXPECT_NEAR(g.materials[2].subsurface.radius.x, 0.005f, 1e-7f);
  EXPECT_NEAR(g.materials[2].subsurface.radius.y, 0.002f, 1e-7f);
  EXPECT_FLOAT_EQ(g.materials[2].subsurface.ior, 1.45f);
  EXPECT_FALSE(g.materials[3].subsurface.enabled);
}

TEST(GltfMaterial, BadSubsurfaceNamesTheField) {
  tinygltf::Model model;
  tinygltf::Material m = plain();
  m.extras = object({{"subsurface", object({{"radius_mm", triple(1, -2, 1)}})}});
  model.materials.push_back(m);
  render::SceneGeometry g;
  try {
    read_gltf_materials(model, "hand.gltf", g);
    FAIL() << "a negative mean free path was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("hand.gltf"), std::string::npos) << what;
    EXPECT_NE(what.find("/materials/0/extras/subsurface/radius_mm/1"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace gt::formats
