// Minimal glTF 2.0 assembly for make_hand_model on top of Debian's compiled tinygltf: one buffer,
// one bufferView per accessor (4-byte aligned, formats::add_buffer_view), metallic-roughness materials, named nodes; written as
// GLB bytes (written with formats::write_text_atomically). No timestamps, so equal inputs give equal bytes.
#pragma once

#include "hand_model_bone_mesh.h"
#include "formats/gltf_builder.h"

#include <tiny_gltf.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace gt::handmodel {

// Round to 1e-9 so the JSON text stays short and stable.
inline double tidy(double v) {
  const double r = std::round(v * 1e9) / 1e9;
  return r == 0.0 ? 0.0 : r;  // no "-0"
}

class GltfAssembler {
 public:
  GltfAssembler() {
    model_.asset.version = "2.0";
    model_.asset.generator = "gesturetrace make_hand_model";
    model_.buffers.emplace_back();  // buffer 0: formats::add_buffer_view appends to it
  }
  tinygltf::Model& model() { return model_; }

  int add_material(const std::string& name, const float rgba[4], double metallic, double roughness) {
    tinygltf::Material m;
    m.name = name;
    m.pbrMetallicRoughness.baseColorFactor = {rgba[0], rgba[1], rgba[2], rgba[3]};
    m.pbrMetallicRoughness.metallicFactor = metallic;
    m.pbrMetallicRoughness.roughnessFactor = roughness;
    model_.materials.push_back(m);
    return static_cast<int>(model_.materials.size()) - 1;
  }

  int add_mesh(const std::string& name, const MeshData& d, int material) {
    tinygltf::Primitive p = positions_and_normals(d, material);
    const size_t n = d.positions.size();
    p.attributes["TANGENT"] = add_accessor(d.tangents.data(), n * 16, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4,
                                           n, TINYGLTF_TARGET_ARRAY_BUFFER);
    p.attributes["TEXCOORD_0"] = add_accessor(d.uvs.data(), n * 8, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, n,
                                              TINYGLTF_TARGET_ARRAY_BUFFER);
    if (n < 65535) {
      std::vector<uint16_t> idx(d.indices.begin(), d.indices.end());
      p.indices = add_accessor(idx.data(), idx.size() * 2, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_SCALAR,
                               idx.size(), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    } else {
      p.indices = add_accessor(d.indices.data(), d.indices.size() * 4, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                               TINYGLTF_TYPE_SCALAR, d.indices.size(), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    }
    return add_primitive_mesh(name, p);
  }

  // A skinned triangle mesh: POSITION, NORMAL, JOINTS_0 (unsigned byte VEC4), WEIGHTS_0 (float VEC4).
  int add_skinned_mesh(const std::string& name, const MeshData& d, const std::vector<std::array<uint8_t, 4>>& joints,
                       const std::vector<std::array<float, 4>>& weights, int material) {
    tinygltf::Primitive p = positions_and_normals(d, material);
    const size_t n = d.positions.size();
    p.attributes["JOINTS_0"] = add_accessor(joints.data(), n * 4, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                            TINYGLTF_TYPE_VEC4, n, TINYGLTF_TARGET_ARRAY_BUFFER);
    p.attributes["WEIGHTS_0"] = add_accessor(weights.data(), n * 16, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4,
                                             n, TINYGLTF_TARGET_ARRAY_BUFFER);
    p.indices = add_accessor(d.indices.data(), d.indices.size() * 4, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                             TINYGLTF_TYPE_SCALAR, d.indices.size(), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    return add_primitive_mesh(name, p);
  }

  // A skin over `joints` with inverse bind matrices (16 floats each, glTF column-major).
  int add_skin(const std::string& name, const std::vector<int>& joints, const std::vector<float>& inverse_bind) {
    tinygltf::Skin s;
    s.name = name;
    s.joints = joints;
    s.inverseBindMatrices = add_accessor(inverse_bind.data(), inverse_bind.size() * 4, TINYGLTF_COMPONENT_TYPE_FLOAT,
                                         TINYGLTF_TYPE_MAT4, joints.size(), 0);  // 0: no target
    model_.skins.push_back(s);
    return static_cast<int>(model_.skins.size()) - 1;
  }

  // Node with translation and rotation quaternion (x, y, z, w); identity parts are omitted.
  int add_node(const std::string& name, const Imath::V3d& t, const double q_xyzw[4], int mesh = -1) {
    tinygltf::Node n;
    n.name = name;
    n.mesh = mesh;
    if (t.length() > 0) n.translation = {tidy(t.x), tidy(t.y), tidy(t.z)};
    const bool identity = std::abs(q_xyzw[3]) >= 1.0 - 1e-15;
    if (!identity) n.rotation = {tidy(q_xyzw[0]), tidy(q_xyzw[1]), tidy(q_xyzw[2]), tidy(q_xyzw[3])};
    model_.nodes.push_back(n);
    return static_cast<int>(model_.nodes.size()) - 1;
  }
  void add_child(int parent, int child) { model_.nodes[parent].children.push_back(child); }

  // Finish (buffer, default scene) and return the GLB bytes.
  std::string glb(const std::vector<int>& roots) {
    tinygltf::Scene s;
    s.name = "Scene";
    s.nodes = roots;
    model_.scenes = {s};
    model_.defaultScene = 0;
    tinygltf::TinyGLTF io;
    std::ostringstream out;
    if (!io.WriteGltfSceneToStream(&model_, out, false, true))
      throw std::runtime_error("tinygltf failed to serialise GLB");
    return out.str();
  }

 private:
  int add_accessor(const void* data, size_t bytes, int component, int type, size_t count, int target,
                   const std::vector<double>& mn = {}, const std::vector<double>& mx = {}) {
    tinygltf::Accessor a;
    a.bufferView = formats::add_buffer_view(model_, data, bytes, target);
    a.byteOffset = 0;
    a.componentType = component;
    a.type = type;
    a.count = count;
    a.minValues = mn;
    a.maxValues = mx;
    model_.accessors.push_back(a);
    return static_cast<int>(model_.accessors.size()) - 1;
  }

  // A triangle primitive with POSITION (with bounds) and NORMAL; the callers add the other attributes.
  tinygltf::Primitive positions_and_normals(const MeshData& d, int material) {
    tinygltf::Primitive p;
    p.mode = TINYGLTF_MODE_TRIANGLES;
    p.material = material;
    const size_t n = d.positions.size();
    std::vector<double> mn(3, 1e300), mx(3, -1e300);
    for (const auto& v : d.positions)
      for (int k = 0; k < 3; ++k) {
        mn[k] = std::min(mn[k], double(v[k]));
        mx[k] = std::max(mx[k], double(v[k]));
      }
    p.attributes["POSITION"] = add_accessor(d.positions.data(), n * 12, TINYGLTF_COMPONENT_TYPE_FLOAT,
                                            TINYGLTF_TYPE_VEC3, n, TINYGLTF_TARGET_ARRAY_BUFFER, mn, mx);
    p.attributes["NORMAL"] = add_accessor(d.normals.data(), n * 12, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3,
                                          n, TINYGLTF_TARGET_ARRAY_BUFFER);
    return p;
  }

  int add_primitive_mesh(const std::string& name, const tinygltf::Primitive& p) {
    tinygltf::Mesh m;
    m.name = name;
    m.primitives.push_back(p);
    model_.meshes.push_back(m);
    return static_cast<int>(model_.meshes.size()) - 1;
  }

  tinygltf::Model model_;
};

}  // namespace gt::handmodel
