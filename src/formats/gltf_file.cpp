// glTF file loading (formats/gltf_file.h; glTF 2.0 spec section 4.4.2, the GLB header; issue 18 for the
// confinement and limits).
#include "formats/gltf_file.h"

#include "common/input_error.h"
#include "common/input_policy.h"
#include "common/printable.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <optional>

namespace gt::formats {

namespace {
namespace fs = std::filesystem;

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  for (char& c : s)
    if (c == '\n') c = ';';
  return s;
}

uint32_t le32(const unsigned char* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}
uint32_t be32(const unsigned char* p) {
  return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | uint32_t(p[3]);
}

// tinygltf's URI decoding (dlib::urldecode: %XX and '+'), so the check sees the path it will open.
std::string url_decoded(const std::string& s) {
  const auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return 0;
  };
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '+')
      out += ' ';
    else if (s[i] == '%' && s.size() > i + 2) {
      out += static_cast<char>(hex(s[i + 1]) << 4 | hex(s[i + 2]));
      i += 2;
    } else
      out += s[i];
  }
  return out;
}

struct LoadContext {
  std::string path;     // the glTF file
  std::string basedir;  // its folder as tinygltf joins it
  GltfBudget* budget;
  std::optional<InputError> error;  // the first refusal, thrown after tinygltf returns
};

void refuse(LoadContext& c, const std::string& where, const std::string& what) {
  if (!c.error) c.error.emplace(c.path, where, what);
}

// The file tinygltf asks for, as it joins it: basedir/uri (the "." fallback is refused: a URI is
// relative to the glTF, never to the working directory).
bool under_basedir(const LoadContext& c, const std::string& p) {
  return c.basedir.empty() || (p.size() > c.basedir.size() && p.compare(0, c.basedir.size(), c.basedir) == 0);
}

bool fs_exists(const std::string& p, void* user) {
  const auto& c = *static_cast<LoadContext*>(user);
  std::error_code ec;
  return under_basedir(c, p) && !confinement_error(p) && fs::is_regular_file(p, ec);
}

std::string fs_expand(const std::string& p, void*) { return p; }  // no ~ or $VAR expansion

bool fs_read(std::vector<unsigned char>* out, std::string* err, const std::string& p, void* user) {
  auto& c = *static_cast<LoadContext*>(user);
  if (!under_basedir(c, p) || confinement_error(p)) {
    refuse(c, "", "refused to read " + quote(p, 120) + ": outside the allowed roots");
    if (err) *err = "outside the allowed roots";
    return false;
  }
  // The file the glTF names, opened once and checked as opened (a symlink swapped after the check above
  // is refused: common/input_policy.h open_confined).
  try {
    const OpenedFile f = open_confined(c.path, "", p);
    if (f.size() > policy().limits.file_bytes) {
      refuse(c, "",
             "file " + quote(p, 120) + " has " + std::to_string(f.size()) + " bytes, which exceeds the " +
                 limit_hint("file_mb"));
      if (err) *err = "too large";
      return false;
    }
    const std::string bytes = f.read_all(c.path, "");
    out->assign(bytes.begin(), bytes.end());
    return true;
  } catch (const InputError& e) {
    // Outside the roots after all, or not a readable regular file (fs_exists said it was): the error.
    if (!c.error) c.error.emplace(e);
    if (err) *err = "cannot read";
    return false;
  }
}

bool fs_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err = "writing is not allowed while loading";
  return false;
}

// Width, height and bytes per channel from a PNG or JPEG header; nullopt for anything else.
struct ImageHeader {
  int64_t width, height, bytes_per_channel;
};
std::optional<ImageHeader> image_header(const unsigned char* b, int size) {
  static const unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (size >= 26 && std::memcmp(b, kPng, 8) == 0 && std::memcmp(b + 12, "IHDR", 4) == 0)
    return ImageHeader{be32(b + 16), be32(b + 20), b[24] == 16 ? 2 : 1};
  if (size >= 4 && b[0] == 0xFF && b[1] == 0xD8) {
    // JPEG: walk the marker segments to the first start-of-frame (SOF0..SOF15 but DHT, JPG, DAC).
    int i = 2;
    while (i + 9 < size) {
      if (b[i] != 0xFF) return std::nullopt;
      const unsigned char m = b[i + 1];
      if (m == 0xFF) {
        ++i;
        continue;
      }
      const int len = b[i + 2] << 8 | b[i + 3];
      if (m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC)
        return ImageHeader{b[i + 7] << 8 | b[i + 8], b[i + 5] << 8 | b[i + 6], b[i + 4] > 8 ? 2 : 1};
      if (len < 2) return std::nullopt;
      i += 2 + len;
    }
  }
  return std::nullopt;
}

