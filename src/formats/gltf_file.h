// Reading a glTF 2.0 file (.glb or .gltf, chosen by the file's magic bytes) with tinygltf: the GLB
// header is checked against the file size first, and tinygltf's errors and warnings become one-line
// InputErrors. Images are decoded (stb_image) on load, once: callers keep the model.
#pragma once

#include <tiny_gltf.h>

#include <string>

namespace gt::formats {

// A .glb without the 'glTF' magic is an error. Throws InputError(path, "", message).
tinygltf::Model load_gltf_model(const std::string& path);

}  // namespace gt::formats
