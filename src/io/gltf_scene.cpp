// glTF 2.0 loader for the renderer (Khronos glTF 2.0 spec sections 3.5-3.11; KHR_lights_punctual;
// KHR_materials_emissive_strength; KHR_materials_specular's specularFactor). Every accessor is bounds-checked against its buffer view and buffer
// before a byte is read, so truncated or hostile files end in an InputError naming the JSON pointer.
#include "io/gltf_scene.h"

#include "common/input_error.h"
#include "hand/joints.h"
#include "render/material.h"

#include <Imath/ImathQuat.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <utility>

namespace gt::io {

namespace {

using Imath::M44d;
using Imath::V2f;
using Imath::V3f;
using Imath::V4f;

constexpr size_t kMaxAccessorCount = size_t(1) << 27;  // 134M elements: anything above is corrupt here

std::string ptr(const char* section, size_t i) { return std::string("/") + section + "/" + std::to_string(i); }

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  for (char& c : s)
    if (c == '\n') c = ';';
  return s;
}

void warn(const std::string& path, const std::string& where, const std::string& what) {
  std::cerr << "warning: " << path << ": " << where << ": " << what << "\n";
}

bool finite(double v) { return std::isfinite(v); }

// A validated, strided view of one accessor's elements.
struct ElementView {
  const unsigned char* data = nullptr;  // null: no bufferView, all zeros (spec 3.6.2.3)
  size_t stride = 0;
  size_t count = 0;
  int components = 0;
  int component_type = 0;
  bool normalized = false;
};

ElementView view_accessor(const tinygltf::Model& model, const std::string& path, int index, const std::string& used_as) {
  if (index < 0 || index >= static_cast<int>(model.accessors.size()))
    throw InputError(path, used_as, "accessor index " + std::to_string(index) + " out of range (" +
                                        std::to_string(model.accessors.size()) + " accessors)");
  const tinygltf::Accessor& a = model.accessors[index];
  const std::string where = ptr("accessors", index);
  if (a.sparse.isSparse) throw InputError(path, where, "sparse accessors are not supported");
  const int comp_size = tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.componentType));
  const int ncomp = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
  if (comp_size <= 0) throw InputError(path, where + "/componentType", "unknown component type " + std::to_string(a.componentType));
  if (ncomp <= 0) throw InputError(path, where + "/type", "unknown accessor type");
  if (a.count == 0 || a.count > kMaxAccessorCount)
    throw InputError(path, where + "/count", "count " + std::to_string(a.count) + " is not in [1, 2^27]");
  ElementView v;
  v.count = a.count;
  v.components = ncomp;
  v.component_type = a.componentType;
  v.normalized = a.normalized;
  const size_t elem = static_cast<size_t>(comp_size) * ncomp;
  if (a.bufferView < 0) return v;  // zeros
  if (a.bufferView >= static_cast<int>(model.bufferViews.size()))
    throw InputError(path, where + "/bufferView", "buffer view " + std::to_string(a.bufferView) + " does not exist");
  const tinygltf::BufferView& bv = model.bufferViews[a.bufferView];
  const std::string bv_where = ptr("bufferViews", a.bufferView);
  if (bv.buffer < 0 || bv.buffer >= static_cast<int>(model.buffers.size()))
    throw InputError(path, bv_where + "/buffer", "buffer " + std::to_string(bv.buffer) + " does not exist");
  const tinygltf::Buffer& buf = model.buffers[bv.buffer];
  if (bv.byteOffset > buf.data.size() || bv.byteLength > buf.data.size() - bv.byteOffset)
    throw InputError(path, bv_where, "byteOffset " + std::to_string(bv.byteOffset) + " + byteLength " +
                                         std::to_string(bv.byteLength) + " exceeds buffer " + std::to_string(bv.buffer) +
                                         " of " + std::to_string(buf.data.size()) + " bytes (truncated or missing buffer?)");
  const size_t stride = bv.byteStride ? bv.byteStride : elem;
  if (stride < elem || stride > 252 || stride % comp_size != 0)
    throw InputError(path, bv_where + "/byteStride", "byteStride " + std::to_string(stride) +
                                                         " invalid for elements of " + std::to_string(elem) + " bytes");
  if (a.byteOffset % comp_size != 0)
    throw InputError(path, where + "/byteOffset", "not a multiple of the component size");
  // Last byte read: byteOffset + stride * (count - 1) + elem, all within the view.
  const size_t needed = a.byteOffset + stride * (a.count - 1) + elem;
  if (needed > bv.byteLength)
    throw InputError(path, where, std::to_string(a.count) + " elements at stride " + std::to_string(stride) +
                                      " need " + std::to_string(needed) + " bytes, buffer view " +
                                      std::to_string(a.bufferView) + " has " + std::to_string(bv.byteLength));
  v.data = buf.data.data() + bv.byteOffset + a.byteOffset;
  v.stride = stride;
  return v;
}

