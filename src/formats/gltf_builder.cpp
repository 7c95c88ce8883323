// glTF model building and GLB writing (formats/gltf_builder.h; glTF 2.0 spec section 4.4 for GLB).
#include "formats/gltf_builder.h"

#include "common/input_error.h"
#include "formats/atomic_file.h"

#include <Imath/ImathMatrixAlgo.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

namespace gt::formats {

using tinygltf::Value;

namespace {
void shift(int& index, int offset) {
  if (index >= 0) index += offset;
}
}  // namespace

tinygltf::Value to_gltf_value(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::boolean:
      return Value(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
      return Value(j.get<int>());
    case nlohmann::json::value_t::number_float:
      return Value(j.get<double>());
    case nlohmann::json::value_t::string:
      return Value(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      Value::Array a;
      for (const auto& e : j) a.push_back(to_gltf_value(e));
      return Value(std::move(a));
    }
    case nlohmann::json::value_t::object: {
      Value::Object o;
      for (auto it = j.begin(); it != j.end(); ++it) o[it.key()] = to_gltf_value(it.value());
      return Value(std::move(o));
    }
    default:
      return Value();
  }
}

std::vector<double> gltf_quat(const Imath::Quatd& q) { return {q.v.x, q.v.y, q.v.z, q.r}; }

int add_buffer_view(tinygltf::Model& m, const void* data, size_t bytes, int target) {
  auto& buf = m.buffers[0].data;
  while (buf.size() % 4) buf.push_back(0);
  tinygltf::BufferView v;
  v.buffer = 0;
  v.byteOffset = buf.size();
  v.byteLength = bytes;
  v.target = target;
  const auto* p = static_cast<const unsigned char*>(data);
  buf.insert(buf.end(), p, p + bytes);
  m.bufferViews.push_back(v);
  return static_cast<int>(m.bufferViews.size()) - 1;
}

int add_float_accessor(tinygltf::Model& m, const std::vector<float>& values, int type, int components, int target,
                       bool with_bounds) {
  tinygltf::Accessor a;
  a.bufferView = add_buffer_view(m, values.data(), values.size() * sizeof(float), target);
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = type;
  a.count = values.size() / components;
  if (with_bounds) {
    a.minValues.assign(components, 1e300);
    a.maxValues.assign(components, -1e300);
    for (size_t i = 0; i < values.size(); ++i) {
      const int c = static_cast<int>(i % components);
      a.minValues[c] = std::min(a.minValues[c], double(values[i]));
      a.maxValues[c] = std::max(a.maxValues[c], double(values[i]));
    }
  }
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size()) - 1;
}

