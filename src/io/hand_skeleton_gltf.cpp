// Extracting the hand skeleton from a glTF node tree (README "Hand model"; paper sections 3 and 6).
// Rest translations are re-expressed in each parent joint's rotation-only frame, so a model scaled
// by its root node, or with helper nodes between joints, still gives one rigid chain per finger.
#include "io/hand_skeleton_gltf.h"

#include "common/input_error.h"

#include <Imath/ImathMatrixAlgo.h>
#include <tiny_gltf.h>

#include <cmath>
#include <functional>

namespace gt::io {
namespace {

Imath::M44d node_local(const tinygltf::Node& n) {
  if (n.matrix.size() == 16) {
    // glTF stores column-major column-vector matrices: the same 16 numbers, read row-major, are the
    // row-vector matrix Imath uses.
    const auto& m = n.matrix;
    return Imath::M44d(m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8], m[9], m[10], m[11], m[12], m[13], m[14],
                       m[15]);
  }
  Imath::M44d s, r, t;
  if (n.scale.size() == 3) s.setScale(Imath::V3d(n.scale[0], n.scale[1], n.scale[2]));
  if (n.rotation.size() == 4) {
    Imath::Quatd q(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
    r = q.normalized().toMatrix44();
  }
  if (n.translation.size() == 3) t.setTranslation(Imath::V3d(n.translation[0], n.translation[1], n.translation[2]));
  return s * r * t;  // column-vector T * R * S
}

bool finite(const Imath::M44d& m) {
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      if (!std::isfinite(m[i][j])) return false;
  return true;
}

Imath::V3d translation_of(const Imath::M44d& m) { return {m[3][0], m[3][1], m[3][2]}; }

}  // namespace

std::vector<Imath::M44d> gltf_node_world_transforms(const tinygltf::Model& model, const std::string& path) {
  const size_t n = model.nodes.size();
  std::vector<Imath::M44d> world(n);
  std::vector<int> parent(n, -1);
  for (size_t i = 0; i < n; ++i)
    for (int c : model.nodes[i].children) {
      if (c < 0 || static_cast<size_t>(c) >= n)
        throw InputError(path, "/nodes/" + std::to_string(i) + "/children", "child index out of range");
      if (parent[c] >= 0)
        throw InputError(path, "/nodes/" + std::to_string(c), "node has more than one parent (not a tree)");
      parent[c] = static_cast<int>(i);
    }
  std::vector<int> state(n, 0);  // 0 todo, 1 in progress, 2 done
  std::function<void(int)> visit = [&](int i) {
    if (state[i] == 2) return;
    if (state[i] == 1) throw InputError(path, "/nodes/" + std::to_string(i), "node hierarchy has a cycle");
    state[i] = 1;
    const Imath::M44d local = node_local(model.nodes[i]);
    if (!finite(local))
      throw InputError(path, "/nodes/" + std::to_string(i), "node '" + model.nodes[i].name + "' has a non-finite transform");
    if (parent[i] >= 0) {
      visit(parent[i]);
      world[i] = local * world[parent[i]];
    } else {
      world[i] = local;
    }
    state[i] = 2;
  };
  for (size_t i = 0; i < n; ++i) visit(static_cast<int>(i));
  return world;
}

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

}  // namespace gt::io