float component_as_float(const unsigned char* p, int type, bool normalized) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float f;
      std::memcpy(&f, p, 4);
      return f;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? p[0] / 255.0f : p[0];
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const float f = static_cast<int8_t>(p[0]);
      return normalized ? std::max(f / 127.0f, -1.0f) : f;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t u;
      std::memcpy(&u, p, 2);
      return normalized ? u / 65535.0f : u;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t s;
      std::memcpy(&s, p, 2);
      return normalized ? std::max(s / 32767.0f, -1.0f) : s;
    }
    default: return 0.0f;
  }
}

// Reads a float attribute with `ncomp` components; `allow_normalized` admits normalized u8/u16 (uv).
std::vector<float> read_float_attribute(const tinygltf::Model& model, const std::string& path, int index,
                                        const std::string& used_as, int ncomp, bool allow_normalized) {
  const ElementView v = view_accessor(model, path, index, used_as);
  const std::string where = ptr("accessors", index);
  if (v.components != ncomp)
    throw InputError(path, where + "/type", "expected " + std::to_string(ncomp) + " components for " + used_as);
  const bool ok_type = v.component_type == TINYGLTF_COMPONENT_TYPE_FLOAT ||
                       (allow_normalized && v.normalized &&
                        (v.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                         v.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT));
  if (!ok_type)
    throw InputError(path, where + "/componentType",
                     std::string("expected FLOAT") + (allow_normalized ? " or normalized UNSIGNED_BYTE/SHORT" : "") +
                         " for " + used_as);
  const int comp_size = tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(v.component_type));
  std::vector<float> out(v.count * ncomp, 0.0f);
  if (!v.data) return out;
  for (size_t i = 0; i < v.count; ++i)
    for (int c = 0; c < ncomp; ++c) {
      const float f = component_as_float(v.data + i * v.stride + c * comp_size, v.component_type, v.normalized);
      if (!std::isfinite(f))
        throw InputError(path, where, "element " + std::to_string(i) + " is not finite (" + used_as + ")");
      out[i * ncomp + c] = f;
    }
  return out;
}

std::vector<uint32_t> read_indices(const tinygltf::Model& model, const std::string& path, int index,
                                   const std::string& used_as, size_t vertex_count) {
  const ElementView v = view_accessor(model, path, index, used_as);
  const std::string where = ptr("accessors", index);
  if (v.components != 1) throw InputError(path, where + "/type", "indices must be SCALAR");
  if (v.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
      v.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
      v.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
    throw InputError(path, where + "/componentType", "indices must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
  std::vector<uint32_t> out(v.count, 0u);
  if (!v.data) return out;
  for (size_t i = 0; i < v.count; ++i) {
    const unsigned char* p = v.data + i * v.stride;
    uint32_t idx = 0;
    if (v.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) {
      idx = p[0];
    } else if (v.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
      uint16_t s;
      std::memcpy(&s, p, 2);
      idx = s;
    } else {
      std::memcpy(&idx, p, 4);
    }
    if (idx >= vertex_count)
      throw InputError(path, where, "index " + std::to_string(idx) + " at element " + std::to_string(i) +
                                        " >= vertex count " + std::to_string(vertex_count));
    out[i] = idx;
  }
  return out;
}

// Triangle list from TRIANGLES, TRIANGLE_STRIP or TRIANGLE_FAN (spec 3.7.2.1).
std::vector<uint32_t> triangulate(const std::vector<uint32_t>& idx, int mode, const std::string& path,
                                  const std::string& where) {
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    if (idx.size() % 3 != 0)
      throw InputError(path, where, std::to_string(idx.size()) + " indices is not a multiple of 3");
    return idx;
  }
  std::vector<uint32_t> out;
  if (idx.size() < 3) throw InputError(path, where, "a strip or fan needs at least 3 vertices");
  for (size_t i = 2; i < idx.size(); ++i) {
    if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
      if (i % 2 == 0)
        out.insert(out.end(), {idx[i - 2], idx[i - 1], idx[i]});
      else
        out.insert(out.end(), {idx[i - 1], idx[i - 2], idx[i]});
    } else {
      out.insert(out.end(), {idx[0], idx[i - 1], idx[i]});
    }
  }
  return out;
}

