// glTF node transforms (Khronos glTF 2.0 spec section 3.5.2): a node's local matrix or TRS, and world
// transforms of a node tree, as Imath row-vector matrices (p_parent = p * M). Validated: NaN, a zero
// quaternion, a singular transform, a child index out of range, a node with two parents or a cycle are
// InputErrors naming the node's JSON pointer.
#pragma once

#include <Imath/ImathMatrix.h>

#include <string>
#include <vector>

namespace tinygltf {
class Model;
}

namespace gt::formats {

// The local transform of node `index` (matrix or TRS).
Imath::M44d gltf_node_local_transform(const tinygltf::Model& model, int index, const std::string& path);

// World transform of every node (row vectors), whatever scene it belongs to.
std::vector<Imath::M44d> gltf_node_world_transforms(const tinygltf::Model& model, const std::string& path);

}  // namespace gt::formats