bool load_image(tinygltf::Image* image, const int index, std::string* err, std::string* warn, int req_w, int req_h,
                const unsigned char* bytes, int size, void* user) {
  auto& c = *static_cast<LoadContext*>(user);
  const std::string where = "/images/" + std::to_string(index);
  const auto h = image_header(bytes, size);
  if (!h) {
    refuse(c, where, "unsupported image data: expected PNG or JPEG");
    if (err) *err = "unsupported image";
    return false;
  }
  const InputLimits& lim = policy().limits;
  // Each side at most 2^24 (stb_image's own bound) before multiplying: two u32 sides would overflow.
  constexpr int64_t kMaxSide = int64_t{1} << 24;
  if (h->width > kMaxSide || h->height > kMaxSide) {
    refuse(c, where,
           "image of " + std::to_string(h->width) + "x" + std::to_string(h->height) + " pixels exceeds the " +
               limit_hint("image_mpixels"));
    if (err) *err = "image refused";
    return false;
  }
  const int64_t pixels = h->width * h->height;
  const int64_t decoded = pixels * 4 * h->bytes_per_channel;  // stb_image may expand to RGBA
  if (h->width < 1 || h->height < 1) {
    refuse(c, where, "image header declares " + std::to_string(h->width) + "x" + std::to_string(h->height) + " pixels");
  } else if (pixels > lim.image_pixels) {
    refuse(c, where,
           "image of " + std::to_string(h->width) + "x" + std::to_string(h->height) + " pixels exceeds the " +
               limit_hint("image_mpixels"));
  } else if (c.budget->texture_bytes + decoded > lim.texture_bytes) {
    refuse(c, where,
           "decoding this " + std::to_string(h->width) + "x" + std::to_string(h->height) +
               " image would bring the scene's textures to " +
               std::to_string((c.budget->texture_bytes + decoded) >> 20) + " MiB, which exceeds the " +
               limit_hint("texture_mb"));
  }
  if (c.error) {
    if (err) *err = "image refused";
    return false;
  }
  c.budget->texture_bytes += decoded;
  return tinygltf::LoadImageData(image, index, err, warn, req_w, req_h, bytes, size, nullptr);
}

// Every URI of buffers and images (not data: URIs) checked against the roots before tinygltf reads one,
// so the error names the field.
void check_uris(const std::string& path, const std::string& json_text) {
  if (!policy().confined) return;
  const nlohmann::json doc = nlohmann::json::parse(json_text, nullptr, false);
  if (!doc.is_object()) return;  // tinygltf reports the syntax error
  const fs::path folder = fs::path(path).parent_path();
  for (const char* section : {"buffers", "images"}) {
    const auto it = doc.find(section);
    if (it == doc.end() || !it->is_array()) continue;
    for (size_t i = 0; i < it->size(); ++i) {
      const auto& item = (*it)[i];
      if (!item.is_object()) continue;
      const auto uri = item.find("uri");
      if (uri == item.end() || !uri->is_string()) continue;
      const std::string u = uri->get<std::string>();
      if (u.rfind("data:", 0) == 0) continue;
      const std::string where = std::string("/") + section + "/" + std::to_string(i) + "/uri";
      const std::string decoded = url_decoded(u);
      if (fs::path(decoded).is_absolute())
        throw InputError(path, where,
                         "absolute path " + quote(u, 120) + " refused: a URI must be relative to the glTF");
      if (const auto why = confinement_error(folder / decoded))
        throw InputError(path, where, "path " + quote(u, 120) + " " + *why);
    }
  }
}

