// Reading glTF accessors (Khronos glTF 2.0 spec sections 3.6-3.7): every accessor is bounds-checked
// against its buffer view and buffer before a byte is read, so truncated or hostile files end in an
// InputError naming the JSON pointer ("/accessors/4").
#pragma once

#include <tiny_gltf.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace gt::formats {

// "/section/i": the JSON pointer of element i of a top-level glTF array.
std::string gltf_pointer(const char* section, std::size_t i);

// A warning about a glTF file on stderr ("warning: file: where: what"); loading goes on.
void gltf_warning(const std::string& path, const std::string& where, const std::string& what);

// A validated, strided view of one accessor's elements.
struct ElementView {
  const unsigned char* data = nullptr;  // null: no bufferView, all zeros (spec 3.6.2.3)
  std::size_t stride = 0;
  std::size_t count = 0;
  int components = 0;
  int component_type = 0;
  bool normalized = false;
};

// Accessor `index`, as used for `used_as` (a JSON pointer naming the referring field).
ElementView view_accessor(const tinygltf::Model& model, const std::string& path, int index, const std::string& used_as);

// A float attribute with `ncomp` components, every element finite; `allow_normalized` admits
// normalized u8/u16 (texture coordinates).
std::vector<float> read_float_attribute(const tinygltf::Model& model, const std::string& path, int index,
                                        const std::string& used_as, int ncomp, bool allow_normalized);

// Indices (u8, u16 or u32 SCALAR), each < vertex_count.
std::vector<uint32_t> read_indices(const tinygltf::Model& model, const std::string& path, int index,
                                   const std::string& used_as, std::size_t vertex_count);

}  // namespace gt::formats
