// Extracting the hand skeleton from a glTF file (formats/gltf_skeleton.h; README "Hand model"; paper
// sections 3 and 6). Rest translations are re-expressed in each parent joint's rotation-only frame, so a
// model scaled by its root node, with helper nodes between joints, or with every joint flat under one
// armature node, gives the same rigid chain per finger.
#include "formats/gltf_skeleton.h"

#include "common/input_error.h"
#include "formats/gltf_node.h"
#include "hand/joint_frames.h"

#include <Imath/ImathMatrixAlgo.h>
#include <tiny_gltf.h>

#include <cmath>
#include <stdexcept>

namespace gt::formats {
namespace {

Imath::V3d translation_of(const Imath::M44d& m) { return {m[3][0], m[3][1], m[3][2]}; }

std::string node_label(const tinygltf::Model& model, int i) {
  return "node " + std::to_string(i) + " '" + model.nodes[i].name + "'";
}

}  // namespace

std::vector<int> joint_nodes_by_name(const tinygltf::Model& model, const std::string& path,
                                     const std::vector<JointMapEntry>& map) {
  std::vector<int> node_joint(model.nodes.size(), -1);
  std::vector<bool> mapped(model.nodes.size(), false);
  for (const JointMapEntry& e : map) {
    int found = -1;
    for (size_t i = 0; i < model.nodes.size(); ++i) {
      if (model.nodes[i].name != e.node_name) continue;
      if (found >= 0)
        throw InputError(e.file, e.where,
                         "node name '" + e.node_name + "' is carried by two nodes (" + std::to_string(found) + " and " +
                             std::to_string(i) + ") of " + path);
      found = static_cast<int>(i);
    }
    if (found < 0) throw InputError(e.file, e.where, "no node named '" + e.node_name + "' in " + path);
    node_joint[found] = e.joint;
    mapped[found] = true;
  }
  for (size_t i = 0; i < model.nodes.size(); ++i) {
    if (mapped[i]) continue;
    if (const auto n = parse_joint_name(model.nodes[i].name); n && !n->palm) node_joint[i] = n->joint;
  }
  std::array<int, kJointCount> first;
  first.fill(-1);
  for (size_t i = 0; i < node_joint.size(); ++i) {
    const int j = node_joint[i];
    if (j < 0) continue;
    if (first[j] >= 0) {
      const std::string what = "joint '" + std::string(kJointNames[j]) +
                               "' appears twice: " + node_label(model, first[j]) + " and " +
                               node_label(model, static_cast<int>(i));
      for (const JointMapEntry& e : map)
        if (e.joint == j) throw InputError(e.file, e.where, what + " of " + path);
      throw InputError(path, "/nodes/" + std::to_string(i), what);
    }
    first[j] = static_cast<int>(i);
  }
  return node_joint;
}

HandSkeletonGltf skeleton_from_gltf(const tinygltf::Model& model, const std::string& path,
                                    const std::vector<JointMapEntry>& map) {
  HandSkeletonGltf out;
  out.node_joint = joint_nodes_by_name(model, path, map);
  out.node.fill(-1);
  for (size_t i = 0; i < out.node_joint.size(); ++i)
    if (out.node_joint[i] >= 0) out.node[out.node_joint[i]] = static_cast<int>(i);
  for (int j = 0; j < kJointCount; ++j)
    if (out.node[j] < 0)
      throw InputError(path, "/nodes",
                       "missing joint node '" + std::string(kJointNames[j]) +
                           "' (a hand model names its 25 joint nodes as WebXR or OpenXR does, "
                           "or the scene's joint_map names them)");

  HandSide name_side = HandSide::Unknown;
  for (int j = 0; j < kJointCount; ++j) {
    const HandSide s = side_suffix(model.nodes[out.node[j]].name);
    if (s != HandSide::Unknown) name_side = s;
  }

  const auto world = gltf_node_world_transforms(model, path);
  std::array<Imath::M44d, kJointCount> file_rot;  // rotation-only world frames of the joint nodes
  std::array<Imath::V3d, kJointCount> pos;
  for (int j = 0; j < kJointCount; ++j) {
    const int node = out.node[j];
    const std::string where = "/nodes/" + std::to_string(node);
    const std::string name = model.nodes[node].name;
    Imath::M44d m = world[node];
    out.rest_world[j] = m;
    pos[j] = translation_of(m);
    Imath::V3d scl, shr;
    if (!Imath::extractAndRemoveScalingAndShear(m, scl, shr, false) || std::abs(scl.x) < 1e-12)
      throw InputError(path, where, "joint '" + name + "' has a singular (non-invertible) transform");
    if (std::abs(scl.x - scl.y) > 1e-6 * std::abs(scl.x) || std::abs(scl.x - scl.z) > 1e-6 * std::abs(scl.x))
      throw InputError(path, where, "joint '" + name + "' has non-uniform scale; bones must be rigid");
    m[3][0] = m[3][1] = m[3][2] = 0;
    file_rot[j] = m;
  }
  for (int j = 1; j < kJointCount; ++j)
    if ((pos[j] - pos[joint_parent(j)]).length() < 1e-7)
      throw InputError(path, "/nodes/" + std::to_string(out.node[j]),
                       "joint '" + model.nodes[out.node[j]].name + "' (" + std::string(kJointNames[j]) +
                           ") coincides with its parent joint '" + model.nodes[out.node[joint_parent(j)]].name +
                           "' (a bone of zero length)");

  JointFrames derived;
  try {
    derived = derive_joint_frames(pos, name_side);
  } catch (const std::invalid_argument& e) {
    throw InputError(path, "/nodes", e.what());
  }
  out.side = derived.side;
  out.file_frames = frames_follow_webxr(file_rot, pos, derived.dorsal);
  const std::array<Imath::M44d, kJointCount>& rot_world = out.file_frames ? file_rot : derived.rotation;

  std::array<JointRest, kJointCount> rest;
  for (int j = 0; j < kJointCount; ++j) {
    out.node_from_joint[j] = out.file_frames ? Imath::M44d() : file_rot[j] * rot_world[j].transposed();
    if (j == kWrist) {
      rest[j].translation = pos[j];
      rest[j].rotation = Imath::extractQuat(rot_world[j]);
    } else {
      const int p = joint_parent(j);
      const Imath::M44d parent_inv = rot_world[p].transposed();  // rotation: inverse = transpose
      rest[j].translation = (pos[j] - pos[p]) * parent_inv;
      rest[j].rotation = Imath::extractQuat(rot_world[j] * parent_inv);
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
