// glTF 2.0 (.glb/.gltf) -> render::SceneGeometry: triangle meshes, metallic-roughness materials and
// their textures, KHR_lights_punctual lights, KHR_materials_emissive_strength and perspective cameras;
// mesh instances attach to the nearest WebXR-named ancestor node (README "Hand model").
// Every malformed input throws gt::InputError naming the file and a JSON pointer ("/accessors/4").
#pragma once

#include "formats/gltf_file.h"
#include "formats/gltf_node.h"
#include "render/scene_geometry.h"

#include <Imath/ImathMatrix.h>
#include <tiny_gltf.h>

#include <string>
#include <vector>

namespace gt::formats {

// Meshes (one per TRIANGLES/STRIP/FAN primitive; POINTS/LINES are skipped with a warning on stderr),
// materials, textures (sRGB decoded for base colour and emissive), lights and cameras of the default
// scene. Instances: every node with a mesh; its joint is the nearest ancestor-or-self node whose name is a
// WebXR joint name (hand/joints.h), offset = transform from the mesh node to that joint node; nodes
// under no joint are static (joint -1, offset = node world transform * extra_root). extra_root is also
// applied to lights and cameras. Normals are normalised (computed area-weighted if absent); tangents
// are generated from uv derivatives when a normal-mapped primitive has none.
// node_joint (formats/gltf_skeleton.h joint_nodes_by_name), if given, says which nodes are joints
// instead of the exact WebXR names (OpenXR-style names, a scene's joint map).
render::SceneGeometry load_gltf_geometry(const tinygltf::Model& model, const std::string& path,
                                         const Imath::M44d& extra_root = Imath::M44d(),
                                         const std::vector<int>* node_joint = nullptr);

}  // namespace gt::formats
