// glTF 2.0 scenes for the renderer (Khronos glTF 2.0 spec sections 3.5 nodes, 3.10 cameras;
// KHR_lights_punctual): the default scene's node tree walked once, mesh instances attached to the nearest
// WebXR-named ancestor node, perspective cameras and punctual lights placed in world space. Materials,
// meshes and accessors are read by formats/gltf_material, gltf_mesh and gltf_accessor.
#include "formats/gltf_scene.h"

#include "common/input_error.h"
#include "common/math.h"
#include "formats/gltf_accessor.h"
#include "formats/gltf_material.h"
#include "formats/gltf_mesh.h"
#include "formats/gltf_node.h"
#include "hand/joints.h"

#include <cmath>

namespace gt::formats {

namespace {

using Imath::M44d;
using Imath::V3f;

bool finite(double v) { return std::isfinite(v); }

class SceneBuilder {
 public:
  SceneBuilder(const tinygltf::Model& model, const std::string& path, const M44d& extra_root,
               const std::vector<int>* node_joint)
      : model_(model), path_(path), extra_root_(extra_root), node_joint_(node_joint) {}

  render::SceneGeometry build() {
    read_gltf_materials(model_, path_, geo_);
    mesh_primitives_ = read_gltf_meshes(model_, path_, geo_);
    read_skins();
    traverse();
    return std::move(geo_);
  }

 private:
  const tinygltf::Model& model_;
  const std::string& path_;
  M44d extra_root_;
  const std::vector<int>* node_joint_;
  render::SceneGeometry geo_;
  std::vector<std::vector<int>> mesh_primitives_;  // glTF mesh -> render meshes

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
      roots_where = gltf_pointer("scenes", s) + "/nodes";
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
        throw InputError(path_, roots_where + "/" + std::to_string(r),
                         "node " + std::to_string(node) + " does not exist");
      stack.push_back({node, M44d(), -1, M44d()});
    }
    while (!stack.empty()) {
      Visit v = stack.back();
      stack.pop_back();
      if (seen[v.node])
        throw InputError(path_, gltf_pointer("nodes", v.node), "node is reached twice (a cycle or a shared child)");
      seen[v.node] = true;
      const tinygltf::Node& nd = model_.nodes[v.node];
      const M44d local = gltf_node_local_transform(model_, v.node, path_);
      const M44d world = local * v.world;
      int joint = v.joint;
      M44d to_joint = local * v.to_joint;
      if (const int j = joint_of(v.node); j >= 0) {
        joint = j;
        to_joint = M44d();
      }
      if (nd.mesh >= 0) {
        if (nd.mesh >= static_cast<int>(model_.meshes.size()))
          throw InputError(path_, gltf_pointer("nodes", v.node) + "/mesh",
                           "mesh " + std::to_string(nd.mesh) + " does not exist");
      }
      if (nd.mesh >= 0 && nd.skin >= 0 && node_joint_) {
        add_skinned(v.node, nd);
      } else if (nd.mesh >= 0) {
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
          throw InputError(path_, gltf_pointer("nodes", v.node) + "/children/" + std::to_string(c),
                           "node " + std::to_string(child) + " does not exist");
        stack.push_back({child, world, joint, to_joint});
      }
    }
  }

  void read_skins() {
    for (size_t si = 0; si < model_.skins.size(); ++si) {
      const tinygltf::Skin& sk = model_.skins[si];
      const std::string w = gltf_pointer("skins", si);
      render::Skin out;
      out.name = sk.name;
      if (sk.joints.empty()) throw InputError(path_, w + "/joints", "a skin needs at least one joint");
      for (size_t k = 0; k < sk.joints.size(); ++k) {
        const int node = sk.joints[k];
        if (node < 0 || node >= static_cast<int>(model_.nodes.size()))
          throw InputError(path_, w + "/joints/" + std::to_string(k),
                           "node " + std::to_string(node) + " does not exist");
        out.joint_nodes.push_back(node);
      }
      out.inverse_bind.assign(sk.joints.size(), M44d());
      if (sk.inverseBindMatrices >= 0) {  // absent: identity matrices (spec)
        const std::vector<float> m =
            read_float_attribute(model_, path_, sk.inverseBindMatrices, w + "/inverseBindMatrices", 16, false);
        if (m.size() / 16 != sk.joints.size())
          throw InputError(
              path_, w + "/inverseBindMatrices",
              std::to_string(m.size() / 16) + " matrices for " + std::to_string(sk.joints.size()) + " joints");
        for (size_t k = 0; k < sk.joints.size(); ++k) {
          // Column-major for column vectors, element [c*4 + r]: the row-vector matrix reads it in order.
          for (int i = 0; i < 16; ++i) out.inverse_bind[k][i / 4][i % 4] = m[16 * k + i];
          if (std::abs(out.inverse_bind[k].determinant()) < 1e-30)
            throw InputError(path_, w + "/inverseBindMatrices", "matrix " + std::to_string(k) + " is singular");
        }
      }
      geo_.skins.push_back(std::move(out));
    }
  }

