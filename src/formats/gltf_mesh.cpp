// glTF meshes (formats/gltf_mesh.h): attributes read through formats/gltf_accessor, counts checked
// against POSITION, strips and fans triangulated.
#include "formats/gltf_mesh.h"

#include "common/input_error.h"
#include "formats/gltf_accessor.h"
#include "render/material.h"

#include <Imath/ImathVec.h>

namespace gt::formats {

namespace {

using Imath::V2f;
using Imath::V3f;
using Imath::V4f;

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

// JOINTS_n (unsigned byte / short VEC4) and WEIGHTS_n (float or normalized unsigned VEC4), every set
// present, into m.skin, normalised per vertex. Joint indices are checked against the skin where a node
// uses the mesh (formats/gltf_scene.cpp).
void read_skin_attributes(const tinygltf::Model& model, const tinygltf::Primitive& p, const std::string& path,
                          const std::string& aw, render::Mesh& m) {
  const size_t n = m.positions.size();
  int sets = 0;
  while (p.attributes.count("JOINTS_" + std::to_string(sets)) || p.attributes.count("WEIGHTS_" + std::to_string(sets)))
    ++sets;
  if (sets == 0) return;
  m.skin.per_vertex = 4 * sets;
  m.skin.joint.assign(n * m.skin.per_vertex, 0);
  m.skin.weight.assign(n * m.skin.per_vertex, 0.0f);
  for (int s = 0; s < sets; ++s) {
    const std::string jn = "JOINTS_" + std::to_string(s), wn = "WEIGHTS_" + std::to_string(s);
    const auto ji = p.attributes.find(jn), wi = p.attributes.find(wn);
    if (ji == p.attributes.end()) throw InputError(path, aw + wn, wn + " without " + jn);
    if (wi == p.attributes.end()) throw InputError(path, aw + jn, jn + " without " + wn);
    const ElementView v = view_accessor(model, path, ji->second, aw + jn);
    const std::string where = gltf_pointer("accessors", ji->second);
    if (v.components != 4) throw InputError(path, where + "/type", "expected VEC4 for " + aw + jn);
    if (v.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        v.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT)
      throw InputError(path, where + "/componentType", "expected UNSIGNED_BYTE or UNSIGNED_SHORT for " + aw + jn);
    if (v.count != n)
      throw InputError(path, aw + jn, std::to_string(v.count) + " elements but POSITION has " + std::to_string(n));
    const int cs = v.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ? 1 : 2;
    const std::vector<float> W = read_float_attribute(model, path, wi->second, aw + wn, 4, true);
    if (W.size() / 4 != n)
      throw InputError(path, aw + wn, std::to_string(W.size() / 4) + " elements but POSITION has " + std::to_string(n));
    for (size_t i = 0; i < n; ++i)
      for (int c = 0; c < 4; ++c) {
        uint16_t j = 0;
        if (v.data) {
          const unsigned char* e = v.data + i * v.stride + c * cs;
          j = cs == 1 ? e[0] : static_cast<uint16_t>(e[0] | (e[1] << 8));
        }
        const size_t slot = i * m.skin.per_vertex + 4 * s + c;
        m.skin.joint[slot] = j;
        m.skin.weight[slot] = W[4 * i + c];
        if (W[4 * i + c] < 0.0f)
          throw InputError(path, gltf_pointer("accessors", wi->second),
                           "element " + std::to_string(i) + " has a negative weight (" + aw + wn + ")");
      }
  }
  if (const long long bad = render::normalise_skin_weights(m.skin); bad >= 0)
    throw InputError(path, aw + "WEIGHTS_0", "vertex " + std::to_string(bad) + " has weights that sum to zero");
  // A zero weight's joint index is irrelevant: point it at joint 0 so range checks see only used joints.
  for (size_t k = 0; k < m.skin.weight.size(); ++k)
    if (m.skin.weight[k] == 0.0f) m.skin.joint[k] = 0;
}

void convert_mesh(const tinygltf::Model& model_, const std::string& path_, int mi, render::SceneGeometry& geo_,
                  std::vector<int>& primitives) {
  const tinygltf::Mesh& mesh = model_.meshes[mi];
  for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
    const tinygltf::Primitive& p = mesh.primitives[pi];
    const std::string w = gltf_pointer("meshes", mi) + "/primitives/" + std::to_string(pi);
    const int mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
      gltf_warning(path_, w + "/mode",
                   "mode " + std::to_string(mode) + " (points or lines) is not renderable; primitive skipped");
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
    read_skin_attributes(model_, p, path_, aw, m);
    geo_.meshes.push_back(std::move(m));
    primitives.push_back(static_cast<int>(geo_.meshes.size()) - 1);
  }
}

}  // namespace

std::vector<std::vector<int>> read_gltf_meshes(const tinygltf::Model& model, const std::string& path,
                                               render::SceneGeometry& geometry) {
  std::vector<std::vector<int>> out(model.meshes.size());
  for (size_t i = 0; i < model.meshes.size(); ++i) convert_mesh(model, path, static_cast<int>(i), geometry, out[i]);
  return out;
}

}  // namespace gt::formats
