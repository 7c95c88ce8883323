// glTF file loading (formats/gltf_file.h; glTF 2.0 spec section 4.4.2, the GLB header).
#include "formats/gltf_file.h"

#include "common/input_error.h"

#include <cstdint>
#include <cstring>
#include <fstream>

namespace gt::formats {

namespace {

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  for (char& c : s)
    if (c == '\n') c = ';';
  return s;
}

}  // namespace

tinygltf::Model load_gltf_model(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path, "", "cannot open glTF file");
  unsigned char header[12] = {};
  f.read(reinterpret_cast<char*>(header), 12);
  const std::streamsize got = f.gcount();
  const bool binary = got >= 4 && std::memcmp(header, "glTF", 4) == 0;
  f.seekg(0, std::ios::end);
  const auto file_size = static_cast<uint64_t>(f.tellg());
  f.close();
  if (binary) {
    // GLB header: magic, version, total length (little-endian u32; spec 4.4.2).
    const auto u32 = [&](int at) {
      return uint32_t(header[at]) | uint32_t(header[at + 1]) << 8 | uint32_t(header[at + 2]) << 16 |
             uint32_t(header[at + 3]) << 24;
    };
    if (got < 12) throw InputError(path, "", "truncated GLB: shorter than its 12-byte header");
    if (u32(4) != 2) throw InputError(path, "", "GLB version " + std::to_string(u32(4)) + ", expected 2");
    if (u32(8) > file_size)
      throw InputError(path, "", "truncated GLB: header declares " + std::to_string(u32(8)) + " bytes, file has " +
                                     std::to_string(file_size));
  }
  const bool glb_name = path.size() >= 4 && (path.compare(path.size() - 4, 4, ".glb") == 0 ||
                                             path.compare(path.size() - 4, 4, ".GLB") == 0);
  if (glb_name && !binary) throw InputError(path, "", "not a GLB file: wrong magic (expected 'glTF')");
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warning;
  const bool ok = binary ? loader.LoadBinaryFromFile(&model, &err, &warning, path)
                         : loader.LoadASCIIFromFile(&model, &err, &warning, path);
  if (!ok || !err.empty()) throw InputError(path, "", "cannot load glTF: " + trimmed(err.empty() ? "unknown error" : err));
  if (!warning.empty()) throw InputError(path, "", "glTF loader warning: " + trimmed(warning));
  return model;
}

}  // namespace gt::formats
