// Building glTF 2.0 models in memory (tinygltf) and writing them as GLB: buffer views and accessors in
// one binary buffer, merging a loaded model into another (index fix-ups), renderer meshes and
// KHR_lights_punctual lights as glTF objects. The composition of an exported scene is pipeline's.
#pragma once

#include "render/material.h"
#include "render/scene_geometry.h"

#include <Imath/ImathQuat.h>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include <cstddef>
#include <string>
#include <vector>

namespace gt::formats {

// A JSON value (extras) as tinygltf's Value.
tinygltf::Value to_gltf_value(const nlohmann::json& j);
// glTF quaternion order (x, y, z, w) of an Imath quaternion (r = w).
std::vector<double> gltf_quat(const Imath::Quatd& q);

// Appends a 4-byte aligned bufferView (buffer 0, which must exist) and returns its index.
int add_buffer_view(tinygltf::Model& m, const void* data, std::size_t bytes, int target);
// A FLOAT accessor of `components` per element over a new buffer view; with_bounds sets min/max.
int add_float_accessor(tinygltf::Model& m, const std::vector<float>& values, int type, int components, int target,
                       bool with_bounds);

struct AppendedModel {
  int node_offset = 0;
  std::vector<int> roots;  // the source's default-scene roots, in the destination's numbering
};
// Copies everything a scene needs from src into dst (buffers merged into dst buffer 0); animations and
// skins are not copied.
AppendedModel append_model(tinygltf::Model& dst, const tinygltf::Model& src, const std::string& path);

// A node's `matrix` rewritten as translation / rotation / scale (animated nodes must not use `matrix`).
void matrix_to_trs(tinygltf::Node& n);

void use_extension(tinygltf::Model& m, const std::string& extension);

// A renderer mesh (world-space positions: area-light quads, cyclorama) as a glTF mesh + material.
int add_render_mesh(tinygltf::Model& m, const render::Mesh& mesh, const render::Material& material);

// A KHR_lights_punctual light; inner/outer cone angles (radians) only for "spot".
int add_punctual_light(tinygltf::Model& m, const std::string& name, const std::string& type, const Imath::V3f& color,
                       double intensity, double range, double inner, double outer);
void attach_light(tinygltf::Node& n, int light);

// Writes a GLB (one buffer in the BIN chunk) atomically (temp name + rename).
// Throws std::runtime_error naming the file on failure.
void write_glb(const tinygltf::Model& model, const std::string& path);

}  // namespace gt::formats