AppendedModel append_model(tinygltf::Model& dst, const tinygltf::Model& src, const std::string& path) {
  AppendedModel out;
  const int o_view = static_cast<int>(dst.bufferViews.size()), o_acc = static_cast<int>(dst.accessors.size());
  const int o_img = static_cast<int>(dst.images.size()), o_smp = static_cast<int>(dst.samplers.size());
  const int o_tex = static_cast<int>(dst.textures.size()), o_mat = static_cast<int>(dst.materials.size());
  const int o_mesh = static_cast<int>(dst.meshes.size()), o_node = static_cast<int>(dst.nodes.size());
  const int o_cam = static_cast<int>(dst.cameras.size()), o_light = static_cast<int>(dst.lights.size());
  out.node_offset = o_node;
  std::vector<size_t> buffer_base;
  auto& bin = dst.buffers[0].data;
  for (const auto& b : src.buffers) {
    while (bin.size() % 16) bin.push_back(0);
    buffer_base.push_back(bin.size());
    bin.insert(bin.end(), b.data.begin(), b.data.end());
  }
  for (size_t i = 0; i < src.bufferViews.size(); ++i) {
    tinygltf::BufferView v = src.bufferViews[i];
    if (v.buffer < 0 || static_cast<size_t>(v.buffer) >= buffer_base.size())
      throw InputError(path, "/bufferViews/" + std::to_string(i) + "/buffer", "buffer index out of range");
    v.byteOffset += buffer_base[v.buffer];
    v.buffer = 0;
    dst.bufferViews.push_back(v);
  }
  for (tinygltf::Accessor a : src.accessors) {
    shift(a.bufferView, o_view);
    if (a.sparse.isSparse) {
      shift(a.sparse.indices.bufferView, o_view);
      shift(a.sparse.values.bufferView, o_view);
    }
    dst.accessors.push_back(a);
  }
  for (tinygltf::Image im : src.images) {
    shift(im.bufferView, o_view);
    dst.images.push_back(im);
  }
  dst.samplers.insert(dst.samplers.end(), src.samplers.begin(), src.samplers.end());
  for (tinygltf::Texture t : src.textures) {
    shift(t.source, o_img);
    shift(t.sampler, o_smp);
    dst.textures.push_back(t);
  }
  for (tinygltf::Material m : src.materials) {
    shift(m.pbrMetallicRoughness.baseColorTexture.index, o_tex);
    shift(m.pbrMetallicRoughness.metallicRoughnessTexture.index, o_tex);
    shift(m.normalTexture.index, o_tex);
    shift(m.occlusionTexture.index, o_tex);
    shift(m.emissiveTexture.index, o_tex);
    dst.materials.push_back(m);
  }
  for (tinygltf::Mesh me : src.meshes) {
    for (auto& p : me.primitives) {
      for (auto& [name, acc] : p.attributes) shift(acc, o_acc);
      shift(p.indices, o_acc);
      shift(p.material, o_mat);
      for (auto& target : p.targets)
        for (auto& [name, acc] : target) shift(acc, o_acc);
    }
    dst.meshes.push_back(me);
  }
  dst.cameras.insert(dst.cameras.end(), src.cameras.begin(), src.cameras.end());
  dst.lights.insert(dst.lights.end(), src.lights.begin(), src.lights.end());
  const int o_skin = static_cast<int>(dst.skins.size());
  for (tinygltf::Skin sk : src.skins) {  // skins kept: their joints and inverse bind matrices follow
    for (int& j : sk.joints) shift(j, o_node);
    shift(sk.skeleton, o_node);
    shift(sk.inverseBindMatrices, o_acc);
    dst.skins.push_back(sk);
  }
  for (tinygltf::Node n : src.nodes) {
    for (int& c : n.children) shift(c, o_node);
    shift(n.mesh, o_mesh);
    shift(n.camera, o_cam);
    shift(n.skin, o_skin);
    auto it = n.extensions.find("KHR_lights_punctual");
    if (it != n.extensions.end() && it->second.Has("light")) {
      Value::Object o;
      o["light"] = Value(it->second.Get("light").GetNumberAsInt() + o_light);
      it->second = Value(std::move(o));
    }
    dst.nodes.push_back(n);
  }
  for (const auto& e : src.extensionsUsed)
    if (e != "KHR_lights_punctual" &&
        std::find(dst.extensionsUsed.begin(), dst.extensionsUsed.end(), e) == dst.extensionsUsed.end())
      dst.extensionsUsed.push_back(e);
  const int scene = src.defaultScene >= 0 ? src.defaultScene : 0;
  if (static_cast<size_t>(scene) < src.scenes.size()) {
    for (int r : src.scenes[scene].nodes) out.roots.push_back(r + o_node);
  } else {  // no scene: every parentless node is a root
    std::vector<bool> child(src.nodes.size(), false);
    for (const auto& n : src.nodes)
      for (int c : n.children) child[c] = true;
    for (size_t i = 0; i < src.nodes.size(); ++i)
      if (!child[i]) out.roots.push_back(static_cast<int>(i) + o_node);
  }
  return out;
}

void matrix_to_trs(tinygltf::Node& n) {
  if (n.matrix.size() != 16) return;
  const auto& a = n.matrix;
  Imath::M44d m(a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8], a[9], a[10], a[11], a[12], a[13], a[14], a[15]);
  const Imath::V3d t(m[3][0], m[3][1], m[3][2]);
  Imath::V3d s, h;
  Imath::extractAndRemoveScalingAndShear(m, s, h, false);
  n.matrix.clear();
  n.translation = {t.x, t.y, t.z};
  n.rotation = gltf_quat(Imath::extractQuat(m).normalized());
  n.scale = {s.x, s.y, s.z};
}

