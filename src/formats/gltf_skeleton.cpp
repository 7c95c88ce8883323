// Extracting the hand skeleton from a glTF node tree (README "Hand model"; paper sections 3 and 6).
// Rest translations are re-expressed in each parent joint's rotation-only frame, so a model scaled
// by its root node, or with helper nodes between joints, still gives one rigid chain per finger.
#include "formats/gltf_skeleton.h"

#include "common/input_error.h"
#include "formats/gltf_node.h"

#include <Imath/ImathMatrixAlgo.h>
#include <tiny_gltf.h>

#include <cmath>

namespace gt::formats {
namespace {

Imath::V3d translation_of(const Imath::M44d& m) { return {m[3][0], m[3][1], m[3][2]}; }

}  // namespace

HandSkeletonGltf skeleton_from_gltf(const tinygltf::Model& model, const std::string& path) {
  HandSkeletonGltf out;
  out.node.fill(-1);
  for (size_t i = 0; i < model.nodes.size(); ++i) {
    const auto j = joint_index(model.nodes[i].name);
    if (!j) continue;
    if (out.node[*j] >= 0)
      throw InputError(path, "/nodes/" + std::to_string(i), "joint '" + model.nodes[i].name + "' appears twice");
    out.node[*j] = static_cast<int>(i);
  }
  for (int j = 0; j < kJointCount; ++j)
    if (out.node[j] < 0)
      throw InputError(path, "/nodes", "missing WebXR joint node '" + std::string(kJointNames[j]) +
                                           "' (a hand model names its 25 joint nodes as WebXR does)");

  std::vector<int> parent(model.nodes.size(), -1);
  for (size_t i = 0; i < model.nodes.size(); ++i)
    for (int c : model.nodes[i].children)
      if (c >= 0 && static_cast<size_t>(c) < parent.size()) parent[c] = static_cast<int>(i);
  const auto world = gltf_node_world_transforms(model, path);

  std::array<JointRest, kJointCount> rest;
  std::array<Imath::M44d, kJointCount> rot_world;  // rotation-only world frames
  for (int j = 0; j < kJointCount; ++j) {
    const int node = out.node[j];
    const std::string where = "/nodes/" + std::to_string(node);
    const std::string name(kJointNames[j]);
    if (j != kWrist) {
      // The joint must sit below its WebXR parent in the node tree.
      const int want = out.node[joint_parent(j)];
      int a = parent[node];
      while (a >= 0 && a != want) a = parent[a];
      if (a != want)
        throw InputError(path, where, "joint '" + name + "' is not a descendant of its parent joint '" +
                                          std::string(kJointNames[joint_parent(j)]) + "'");
    }
    Imath::M44d m = world[node];
    out.rest_world[j] = m;
    Imath::V3d scl, shr;
    if (!Imath::extractAndRemoveScalingAndShear(m, scl, shr, false) || std::abs(scl.x) < 1e-12)
      throw InputError(path, where, "joint '" + name + "' has a singular (non-invertible) transform");
    if (std::abs(scl.x - scl.y) > 1e-6 * std::abs(scl.x) || std::abs(scl.x - scl.z) > 1e-6 * std::abs(scl.x))
      throw InputError(path, where, "joint '" + name + "' has non-uniform scale; bones must be rigid");
    m[3][0] = m[3][1] = m[3][2] = 0;
    rot_world[j] = m;
    const Imath::Quatd q_world = Imath::extractQuat(m);
    if (j == kWrist) {
      rest[j].translation = translation_of(world[node]);
      rest[j].rotation = q_world;
    } else {
      const int p = joint_parent(j);
      const Imath::M44d parent_inv = rot_world[p].transposed();  // rotation: inverse = transpose
      const Imath::V3d offset = translation_of(world[node]) - translation_of(world[out.node[p]]);
      rest[j].translation = offset * parent_inv;
      rest[j].rotation = Imath::extractQuat(m * parent_inv);
    }
  }
  try {
    out.skeleton = Skeleton(rest);
  } catch (const std::invalid_argument& e) {
    throw InputError(path, "/nodes", e.what());
  }
  return out;
}

}  // namespace gt::formats
