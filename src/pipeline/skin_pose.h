// Posing the hand's skinned meshes (issue 13 deliverable 2): every skin joint follows a hand joint of
// the skeleton (a joint node itself; the OpenXR palm and other helper nodes follow the nearest hand
// joint above them, the palm the wrist; nodes under no joint stay still), so a skinned hand is posed by
// the same motion model as the rigid bones. The skinned node's own transform is ignored (glTF spec).
#pragma once

#include "formats/gltf_skeleton.h"
#include "hand/skeleton.h"
#include "render/scene_geometry.h"
#include "render/render_settings.h"
#include "render/skinning.h"

#include <Imath/ImathMatrix.h>

#include <string>
#include <vector>

namespace tinygltf {
class Model;
}

namespace gt::render {
class Renderer;
}

namespace gt::pipeline {

// One skin's joints bound to the skeleton: skin matrix k at a pose = to_skeleton[k] * pose.world[follow[k]]
// (follow -1: to_skeleton[k] alone, a node that never moves).
struct SkinBinding {
  std::vector<int> follow;
  std::vector<Imath::M44d> to_skeleton;
};

// Throws InputError(path, "/skins/i", ...) when no joint of a used skin is a hand joint.
std::vector<SkinBinding> bind_skins(const tinygltf::Model& model, const std::string& path,
                                    const formats::HandSkeletonGltf& hand, const render::SceneGeometry& geo);

std::vector<Imath::M44d> skin_matrices(const SkinBinding& b, const BonePose& pose);

// World positions and unit normals of skinned instance `i` of `geo` at `pose`.
void pose_skinned_instance(const render::SceneGeometry& geo, const std::vector<SkinBinding>& bindings, size_t i,
                           const BonePose& pose, render::SkinningMethod method, std::vector<Imath::V3f>& positions,
                           std::vector<Imath::V3f>& normals);

}  // namespace gt::pipeline

namespace gt::pipeline {

struct Scene;

// The scene hand's skinned meshes, bound once to the skeleton (instances of scene_geometry() that
// deform), posed per frame at every motion step over the shutter.
class SkinnedHand {
 public:
  SkinnedHand(const Scene& scene, const render::SceneGeometry& geometry);
  bool empty() const { return instances_.empty(); }

  struct Deformed {
    int instance = -1;                                        // index in geometry.instances
    std::vector<std::vector<Imath::V3f>> positions, normals;  // per motion step (one if it holds still)
  };
  std::vector<Deformed> pose(const Scene& scene, const render::RenderSettings& settings, int frame) const;
  // For motion vectors: every skinned instance's vertices at frames frame - 1, frame, frame + 1 (clamped
  // to 1 .. last_frame, no shutter) into renderer.set_neighbour_vertices.
  void set_neighbour_vertices(render::Renderer& renderer, const Scene& scene, const render::RenderSettings& settings,
                              int frame, int last_frame) const;

 private:
  const render::SceneGeometry& geometry_;
  std::vector<SkinBinding> bindings_;
  std::vector<int> instances_;  // instance index of skinned[k]
};

}  // namespace gt::pipeline