  void add_skinned(int node, const tinygltf::Node& nd) {
    const std::string w = gltf_pointer("nodes", node) + "/skin";
    if (nd.skin >= static_cast<int>(geo_.skins.size()))
      throw InputError(path_, w, "skin " + std::to_string(nd.skin) + " does not exist");
    const size_t joints = geo_.skins[nd.skin].joint_nodes.size();
    for (int rm : mesh_primitives_[nd.mesh]) {
      const render::Mesh& m = geo_.meshes[rm];
      if (m.skin.per_vertex == 0)
        throw InputError(path_, gltf_pointer("meshes", nd.mesh),
                         "mesh of skinned node " + std::to_string(node) + " has no JOINTS_0/WEIGHTS_0");
      for (size_t k = 0; k < m.skin.joint.size(); ++k)
        if (m.skin.joint[k] >= joints)
          throw InputError(path_,
                           gltf_pointer("meshes", nd.mesh) + "/primitives (JOINTS_" +
                               std::to_string((k % m.skin.per_vertex) / 4) + ")",
                           "vertex " + std::to_string(k / m.skin.per_vertex) + " names joint " +
                               std::to_string(m.skin.joint[k]) + " but skin " + std::to_string(nd.skin) + " has " +
                               std::to_string(joints));
      geo_.skinned.push_back({rm, nd.skin, nd.name});
    }
  }

  int joint_of(int node) const {
    if (node_joint_) return node < static_cast<int>(node_joint_->size()) ? (*node_joint_)[node] : -1;
    const auto j = joint_index(model_.nodes[node].name);
    return j ? *j : -1;
  }

  void add_camera(int node, int ci, const M44d& world) {
    const std::string w = gltf_pointer("cameras", ci);
    if (ci >= static_cast<int>(model_.cameras.size()))
      throw InputError(path_, gltf_pointer("nodes", node) + "/camera",
                       "camera " + std::to_string(ci) + " does not exist");
    const tinygltf::Camera& c = model_.cameras[ci];
    if (c.type != "perspective") {
      gltf_warning(path_, w, "camera type '" + c.type + "' is not supported; ignored");
      return;
    }
    const auto& p = c.perspective;
    if (!finite(p.yfov) || p.yfov <= 0.0 || p.yfov >= kPi)
      throw InputError(path_, w + "/perspective/yfov", "expected (0, pi) radians");
    if (!finite(p.aspectRatio) || p.aspectRatio < 0.0)
      throw InputError(path_, w + "/perspective/aspectRatio", "expected > 0");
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
    const std::string nw = gltf_pointer("nodes", node) + "/extensions/KHR_lights_punctual/light";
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
        if (!finite(l.color[c]) || l.color[c] < 0.0)
          throw InputError(path_, w + "/color/" + std::to_string(c), "expected >= 0");
        out.color[c] = static_cast<float>(l.color[c]);
      }
    }
    if (!finite(l.intensity) || l.intensity < 0.0) throw InputError(path_, w + "/intensity", "expected >= 0");
    out.intensity = static_cast<float>(l.intensity);
    if (!finite(l.range) || l.range < 0.0) throw InputError(path_, w + "/range", "expected >= 0");
    out.range = static_cast<float>(l.range);
    if (out.type == render::PunctualLight::Type::Spot) {
      const double inner = l.spot.innerConeAngle, outer = l.spot.outerConeAngle;
      if (!finite(inner) || !finite(outer) || inner < 0.0 || inner >= outer || outer > kPi / 2 + 1e-9)
        throw InputError(path_, w + "/spot", "expected 0 <= innerConeAngle < outerConeAngle <= pi/2");
      out.inner_cone_rad = static_cast<float>(inner);
      out.outer_cone_rad = static_cast<float>(outer);
    }
    Imath::V3d pos, dir;
    world.multVecMatrix(Imath::V3d(0, 0, 0), pos);
    world.multDirMatrix(Imath::V3d(0, 0, -1), dir);
    if (dir.length() <= 0.0)
      throw InputError(path_, gltf_pointer("nodes", node), "light node transform collapses its direction");
    dir.normalize();
    out.position = V3f(float(pos.x), float(pos.y), float(pos.z));
    out.direction = V3f(float(dir.x), float(dir.y), float(dir.z));
    geo_.lights.push_back(out);
  }
};

}  // namespace

render::SceneGeometry load_gltf_geometry(const tinygltf::Model& model, const std::string& path, const M44d& extra_root,
                                         const std::vector<int>* node_joint) {
  return SceneBuilder(model, path, extra_root, node_joint).build();
}

}  // namespace gt::formats