std::vector<V3f> area_weighted_normals(const render::Mesh& m) {
  std::vector<V3f> n(m.positions.size(), V3f(0.0f));
  for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const uint32_t a = m.indices[t], b = m.indices[t + 1], c = m.indices[t + 2];
    const V3f fn = (m.positions[b] - m.positions[a]).cross(m.positions[c] - m.positions[a]);  // 2 * area * normal
    n[a] += fn;
    n[b] += fn;
    n[c] += fn;
  }
  for (V3f& v : n) v = v.length2() > 0.0f ? v.normalized() : V3f(0, 0, 1);
  return n;
}

std::vector<V4f> generated_tangents(const render::Mesh& m) {
  std::vector<V3f> acc(m.positions.size(), V3f(0.0f));
  std::vector<float> handed(m.positions.size(), 0.0f);
  for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const uint32_t a = m.indices[t], b = m.indices[t + 1], c = m.indices[t + 2];
    const V3f fn = (m.positions[b] - m.positions[a]).cross(m.positions[c] - m.positions[a]);
    if (fn.length2() <= 0.0f) continue;
    const V4f tg = render::triangle_tangent(m.positions[a], m.positions[b], m.positions[c], m.uvs[a], m.uvs[b],
                                            m.uvs[c], fn.normalized());
    const float w = fn.length();  // area weighting
    for (uint32_t v : {a, b, c}) {
      acc[v] += V3f(tg.x, tg.y, tg.z) * w;
      handed[v] += tg.w * w;
    }
  }
  std::vector<V4f> out(m.positions.size());
  for (size_t i = 0; i < out.size(); ++i) {
    const V3f& n = m.normals[i];
    V3f t = acc[i] - n * n.dot(acc[i]);
    if (t.length2() <= 1e-20f) {
      out[i] = V4f(0, 0, 0, 0);  // evaluate_material then builds a frame from the normal
      continue;
    }
    t.normalize();
    out[i] = V4f(t.x, t.y, t.z, handed[i] < 0.0f ? -1.0f : 1.0f);
  }
  return out;
}

class SceneBuilder {
 public:
  SceneBuilder(const tinygltf::Model& model, const std::string& path, const M44d& extra_root)
      : model_(model), path_(path), extra_root_(extra_root) {}

  render::SceneGeometry build() {
    for (size_t i = 0; i < model_.materials.size(); ++i) geo_.materials.push_back(material(static_cast<int>(i)));
    mesh_primitives_.resize(model_.meshes.size());
    for (size_t i = 0; i < model_.meshes.size(); ++i) convert_mesh(static_cast<int>(i));
    traverse();
    return std::move(geo_);
  }

 private:
  const tinygltf::Model& model_;
  const std::string& path_;
  M44d extra_root_;
  render::SceneGeometry geo_;
  std::vector<std::vector<int>> mesh_primitives_;  // glTF mesh -> render meshes
  std::map<std::pair<int, bool>, int> texture_of_image_;  // (image, srgb) -> render texture

