// glTF meshes (glTF 2.0 spec section 3.7.2): one render::Mesh per TRIANGLES, TRIANGLE_STRIP or
// TRIANGLE_FAN primitive (POINTS and LINES are skipped with a warning). Normals are normalised (computed
// area-weighted where absent or zero); tangents are generated from UV derivatives when a normal-mapped
// primitive has none.
#pragma once

#include "render/scene_geometry.h"

#include <tiny_gltf.h>

#include <string>
#include <vector>

namespace gt::formats {

// Appends every primitive of every mesh to geometry.meshes (geometry.materials must already hold the
// model's materials). Returns, per glTF mesh, the indices of its render meshes.
std::vector<std::vector<int>> read_gltf_meshes(const tinygltf::Model& model, const std::string& path,
                                               render::SceneGeometry& geometry);

}  // namespace gt::formats
