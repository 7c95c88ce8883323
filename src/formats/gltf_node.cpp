// glTF node transforms (formats/gltf_node.h).
#include "formats/gltf_node.h"

#include "common/input_error.h"
#include "formats/gltf_accessor.h"

#include <Imath/ImathQuat.h>
#include <tiny_gltf.h>

#include <cmath>
#include <functional>

namespace gt::formats {

namespace {
bool finite(double v) { return std::isfinite(v); }
}  // namespace

Imath::M44d gltf_node_local_transform(const tinygltf::Model& model, int index, const std::string& path) {
  const tinygltf::Node& nd = model.nodes.at(static_cast<size_t>(index));
  const std::string w = gltf_pointer("nodes", index);
  Imath::M44d m;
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
    Imath::M44d S, T;
    S.setScale(s);
    T.setTranslation(t);
    m = S * q.toMatrix44() * T;  // row vectors: scale, then rotate, then translate
  }
  const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                     m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                     m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  if (!(std::fabs(det) > 1e-18))
    throw InputError(path, w + (nd.matrix.empty() ? "/scale" : "/matrix"),
                     "transform is not invertible (determinant " + std::to_string(det) + ")");
  return m;
}

std::vector<Imath::M44d> gltf_node_world_transforms(const tinygltf::Model& model, const std::string& path) {
  const size_t n = model.nodes.size();
  std::vector<Imath::M44d> world(n);
  std::vector<int> parent(n, -1);
  for (size_t i = 0; i < n; ++i)
    for (int c : model.nodes[i].children) {
      if (c < 0 || static_cast<size_t>(c) >= n)
        throw InputError(path, "/nodes/" + std::to_string(i) + "/children", "child index out of range");
      if (parent[c] >= 0)
        throw InputError(path, "/nodes/" + std::to_string(c), "node has more than one parent (not a tree)");
      parent[c] = static_cast<int>(i);
    }
  std::vector<int> state(n, 0);  // 0 todo, 1 in progress, 2 done
  std::function<void(int)> visit = [&](int i) {
    if (state[i] == 2) return;
    if (state[i] == 1) throw InputError(path, "/nodes/" + std::to_string(i), "node hierarchy has a cycle");
    state[i] = 1;
    const Imath::M44d local = gltf_node_local_transform(model, i, path);
    if (parent[i] >= 0) {
      visit(parent[i]);
      world[i] = local * world[parent[i]];
    } else {
      world[i] = local;
    }
    state[i] = 2;
  };
  for (size_t i = 0; i < n; ++i) visit(static_cast<int>(i));
  return world;
}

}  // namespace gt::formats