  int texture(int tex_index, bool srgb, const std::string& where, int tex_coord) {
    if (tex_index < 0) return -1;
    if (tex_index >= static_cast<int>(model_.textures.size()))
      throw InputError(path_, where + "/index", "texture " + std::to_string(tex_index) + " does not exist");
    if (tex_coord != 0) warn(path_, where + "/texCoord", "only TEXCOORD_0 is supported; using it");
    const tinygltf::Texture& t = model_.textures[tex_index];
    if (t.sampler >= 0 && t.sampler < static_cast<int>(model_.samplers.size())) {
      const tinygltf::Sampler& smp = model_.samplers[t.sampler];
      if (smp.wrapS != TINYGLTF_TEXTURE_WRAP_REPEAT || smp.wrapT != TINYGLTF_TEXTURE_WRAP_REPEAT)
        warn(path_, ptr("samplers", t.sampler), "only REPEAT wrapping is supported; using it");
    }
    const int src = t.source;
    if (src < 0 || src >= static_cast<int>(model_.images.size()))
      throw InputError(path_, ptr("textures", tex_index) + "/source",
                       "no usable image source (image " + std::to_string(src) + ")");
    const auto key = std::make_pair(src, srgb);
    if (auto it = texture_of_image_.find(key); it != texture_of_image_.end()) return it->second;
    const tinygltf::Image& img = model_.images[src];
    const std::string iw = ptr("images", src);
    if (img.image.empty() || img.width <= 0 || img.height <= 0)
      throw InputError(path_, iw, "image '" + img.uri + "' has no decoded pixels (missing file or undecodable data)");
    if (img.component < 1 || img.component > 4 || (img.bits != 8 && img.bits != 16))
      throw InputError(path_, iw, "unsupported pixel layout: " + std::to_string(img.component) + " channels, " +
                                      std::to_string(img.bits) + " bits");
    try {
      geo_.textures.push_back(render::texture_from_pixels(img.width, img.height, img.component, img.bits,
                                                          img.image.data(), img.image.size(), srgb));
    } catch (const std::invalid_argument& e) {
      throw InputError(path_, iw, e.what());
    }
    const int id = static_cast<int>(geo_.textures.size()) - 1;
    texture_of_image_[key] = id;
    return id;
  }

  render::Material material(int i) {
    const tinygltf::Material& m = model_.materials[i];
    const std::string w = ptr("materials", i);
    render::Material out;
    out.name = m.name;
    const auto& pbr = m.pbrMetallicRoughness;
    if (pbr.baseColorFactor.size() != 4) throw InputError(path_, w + "/pbrMetallicRoughness/baseColorFactor", "expected 4 numbers");
    for (int c = 0; c < 4; ++c) {
      const double v = pbr.baseColorFactor[c];
      if (!finite(v) || v < 0.0 || v > 1.0)
        throw InputError(path_, w + "/pbrMetallicRoughness/baseColorFactor/" + std::to_string(c), "expected a number in [0, 1]");
      out.base_color_factor[c] = static_cast<float>(v);
    }
    const auto unit = [&](double v, const std::string& field) {
      if (!finite(v) || v < 0.0 || v > 1.0) throw InputError(path_, w + field, "expected a number in [0, 1]");
      return static_cast<float>(v);
    };
    out.metallic_factor = unit(pbr.metallicFactor, "/pbrMetallicRoughness/metallicFactor");
    out.roughness_factor = unit(pbr.roughnessFactor, "/pbrMetallicRoughness/roughnessFactor");
    out.base_color_texture = texture(pbr.baseColorTexture.index, true, w + "/pbrMetallicRoughness/baseColorTexture",
                                     pbr.baseColorTexture.texCoord);
    out.metallic_roughness_texture =
        texture(pbr.metallicRoughnessTexture.index, false, w + "/pbrMetallicRoughness/metallicRoughnessTexture",
                pbr.metallicRoughnessTexture.texCoord);
    out.normal_texture = texture(m.normalTexture.index, false, w + "/normalTexture", m.normalTexture.texCoord);
    if (!finite(m.normalTexture.scale)) throw InputError(path_, w + "/normalTexture/scale", "not finite");
    out.normal_scale = static_cast<float>(m.normalTexture.scale);
    if (m.emissiveFactor.size() != 3) throw InputError(path_, w + "/emissiveFactor", "expected 3 numbers");
    for (int c = 0; c < 3; ++c) {
      const double v = m.emissiveFactor[c];
      if (!finite(v) || v < 0.0) throw InputError(path_, w + "/emissiveFactor/" + std::to_string(c), "expected a number >= 0");
      out.emissive_factor[c] = static_cast<float>(v);
    }
    out.emissive_texture = texture(m.emissiveTexture.index, true, w + "/emissiveTexture", m.emissiveTexture.texCoord);
    if (auto it = m.extensions.find("KHR_materials_emissive_strength"); it != m.extensions.end()) {
      const std::string ew = w + "/extensions/KHR_materials_emissive_strength/emissiveStrength";
      if (it->second.Has("emissiveStrength")) {
        const tinygltf::Value& s = it->second.Get("emissiveStrength");
        if (!s.IsNumber() || !finite(s.GetNumberAsDouble()) || s.GetNumberAsDouble() < 0.0)
          throw InputError(path_, ew, "expected a number >= 0");
        out.emissive_strength = static_cast<float>(s.GetNumberAsDouble());
      }
    }
    if (auto it = m.extensions.find("KHR_materials_specular"); it != m.extensions.end()) {
      const std::string sw = w + "/extensions/KHR_materials_specular/specularFactor";
      if (it->second.Has("specularFactor")) {
        const tinygltf::Value& s = it->second.Get("specularFactor");
        if (!s.IsNumber() || !finite(s.GetNumberAsDouble()) || s.GetNumberAsDouble() < 0.0 ||
            s.GetNumberAsDouble() > 1.0)
          throw InputError(path_, sw, "expected a number in 0 .. 1");
        out.specular_factor = static_cast<float>(s.GetNumberAsDouble());
      }
    }
    out.double_sided = m.doubleSided;
    return out;
  }

