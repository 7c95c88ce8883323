// The hand model is a glTF file: its node tree, named with the 25 WebXR joint names, is the
// skeleton; node transforms are the rest pose; bone meshes hang under their joint nodes
// (README "Hand model"). Any bone lengths work (paper section 6).
#pragma once

#include "hand/skeleton.h"

#include <Imath/ImathMatrix.h>

#include <array>
#include <string>
#include <vector>

namespace tinygltf {
class Model;
}

namespace gt::formats {

struct HandSkeletonGltf {
  Skeleton skeleton;
  std::array<int, kJointCount> node{};              // glTF node index of each joint
  std::array<Imath::M44d, kJointCount> rest_world;  // the glTF's own world transform of each joint node
};

// Throws InputError(path, "/nodes (joint 'index-finger-tip')", what) when a joint is missing, appears
// twice, is not a descendant of its WebXR parent, or has zero length; and on non-uniform scale.
HandSkeletonGltf skeleton_from_gltf(const tinygltf::Model& model, const std::string& path);

}  // namespace gt::formats
