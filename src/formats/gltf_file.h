// Reading a glTF 2.0 file (.glb or .gltf, chosen by the file's magic bytes) with tinygltf: the GLB
// header is checked against the file size first, and tinygltf's errors and warnings become one-line
// InputErrors. File access goes through confined callbacks
// (no "." fallback, no path expansion). Images are decoded (stb_image) on load, once: callers keep the model.
#pragma once

#include <tiny_gltf.h>

#include <cstdint>
#include <string>

namespace gt::formats {

// What the models of one scene have used so far of the texture and triangle limits (common/input_policy.h).
struct GltfBudget {
  int64_t texture_bytes = 0;
  int64_t triangles = 0;
};

// A .glb without the 'glTF' magic is an error. Throws InputError(path, "", message). Under a confined
// policy every buffer and image URI (except data: URIs) must resolve inside the allowed roots (error names
// "/buffers/N/uri" or "/images/N/uri"); image headers are checked against the image and texture limits
// before decoding, the meshes against the triangle limits before any geometry is built. `budget`
// accumulates over the models of one scene (nullptr: this model alone).
tinygltf::Model load_gltf_model(const std::string& path, GltfBudget* budget = nullptr);

}  // namespace gt::formats