  void convert_mesh(int mi) {
    const tinygltf::Mesh& mesh = model_.meshes[mi];
    for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
      const tinygltf::Primitive& p = mesh.primitives[pi];
      const std::string w = ptr("meshes", mi) + "/primitives/" + std::to_string(pi);
      const int mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
      if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
        warn(path_, w + "/mode", "mode " + std::to_string(mode) + " (points or lines) is not renderable; primitive skipped");
        continue;
      }
      render::Mesh m;
      m.name = mesh.primitives.size() > 1 ? mesh.name + "#" + std::to_string(pi) : mesh.name;
      const auto attr = [&](const char* name) {
        const auto it = p.attributes.find(name);
        return it == p.attributes.end() ? -1 : it->second;
      };
      const int pos = attr("POSITION");
      if (pos < 0) throw InputError(path_, w + "/attributes", "POSITION is missing");
      const std::string aw = w + "/attributes/";
      const std::vector<float> P = read_float_attribute(model_, path_, pos, aw + "POSITION", 3, false);
      const size_t n = P.size() / 3;
      m.positions.resize(n);
      for (size_t i = 0; i < n; ++i) m.positions[i] = V3f(P[3 * i], P[3 * i + 1], P[3 * i + 2]);
      const auto check_count = [&](size_t count, const char* name) {
        if (count != n)
          throw InputError(path_, aw + name, std::to_string(count) + " elements but POSITION has " + std::to_string(n));
      };
      std::vector<uint32_t> idx;
      if (p.indices >= 0) {
        idx = read_indices(model_, path_, p.indices, w + "/indices", n);
      } else {
        idx.resize(n);
        for (size_t i = 0; i < n; ++i) idx[i] = static_cast<uint32_t>(i);
      }
      m.indices = triangulate(idx, mode, path_, p.indices >= 0 ? w + "/indices" : w);
      if (p.material >= static_cast<int>(model_.materials.size()))
        throw InputError(path_, w + "/material", "material " + std::to_string(p.material) + " does not exist");
      m.material = p.material;

