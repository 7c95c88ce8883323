// Geometry, materials and lights of a scene as plain data, independent of glTF and Embree: what the glTF
// loader produces and the renderer consumes. Bone meshes are static; they move only by instance transforms.
#pragma once
#include "render/material.h"
#include "render/skinning.h"
#include "render/texture.h"
#include <Imath/ImathMatrix.h>
#include <Imath/ImathVec.h>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>
namespace gt::render {
struct Mesh {  // one glTF primitive (triangles)
  std::string name;
  std::vector<Imath::V3f> positions;
  std::vector<Imath::V3f> normals;   // per vertex, unit; computed (area-weighted) if the file has none
  std::vector<Imath::V2f> uvs;       // TEXCOORD_0, empty if none
  std::vector<Imath::V4f> tangents;  // TANGENT, empty if none
  std::vector<uint32_t> indices;     // 3 per triangle
  int material = -1;                 // index into SceneGeometry::materials, -1 = default material
  SkinWeights skin;                  // JOINTS_n / WEIGHTS_n, normalised; empty if the primitive has none
};
struct MeshInstance {
  int mesh = 0;
  int joint = -1;      // WebXR joint index (hand/joints.h) whose bone carries it; -1 = static
  Imath::M44d offset;  // mesh-local -> joint-local frame (joint >= 0) or -> world (joint == -1)
  std::string node_name;
  // A deforming (skinned) instance: its world vertices come per frame from TracingScene::
  // set_deformed_vertices; vertex_joint is each vertex's dominant hand joint (bone-id AOV), -1 none.
  bool deforms = false;
  std::vector<int> vertex_joint;
};
struct Skin {  // a glTF skin (spec "Skins")
  std::string name;
  std::vector<int> joint_nodes;           // glTF node of each skin joint
  std::vector<Imath::M44d> inverse_bind;  // per joint, row vectors (identity when the file has none)
};
struct SkinnedInstance {  // a node with a mesh and a skin: its own transform is ignored
  int mesh = 0;
  int skin = 0;
  std::string node_name;
};
struct PunctualLight {  // KHR_lights_punctual, physical units
  enum class Type { Point, Spot, Directional } type = Type::Point;
  Imath::V3f color{1, 1, 1};
  float intensity = 1.0f;  // candela (point, spot) or lux (directional)
  float range = 0.0f;      // 0 = infinite
  float inner_cone_rad = 0.0f, outer_cone_rad = 0.785398f;
  Imath::V3f position{0, 0, 0};    // world
  Imath::V3f direction{0, 0, -1};  // world, unit, direction the light points (spot, directional)
  std::string name;
};
struct GltfCamera {
  float yfov_rad = 0.6f, aspect = 0.0f, znear = 0.01f;
  Imath::M44d world;  // camera looks down its local -Z, +Y up (glTF)
  std::string name;
};
struct SceneGeometry {
  std::vector<Mesh> meshes;
  std::vector<MeshInstance> instances;
  std::vector<Material> materials;
  std::vector<Texture> textures;
  std::vector<PunctualLight> lights;
  std::vector<GltfCamera> cameras;
  std::vector<Skin> skins;
  std::vector<SkinnedInstance> skinned;  // deformed per frame by the pipeline (render/skinning.h)
  // Append another scene's content (props), fixing up indices.
  void append(const SceneGeometry& other);
};
}  // namespace gt::render