void check_triangles(const tinygltf::Model& m, const std::string& path, GltfBudget& budget) {
  const InputLimits& lim = policy().limits;
  std::vector<int64_t> per_mesh(m.meshes.size(), 0);
  for (size_t mi = 0; mi < m.meshes.size(); ++mi) {
    for (const auto& prim : m.meshes[mi].primitives) {
      int64_t count = 0;
      if (prim.indices >= 0 && static_cast<size_t>(prim.indices) < m.accessors.size()) {
        count = static_cast<int64_t>(m.accessors[prim.indices].count);
      } else if (const auto pos = prim.attributes.find("POSITION");
                 pos != prim.attributes.end() && pos->second >= 0 &&
                 static_cast<size_t>(pos->second) < m.accessors.size()) {
        count = static_cast<int64_t>(m.accessors[pos->second].count);
      }
      per_mesh[mi] += prim.mode == TINYGLTF_MODE_TRIANGLES || prim.mode < 0 ? count / 3 : count;
    }
    check_limit(path, "/meshes/" + std::to_string(mi), "mesh_triangles", per_mesh[mi],
                "mesh of " + std::to_string(per_mesh[mi]) + " triangles");
  }
  // Every node instance of a mesh is geometry the renderer builds.
  int64_t total = 0;
  bool instanced = false;
  for (const auto& n : m.nodes)
    if (n.mesh >= 0 && static_cast<size_t>(n.mesh) < per_mesh.size()) {
      total += per_mesh[n.mesh];
      instanced = true;
      if (total > lim.total_triangles) break;
    }
  if (!instanced)
    for (int64_t t : per_mesh) total += t;
  budget.triangles += total;
  check_limit(path, "/meshes", "total_triangles", budget.triangles,
              "the scene's models with " + std::to_string(budget.triangles) + " triangles");
}

}  // namespace

tinygltf::Model load_gltf_model(const std::string& path, GltfBudget* budget) {
  GltfBudget local;
  if (!budget) budget = &local;
  // Read once, opened and checked as opened (common/input_policy.h open_confined), then parsed from
  // memory: no second open of a name that could have changed.
  const OpenedFile file = open_confined(path, "", path);
  const auto file_size = static_cast<uint64_t>(file.size());
  if (file.size() > policy().limits.file_bytes || file_size > 0xFFFFFFFFull)  // tinygltf lengths are 32-bit
    throw InputError(path, "",
                     "glTF file of " + std::to_string(file_size) + " bytes exceeds the " + limit_hint("file_mb"));
  const std::string bytes = file.read_all(path, "");
  const auto* header = reinterpret_cast<const unsigned char*>(bytes.data());
  const size_t got = std::min<size_t>(bytes.size(), 20);
  const bool binary = got >= 4 && std::memcmp(header, "glTF", 4) == 0;
  std::string json_text;
  if (binary) {
    // GLB header: magic, version, total length (little-endian u32; spec 4.4.2).
    if (got < 12) throw InputError(path, "", "truncated GLB: shorter than its 12-byte header");
    if (le32(header + 4) != 2)
      throw InputError(path, "", "GLB version " + std::to_string(le32(header + 4)) + ", expected 2");
    if (le32(header + 8) > bytes.size())
      throw InputError(path, "",
                       "truncated GLB: header declares " + std::to_string(le32(header + 8)) + " bytes, file has " +
                           std::to_string(bytes.size()));
    // The JSON chunk (first chunk, spec 4.4.3.1), for the URI check.
    if (got == 20 && le32(header + 16) == 0x4E4F534Au && le32(header + 12) <= bytes.size() - 20)
      json_text = bytes.substr(20, le32(header + 12));
  } else if (policy().confined) {
    json_text = bytes;
  }
  const bool glb_name = path.size() >= 4 && (path.compare(path.size() - 4, 4, ".glb") == 0 ||
                                             path.compare(path.size() - 4, 4, ".GLB") == 0);
  if (glb_name && !binary) throw InputError(path, "", "not a GLB file: wrong magic (expected 'glTF')");
  check_uris(path, json_text);

  LoadContext ctx{path, "", budget, std::nullopt};
  const std::string::size_type slash = path.find_last_of("/\\");
  if (slash != std::string::npos) ctx.basedir = path.substr(0, slash);
  tinygltf::TinyGLTF loader;
  loader.SetFsCallbacks(tinygltf::FsCallbacks{&fs_exists, &fs_expand, &fs_read, &fs_write, &ctx});
  loader.SetImageLoader(&load_image, &ctx);
  tinygltf::Model model;
  std::string err, warning;
  const auto length = static_cast<unsigned int>(bytes.size());
  const bool ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warning, header, length, ctx.basedir)
                         : loader.LoadASCIIFromString(&model, &err, &warning, bytes.data(), length, ctx.basedir);
  if (ctx.error) throw *ctx.error;
  if (!ok || !err.empty())
    throw InputError(path, "", "cannot load glTF: " + trimmed(err.empty() ? "unknown error" : err));
  if (!warning.empty()) throw InputError(path, "", "glTF loader warning: " + trimmed(warning));
  check_triangles(model, path, *budget);
  return model;
}

}  // namespace gt::formats