      const std::vector<V3f> computed = area_weighted_normals(m);
      if (const int ni = attr("NORMAL"); ni >= 0) {
        const std::vector<float> N = read_float_attribute(model_, path_, ni, aw + "NORMAL", 3, false);
        check_count(N.size() / 3, "NORMAL");
        m.normals.resize(n);
        for (size_t i = 0; i < n; ++i) {
          const V3f v(N[3 * i], N[3 * i + 1], N[3 * i + 2]);
          // Zero-length normals occur in exported files for degenerate vertices: use the computed one.
          m.normals[i] = v.length2() > 1e-12f ? v.normalized() : computed[i];
        }
      } else {
        m.normals = computed;
      }
      if (const int ti = attr("TEXCOORD_0"); ti >= 0) {
        const std::vector<float> T = read_float_attribute(model_, path_, ti, aw + "TEXCOORD_0", 2, true);
        check_count(T.size() / 2, "TEXCOORD_0");
        m.uvs.resize(n);
        for (size_t i = 0; i < n; ++i) m.uvs[i] = V2f(T[2 * i], T[2 * i + 1]);
      }
      if (const int gi = attr("TANGENT"); gi >= 0) {
        const std::vector<float> G = read_float_attribute(model_, path_, gi, aw + "TANGENT", 4, false);
        check_count(G.size() / 4, "TANGENT");
        m.tangents.resize(n);
        for (size_t i = 0; i < n; ++i) {
          V3f t(G[4 * i], G[4 * i + 1], G[4 * i + 2]);
          t = t.length2() > 1e-12f ? t.normalized() : V3f(0.0f);
          m.tangents[i] = V4f(t.x, t.y, t.z, G[4 * i + 3] < 0.0f ? -1.0f : 1.0f);
        }
      } else if (!m.uvs.empty() && m.material >= 0 && geo_.materials[m.material].normal_texture >= 0) {
        m.tangents = generated_tangents(m);
      }
      geo_.meshes.push_back(std::move(m));
      mesh_primitives_[mi].push_back(static_cast<int>(geo_.meshes.size()) - 1);
    }
  }

  struct Visit {
    int node;
    M44d world;     // without extra_root
    int joint;      // WebXR joint index of the nearest joint-named ancestor-or-self, -1 none
    M44d to_joint;  // node-local -> that joint's frame
  };

  void traverse() {
    std::vector<int> roots;
    std::string roots_where = "/nodes";
    if (!model_.scenes.empty()) {
      int s = model_.defaultScene;
      if (s < 0) s = 0;
      if (s >= static_cast<int>(model_.scenes.size()))
        throw InputError(path_, "/scene", "scene " + std::to_string(s) + " does not exist");
      roots = model_.scenes[s].nodes;
      roots_where = ptr("scenes", s) + "/nodes";
    } else {
      // No scenes: every node that is nobody's child is a root.
      std::vector<bool> child(model_.nodes.size(), false);
      for (const auto& nd : model_.nodes)
        for (int c : nd.children)
          if (c >= 0 && c < static_cast<int>(child.size())) child[c] = true;
      for (size_t i = 0; i < child.size(); ++i)
        if (!child[i]) roots.push_back(static_cast<int>(i));
    }
    std::vector<bool> seen(model_.nodes.size(), false);
    std::vector<Visit> stack;
    for (size_t r = roots.size(); r-- > 0;) {
      const int node = roots[r];
      if (node < 0 || node >= static_cast<int>(model_.nodes.size()))
        throw InputError(path_, roots_where + "/" + std::to_string(r), "node " + std::to_string(node) + " does not exist");
      stack.push_back({node, M44d(), -1, M44d()});
    }
    while (!stack.empty()) {
      Visit v = stack.back();
      stack.pop_back();
      if (seen[v.node])
        throw InputError(path_, ptr("nodes", v.node), "node is reached twice (a cycle or a shared child)");
      seen[v.node] = true;
      const tinygltf::Node& nd = model_.nodes[v.node];
      const M44d local = gltf_node_local_transform(model_, v.node, path_);
      const M44d world = local * v.world;
      int joint = v.joint;
      M44d to_joint = local * v.to_joint;
      if (const auto j = joint_index(nd.name)) {
        joint = *j;
        to_joint = M44d();
      }
      if (nd.mesh >= 0) {
        if (nd.mesh >= static_cast<int>(model_.meshes.size()))
          throw InputError(path_, ptr("nodes", v.node) + "/mesh", "mesh " + std::to_string(nd.mesh) + " does not exist");
        for (int rm : mesh_primitives_[nd.mesh]) {
          render::MeshInstance inst;
          inst.mesh = rm;
          inst.joint = joint;
          inst.offset = joint >= 0 ? to_joint : world * extra_root_;
          inst.node_name = nd.name;
          geo_.instances.push_back(inst);
        }
      }
      if (nd.camera >= 0) add_camera(v.node, nd.camera, world * extra_root_);
      if (auto it = nd.extensions.find("KHR_lights_punctual"); it != nd.extensions.end())
        add_light(v.node, it->second, world * extra_root_);
      for (size_t c = nd.children.size(); c-- > 0;) {
        const int child = nd.children[c];
        if (child < 0 || child >= static_cast<int>(model_.nodes.size()))
          throw InputError(path_, ptr("nodes", v.node) + "/children/" + std::to_string(c),
                           "node " + std::to_string(child) + " does not exist");
        stack.push_back({child, world, joint, to_joint});
      }
    }
  }

  void add_camera(int node, int ci, const M44d& world) {
    const std::string w = ptr("cameras", ci);
    if (ci >= static_cast<int>(model_.cameras.size()))
      throw InputError(path_, ptr("nodes", node) + "/camera", "camera " + std::to_string(ci) + " does not exist");
    const tinygltf::Camera& c = model_.cameras[ci];
    if (c.type != "perspective") {
      warn(path_, w, "camera type '" + c.type + "' is not supported; ignored");
      return;
    }
    const auto& p = c.perspective;
    if (!finite(p.yfov) || p.yfov <= 0.0 || p.yfov >= M_PI) throw InputError(path_, w + "/perspective/yfov", "expected (0, pi) radians");
    if (!finite(p.aspectRatio) || p.aspectRatio < 0.0) throw InputError(path_, w + "/perspective/aspectRatio", "expected > 0");
    if (!finite(p.znear) || p.znear <= 0.0) throw InputError(path_, w + "/perspective/znear", "expected > 0");
    render::GltfCamera cam;
    cam.yfov_rad = static_cast<float>(p.yfov);
    cam.aspect = static_cast<float>(p.aspectRatio);
    cam.znear = static_cast<float>(p.znear);
    cam.world = world;
    cam.name = c.name;
    geo_.cameras.push_back(cam);
  }

  void add_light(int node, const tinygltf::Value& ext, const M44d& world) {
    const std::string nw = ptr("nodes", node) + "/extensions/KHR_lights_punctual/light";
    if (!ext.Has("light") || !ext.Get("light").IsInt()) throw InputError(path_, nw, "expected a light index");
    const int li = ext.Get("light").GetNumberAsInt();
    if (li < 0 || li >= static_cast<int>(model_.lights.size()))
      throw InputError(path_, nw, "light " + std::to_string(li) + " does not exist");
    const tinygltf::Light& l = model_.lights[li];
    const std::string w = "/extensions/KHR_lights_punctual/lights/" + std::to_string(li);
    render::PunctualLight out;
    out.name = l.name;
    if (l.type == "point") {
      out.type = render::PunctualLight::Type::Point;
    } else if (l.type == "spot") {
      out.type = render::PunctualLight::Type::Spot;
    } else if (l.type == "directional") {
      out.type = render::PunctualLight::Type::Directional;
    } else {
      throw InputError(path_, w + "/type", "expected point, spot or directional, got '" + l.type + "'");
    }
    if (!l.color.empty()) {
      if (l.color.size() != 3) throw InputError(path_, w + "/color", "expected 3 numbers");
      for (int c = 0; c < 3; ++c) {
        if (!finite(l.color[c]) || l.color[c] < 0.0) throw InputError(path_, w + "/color/" + std::to_string(c), "expected >= 0");
        out.color[c] = static_cast<float>(l.color[c]);
      }
    }
    if (!finite(l.intensity) || l.intensity < 0.0) throw InputError(path_, w + "/intensity", "expected >= 0");
    out.intensity = static_cast<float>(l.intensity);
    if (!finite(l.range) || l.range < 0.0) throw InputError(path_, w + "/range", "expected >= 0");
    out.range = static_cast<float>(l.range);
    if (out.type == render::PunctualLight::Type::Spot) {
      const double inner = l.spot.innerConeAngle, outer = l.spot.outerConeAngle;
      if (!finite(inner) || !finite(outer) || inner < 0.0 || inner >= outer || outer > M_PI / 2 + 1e-9)
        throw InputError(path_, w + "/spot", "expected 0 <= innerConeAngle < outerConeAngle <= pi/2");
      out.inner_cone_rad = static_cast<float>(inner);
      out.outer_cone_rad = static_cast<float>(outer);
    }
    Imath::V3d pos, dir;
    world.multVecMatrix(Imath::V3d(0, 0, 0), pos);
    world.multDirMatrix(Imath::V3d(0, 0, -1), dir);
    if (dir.length() <= 0.0) throw InputError(path_, ptr("nodes", node), "light node transform collapses its direction");
    dir.normalize();
    out.position = V3f(float(pos.x), float(pos.y), float(pos.z));
    out.direction = V3f(float(dir.x), float(dir.y), float(dir.z));
    geo_.lights.push_back(out);
  }
};

}  // namespace