void use_extension(tinygltf::Model& m, const std::string& extension) {
  if (std::find(m.extensionsUsed.begin(), m.extensionsUsed.end(), extension) == m.extensionsUsed.end())
    m.extensionsUsed.push_back(extension);
}

int add_render_mesh(tinygltf::Model& m, const render::Mesh& mesh, const render::Material& mat) {
  tinygltf::Material gm;
  gm.name = mat.name;
  gm.pbrMetallicRoughness.baseColorFactor = {mat.base_color_factor.x, mat.base_color_factor.y, mat.base_color_factor.z,
                                             mat.base_color_factor.w};
  gm.pbrMetallicRoughness.metallicFactor = mat.metallic_factor;
  gm.pbrMetallicRoughness.roughnessFactor = mat.roughness_factor;
  gm.doubleSided = mat.double_sided;
  if (mat.is_emissive()) {
    // emissiveFactor is limited to [0, 1]: carry the magnitude in KHR_materials_emissive_strength.
    const Imath::V3f e = mat.emissive_factor * mat.emissive_strength;
    const float peak = std::max({e.x, e.y, e.z});
    gm.emissiveFactor = {e.x / peak, e.y / peak, e.z / peak};
    if (std::abs(peak - 1.0f) > 0) {
      Value::Object o;
      o["emissiveStrength"] = Value(double(peak));
      gm.extensions["KHR_materials_emissive_strength"] = Value(std::move(o));
      use_extension(m, "KHR_materials_emissive_strength");
    }
  }
  m.materials.push_back(gm);
  std::vector<float> pos, nrm, uv;
  for (const auto& p : mesh.positions) pos.insert(pos.end(), {p.x, p.y, p.z});
  for (const auto& n : mesh.normals) nrm.insert(nrm.end(), {n.x, n.y, n.z});
  for (const auto& t : mesh.uvs) uv.insert(uv.end(), {t.x, t.y});
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.material = static_cast<int>(m.materials.size()) - 1;
  prim.attributes["POSITION"] = add_float_accessor(m, pos, TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER, true);
  if (!nrm.empty())
    prim.attributes["NORMAL"] = add_float_accessor(m, nrm, TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER, false);
  if (!uv.empty())
    prim.attributes["TEXCOORD_0"] =
        add_float_accessor(m, uv, TINYGLTF_TYPE_VEC2, 2, TINYGLTF_TARGET_ARRAY_BUFFER, false);
  tinygltf::Accessor ia;
  ia.bufferView =
      add_buffer_view(m, mesh.indices.data(), mesh.indices.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  ia.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  ia.type = TINYGLTF_TYPE_SCALAR;
  ia.count = mesh.indices.size();
  m.accessors.push_back(ia);
  prim.indices = static_cast<int>(m.accessors.size()) - 1;
  tinygltf::Mesh gmesh;
  gmesh.name = mesh.name;
  gmesh.primitives.push_back(prim);
  m.meshes.push_back(gmesh);
  return static_cast<int>(m.meshes.size()) - 1;
}

int add_punctual_light(tinygltf::Model& m, const std::string& name, const std::string& type, const Imath::V3f& color,
                       double intensity, double range, double inner, double outer) {
  tinygltf::Light l;
  l.name = name;
  l.type = type;
  l.color = {color.x, color.y, color.z};
  l.intensity = intensity;
  l.range = range;
  if (type == "spot") {
    l.spot.innerConeAngle = inner;
    l.spot.outerConeAngle = outer;
  }
  m.lights.push_back(l);
  return static_cast<int>(m.lights.size()) - 1;
}

void attach_light(tinygltf::Node& n, int light) {
  Value::Object o;
  o["light"] = Value(light);
  n.extensions["KHR_lights_punctual"] = Value(std::move(o));
}

void write_glb(const tinygltf::Model& model, const std::string& path) {
  write_file_atomically(path, [&](const std::filesystem::path& tmp) {
    tinygltf::TinyGLTF writer;
    std::ofstream os(tmp, std::ios::binary);
    if (!os) throw std::runtime_error("cannot open " + tmp.string());
    if (!writer.WriteGltfSceneToStream(&model, os, false, true))
      throw std::runtime_error("tinygltf could not serialise the model");
    os.flush();
    if (!os) throw std::runtime_error("write failed");
  });
}

}  // namespace gt::formats
