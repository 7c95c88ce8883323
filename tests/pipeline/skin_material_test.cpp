// The scene's "skin" override (pipeline/skin_material.h, issue 13): the hand file's skinned meshes get a
// random-walk subsurface copy of their material with the scene's values; rigid bones keep theirs.
#include "pipeline/scene_file.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace gt::pipeline {
namespace {

TEST(SkinMaterial, SceneOverrideMakesTheSkinnedMeshesSubsurfaceOnly) {
  const auto scene = load_scene(std::string(GT_SOURCE_DIR) + "/scenes/skin-counting.json");
  const render::SceneGeometry& g = scene->hand_geometry;
  ASSERT_FALSE(g.skinned.empty());
  std::set<int> skinned_meshes;
  for (const auto& s : g.skinned) {
    skinned_meshes.insert(s.mesh);
    const int mi = g.meshes[s.mesh].material;
    ASSERT_GE(mi, 0);
    const render::Material& m = g.materials[mi];
    EXPECT_TRUE(m.subsurface.enabled);
    EXPECT_NEAR(m.subsurface.radius.x, 3.67e-3f, 1e-7f);  // radius_mm of the scene, in metres
    EXPECT_NEAR(m.subsurface.radius.z, 0.68e-3f, 1e-7f);
    EXPECT_FLOAT_EQ(m.subsurface.ior, 1.4f);
    EXPECT_FLOAT_EQ(m.base_color_factor.y, 0.56f);
    EXPECT_FLOAT_EQ(m.roughness_factor, 0.45f);
  }
  int rigid = 0;
  for (size_t i = 0; i < g.meshes.size(); ++i) {
    if (skinned_meshes.count(static_cast<int>(i))) continue;
    ++rigid;
    const int mi = g.meshes[i].material;
    if (mi >= 0) {
      EXPECT_FALSE(g.materials[mi].subsurface.enabled) << g.meshes[i].name;
    }
  }
  EXPECT_GT(rigid, 10);  // hand-skin.glb carries the bone meshes too
}

}  // namespace
}  // namespace gt::pipeline