Imath::M44d gltf_node_local_transform(const tinygltf::Model& model, int index, const std::string& path) {
  const tinygltf::Node& nd = model.nodes.at(static_cast<size_t>(index));
  const std::string w = ptr("nodes", index);
  M44d m;
  if (!nd.matrix.empty()) {
    if (nd.matrix.size() != 16) throw InputError(path, w + "/matrix", "expected 16 numbers");
    for (int i = 0; i < 16; ++i) {
      if (!finite(nd.matrix[i])) throw InputError(path, w + "/matrix/" + std::to_string(i), "not a finite number");
      // glTF stores column-major for column vectors: element [c*4 + r]; the row-vector matrix is its
      // transpose, i.e. the same 16 numbers read row by row.
      m[i / 4][i % 4] = nd.matrix[i];
    }
  } else {
    Imath::V3d t(0.0), s(1.0);
    Imath::Quatd q;  // identity
    if (!nd.translation.empty()) {
      if (nd.translation.size() != 3) throw InputError(path, w + "/translation", "expected 3 numbers");
      for (int i = 0; i < 3; ++i) {
        if (!finite(nd.translation[i])) throw InputError(path, w + "/translation/" + std::to_string(i), "not finite");
        t[i] = nd.translation[i];
      }
    }
    if (!nd.scale.empty()) {
      if (nd.scale.size() != 3) throw InputError(path, w + "/scale", "expected 3 numbers");
      for (int i = 0; i < 3; ++i) {
        if (!finite(nd.scale[i])) throw InputError(path, w + "/scale/" + std::to_string(i), "not finite");
        s[i] = nd.scale[i];
      }
    }
    if (!nd.rotation.empty()) {
      if (nd.rotation.size() != 4) throw InputError(path, w + "/rotation", "expected 4 numbers (x, y, z, w)");
      for (int i = 0; i < 4; ++i)
        if (!finite(nd.rotation[i])) throw InputError(path, w + "/rotation/" + std::to_string(i), "not finite");
      q = Imath::Quatd(nd.rotation[3], nd.rotation[0], nd.rotation[1], nd.rotation[2]);
      const double len = q.length();
      if (!(len > 1e-9)) throw InputError(path, w + "/rotation", "zero-length quaternion");
      q /= len;
    }
    M44d S, T;
    S.setScale(s);
    T.setTranslation(t);
    m = S * q.toMatrix44() * T;  // row vectors: scale, then rotate, then translate
  }
  const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                     m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                     m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  if (!(std::fabs(det) > 1e-18))
    throw InputError(path, w + (nd.matrix.empty() ? "/scale" : "/matrix"), "transform is not invertible (determinant " +
                                                                              std::to_string(det) + ")");
  return m;
}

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

render::SceneGeometry load_gltf_geometry(const tinygltf::Model& model, const std::string& path, const M44d& extra_root) {
  return SceneBuilder(model, path, extra_root).build();
}

}  // namespace gt::io
