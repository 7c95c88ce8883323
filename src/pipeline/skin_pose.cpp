// Skin joints -> skeleton joints, and skinned vertices at a pose (pipeline/skin_pose.h).
#include "pipeline/skin_pose.h"

#include "common/input_error.h"
#include "formats/gltf_node.h"
#include "hand/joint_names.h"

#include <tiny_gltf.h>

namespace gt::pipeline {

std::vector<SkinBinding> bind_skins(const tinygltf::Model& model, const std::string& path,
                                    const formats::HandSkeletonGltf& hand, const render::SceneGeometry& geo) {
  const auto world = formats::gltf_node_world_transforms(model, path);
  std::vector<int> parent(model.nodes.size(), -1);
  for (size_t i = 0; i < model.nodes.size(); ++i)
    for (int c : model.nodes[i].children)
      if (c >= 0 && static_cast<size_t>(c) < parent.size()) parent[c] = static_cast<int>(i);
  const BonePose rest = hand.skeleton.rest_pose();
  std::vector<bool> used(geo.skins.size(), false);
  for (const auto& s : geo.skinned) used[s.skin] = true;
  std::vector<SkinBinding> out(geo.skins.size());
  for (size_t si = 0; si < geo.skins.size(); ++si) {
    const render::Skin& skin = geo.skins[si];
    SkinBinding& b = out[si];
    int hand_joints = 0;
    for (size_t k = 0; k < skin.joint_nodes.size(); ++k) {
      const int node = skin.joint_nodes[k];
      int follow = -1;
      const auto name = parse_joint_name(model.nodes[node].name);
      if (hand.node_joint[node] >= 0) {
        follow = hand.node_joint[node];
        ++hand_joints;
      } else if (name && name->palm) {
        follow = kWrist;
        ++hand_joints;
      } else {
        for (int a = parent[node]; a >= 0 && follow < 0; a = parent[a]) follow = hand.node_joint[a];
      }
      b.follow.push_back(follow);
      // Node world at a pose = node rest world * (skeleton rest world of `follow`)^-1 * its posed world.
      const Imath::M44d node_rest = skin.inverse_bind[k] * world[node];
      b.to_skeleton.push_back(follow >= 0 ? node_rest * rest.world[follow].inverse() : node_rest);
    }
    if (used[si] && hand_joints == 0)
      throw InputError(path, "/skins/" + std::to_string(si),
                       "none of its " + std::to_string(skin.joint_nodes.size()) +
                           " joints is a hand joint (WebXR or OpenXR names, or the scene's joint_map)");
  }
  return out;
}

std::vector<Imath::M44d> skin_matrices(const SkinBinding& b, const BonePose& pose) {
  std::vector<Imath::M44d> m(b.follow.size());
  for (size_t k = 0; k < m.size(); ++k)
    m[k] = b.follow[k] >= 0 ? b.to_skeleton[k] * pose.world[b.follow[k]] : b.to_skeleton[k];
  return m;
}

void pose_skinned_instance(const render::SceneGeometry& geo, const std::vector<SkinBinding>& bindings, size_t i,
                           const BonePose& pose, render::SkinningMethod method, std::vector<Imath::V3f>& positions,
                           std::vector<Imath::V3f>& normals) {
  const render::SkinnedInstance& s = geo.skinned[i];
  const render::Mesh& mesh = geo.meshes[s.mesh];
  render::skin_vertices(mesh.skin, skin_matrices(bindings[s.skin], pose), method, mesh.positions, mesh.normals,
                        positions, normals);
}

}  // namespace gt::pipeline
