// The hand model is a glTF file whose joint nodes are found by name (issue 13): WebXR names, OpenXR-style
// names (hand/joint_names.h) or a scene's explicit joint map. The skeleton's parent relations are the
// WebXR joint tree, not the node tree: joints may nest (our hand-bones.glb), sit flat under an armature
// (the WebXR generic hand) or have helper nodes between them. The rest pose is the joints' world
// transforms. Articulation frames: the file's own when they follow the WebXR convention (local -Z along
// each bone, +Y dorsal), else derived from the joint positions and the palm (hand/joint_frames.h).
// Bone meshes hang under their joint nodes (README "Hand model"). Any bone lengths work (paper section 6).
#pragma once

#include "hand/joint_names.h"
#include "hand/skeleton.h"

#include <Imath/ImathMatrix.h>

#include <array>
#include <string>
#include <vector>

namespace tinygltf {
class Model;
}

namespace gt::formats {

// One entry of a scene's "joint_map": node `node_name` is WebXR joint `joint`. Errors about the entry
// are reported as InputError(file, where, ...).
struct JointMapEntry {
  std::string node_name;
  int joint = -1;
  std::string file, where;
};

struct HandSkeletonGltf {
  Skeleton skeleton;
  std::array<int, kJointCount> node{};              // glTF node index of each joint
  std::array<Imath::M44d, kJointCount> rest_world;  // the glTF's own world transform of each joint node
  // Rotation taking the skeleton's joint frame to the node's (row vectors: node world rotation =
  // node_from_joint * skeleton rest world rotation); identity when the file's frames are used.
  std::array<Imath::M44d, kJointCount> node_from_joint;
  std::vector<int> node_joint;  // glTF node -> WebXR joint, -1 for other nodes
  bool file_frames = true;      // the file's joint frames follow WebXR and are used
  HandSide side = HandSide::Right;
};

// The WebXR joint each node names (by its name or the map), -1 for others. Throws InputError naming the
// node when two nodes name one joint, or the map entry naming no node.
std::vector<int> joint_nodes_by_name(const tinygltf::Model& model, const std::string& path,
                                     const std::vector<JointMapEntry>& map = {});

// Throws InputError(path, "/nodes/7", what) when a joint is missing, appears twice, has zero length,
// a singular or non-uniformly scaled transform; and InputError(entry.file, entry.where, ...) for a map
// entry naming no node.
HandSkeletonGltf skeleton_from_gltf(const tinygltf::Model& model, const std::string& path,
                                    const std::vector<JointMapEntry>& map = {});

}  // namespace gt::formats
