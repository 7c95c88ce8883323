// Animated glTF export of a scene (issue 5; paper section 3 minor frames as LINEAR rotation keys). The
// hand file is copied first and unchanged except joint-node rotations, which the animation drives; props
// and generated parts (camera, lights, emitters, cyclorama) are appended, all in one GLB buffer.
#include "io/gltf_animation_export.h"

#include "common/input_error.h"
#include "io/atomic_file.h"
#include "io/gltf_scene.h"
#include "render/studio_rig.h"

#include <Imath/ImathMatrixAlgo.h>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <stdexcept>

namespace gt::io {
namespace {

using tinygltf::Value;

Value to_value(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::boolean: return Value(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned: return Value(j.get<int>());
    case nlohmann::json::value_t::number_float: return Value(j.get<double>());
    case nlohmann::json::value_t::string: return Value(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      Value::Array a;
      for (const auto& e : j) a.push_back(to_value(e));
      return Value(std::move(a));
    }
    case nlohmann::json::value_t::object: {
      Value::Object o;
      for (auto it = j.begin(); it != j.end(); ++it) o[it.key()] = to_value(it.value());
      return Value(std::move(o));
    }
    default: return Value();
  }
}

// Rotation part of a matrix with uniform scale (scale removed), as a pure rotation matrix.
Imath::M44d rotation_only(Imath::M44d m) {
  Imath::V3d s, h;
  Imath::extractAndRemoveScalingAndShear(m, s, h, false);
  m[3][0] = m[3][1] = m[3][2] = 0;
  return m;
}

std::vector<double> gltf_quat(const Imath::Quatd& q) { return {q.v.x, q.v.y, q.v.z, q.r}; }

// Appends a 4-byte aligned bufferView (buffer 0) and returns its index.
int add_view(tinygltf::Model& m, const void* data, size_t bytes, int target) {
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
  a.bufferView = add_view(m, values.data(), values.size() * sizeof(float), target);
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

struct Appended {
  int node_offset = 0;
  std::vector<int> roots;  // the source's default-scene roots, in the destination's numbering
};

void shift(int& index, int offset) {
  if (index >= 0) index += offset;
}

// Copies everything a scene needs from src into dst (buffers merged into dst buffer 0); animations and
// skins are not copied (props are static; the hand is driven by the exported animation).
Appended append_model(tinygltf::Model& dst, const tinygltf::Model& src, const std::string& path) {
  Appended out;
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
  for (tinygltf::Node n : src.nodes) {
    for (int& c : n.children) shift(c, o_node);
    shift(n.mesh, o_mesh);
    shift(n.camera, o_cam);
    n.skin = -1;
    auto it = n.extensions.find("KHR_lights_punctual");
    if (it != n.extensions.end() && it->second.Has("light")) {
      Value::Object o;
      o["light"] = Value(it->second.Get("light").GetNumberAsInt() + o_light);
      it->second = Value(std::move(o));
    }
    dst.nodes.push_back(n);
  }
  for (const auto& e : src.extensionsUsed)
    if (e != "KHR_lights_punctual" && std::find(dst.extensionsUsed.begin(), dst.extensionsUsed.end(), e) == dst.extensionsUsed.end())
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

// Node transform as translation / rotation / scale (animated nodes must not use `matrix`).
void to_trs(tinygltf::Node& n) {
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

// Row-vector rotation whose local -Z points along `dir` (glTF cameras and lights look down -Z).
Imath::M44d looking_along(const Imath::V3d& dir, const Imath::V3d& up_hint) {
  const Imath::V3d back = (-dir).normalized();
  Imath::V3d right = up_hint.cross(back);
  if (right.length() < 1e-9) right = Imath::V3d(1, 0, 0).cross(back);
  if (right.length() < 1e-9) right = Imath::V3d(0, 0, 1).cross(back);
  right.normalize();
  const Imath::V3d up = back.cross(right);
  return Imath::M44d(right.x, right.y, right.z, 0, up.x, up.y, up.z, 0, back.x, back.y, back.z, 0, 0, 0, 0, 1);
}

int add_node(tinygltf::Model& m, tinygltf::Node n, std::vector<int>& roots) {
  m.nodes.push_back(std::move(n));
  roots.push_back(static_cast<int>(m.nodes.size()) - 1);
  return roots.back();
}

void place(tinygltf::Node& n, const Imath::V3d& position, const Imath::M44d& rotation) {
  n.translation = {position.x, position.y, position.z};
  n.rotation = gltf_quat(Imath::extractQuat(rotation).normalized());
}

void use_extension(tinygltf::Model& m, const std::string& e) {
  if (std::find(m.extensionsUsed.begin(), m.extensionsUsed.end(), e) == m.extensionsUsed.end())
    m.extensionsUsed.push_back(e);
}

// A renderer mesh (world-space positions: area-light quads, cyclorama) as a glTF mesh + material.
int add_render_mesh(tinygltf::Model& m, const render::Mesh& mesh, const render::Material& mat) {
  tinygltf::Material gm;
  gm.name = mat.name;
  gm.pbrMetallicRoughness.baseColorFactor = {mat.base_color_factor.x, mat.base_color_factor.y,
                                             mat.base_color_factor.z, mat.base_color_factor.w};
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
    prim.attributes["TEXCOORD_0"] = add_float_accessor(m, uv, TINYGLTF_TYPE_VEC2, 2, TINYGLTF_TARGET_ARRAY_BUFFER, false);
  tinygltf::Accessor ia;
  ia.bufferView = add_view(m, mesh.indices.data(), mesh.indices.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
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

int add_light(tinygltf::Model& m, const std::string& name, const std::string& type, const Imath::V3f& color,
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

nlohmann::json area_light_json(const render::AreaLightDesc& a) {
  return {{"name", a.name},
          {"position", {a.position.x, a.position.y, a.position.z}},
          {"look_at", {a.look_at.x, a.look_at.y, a.look_at.z}},
          {"up", {a.up.x, a.up.y, a.up.z}},
          {"size", {a.size.x, a.size.y}},
          {"color", {a.color.x, a.color.y, a.color.z}},
          {"radiance", a.intensity},
          {"visible_to_camera", a.visible_to_camera},
          {"two_sided", a.two_sided}};
}

void add_area_light(tinygltf::Model& m, const render::AreaLightDesc& a, AreaLightExport how,
                    std::vector<int>& roots, nlohmann::json& listed) {
  listed.push_back(area_light_json(a));
  tinygltf::Node n;
  n.name = a.name.empty() ? "area-light" : a.name;
  if (how == AreaLightExport::Spot) {
    // A Lambertian emitter of radiance L and area A has intensity L A cos(theta): on-axis match,
    // widest cone glTF allows.
    const Imath::V3d pos(a.position), dir = Imath::V3d(a.look_at - a.position).normalized();
    place(n, pos, looking_along(dir, Imath::V3d(a.up)));
    attach_light(n, add_light(m, n.name, "spot", a.color, double(a.intensity) * a.size.x * a.size.y, 0.0, 0.0,
                              std::numbers::pi / 2));
    use_extension(m, "KHR_lights_punctual");
  } else {
    render::SceneGeometry g;
    render::append_area_light(g, a);
    n.mesh = add_render_mesh(m, g.meshes[0], g.materials[0]);
  }
  n.extras = to_value({{"gesturetrace_area_light", area_light_json(a)}});
  add_node(m, n, roots);
}

nlohmann::json environment_json(const render::EnvironmentDesc& e, bool given) {
  nlohmann::json j = {{"strength", e.strength}, {"rotation_deg", e.rotation_deg}, {"given", given}};
  if (e.type == render::EnvironmentDesc::Type::Constant) {
    j["type"] = "constant";
    j["color"] = {e.color.x, e.color.y, e.color.z};
  } else {
    j["type"] = "map";
    j["map"] = e.map_path;
  }
  return j;
}

}  // namespace

std::vector<GestureMarker> gesture_markers(const motion::Sequence& sequence, double fps) {
  std::vector<GestureMarker> out;
  const auto& steps = sequence.steps();
  const auto& g = sequence.library().gestures();
  int frame = 1;  // the same layout as Sequence's constructor
  for (size_t i = 0; i < steps.size(); ++i) {
    if (i > 0) frame += steps[i].minor_frames;
    const std::string& name = g[steps[i].gesture].name;
    out.push_back({frame, frame / fps, name, "arrive"});
    frame += steps[i].hold_frames;
    if (i + 1 < steps.size()) out.push_back({frame, frame / fps, name, "depart"});
  }
  return out;
}

JointNodeRotations::JointNodeRotations(const tinygltf::Model& model, const HandSkeletonGltf& hand,
                                       const std::string& path)
    : hand_(&hand) {
  const auto world = gltf_node_world_transforms(model, path);
  std::vector<int> parent(model.nodes.size(), -1), joint_of(model.nodes.size(), -1);
  for (size_t i = 0; i < model.nodes.size(); ++i)
    for (int c : model.nodes[i].children) parent[c] = static_cast<int>(i);
  for (int j = 0; j < kJointCount; ++j) joint_of[hand.node[j]] = j;
  for (int j = 0; j < kJointCount; ++j) {
    const int pn = parent[hand.node[j]];
    parent_joint_[j] = -1;
    parent_is_joint_[j] = pn >= 0 && joint_of[pn] >= 0;
    if (pn < 0) {  // a root joint node: its parent frame is the world
      parent_static_[j] = Imath::M44d();
      continue;
    }
    int a = pn;
    while (a >= 0 && joint_of[a] < 0) a = parent[a];
    const Imath::M44d pr = rotation_only(world[pn]);
    if (a < 0) {
      parent_static_[j] = pr;  // helper chain above the hand's root joint: static in world
    } else {
      parent_joint_[j] = joint_of[a];
      parent_static_[j] = pr * rotation_only(world[a]).transposed();
    }
  }
}

std::array<Imath::Quatd, kJointCount> JointNodeRotations::at(const HandPose& pose) const {
  // Rotation-only world frame of each joint: the same composition Skeleton::solve performs.
  const Skeleton& sk = hand_->skeleton;
  std::array<Imath::M44d, kJointCount> rw;
  for (int j = 0; j < kJointCount; ++j) {
    const Imath::M44d local = sk.local_rotation(j, pose).toMatrix44();
    const int p = joint_parent(j);
    rw[j] = p < 0 ? local : local * rw[p];
  }
  std::array<Imath::Quatd, kJointCount> out;
  for (int j = 0; j < kJointCount; ++j) {
    const Imath::M44d parent_world = parent_joint_[j] >= 0 ? parent_static_[j] * rw[parent_joint_[j]] : parent_static_[j];
    out[j] = Imath::extractQuat(rw[j] * parent_world.transposed()).normalized();
  }
  return out;
}

tinygltf::Model build_animation_gltf(const Scene& scene, const render::RenderParts& parts,
                                     const AnimationExportOptions& opt) {
  if (!(opt.fps > 0) || !std::isfinite(opt.fps)) throw InputError("", "--fps", "expected a positive frame rate");
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = "gesturetrace export";
  m.buffers.resize(1);
  std::vector<int> roots;

  // Hand: copied first, so joint node indices are the hand file's own.
  const tinygltf::Model hand_model = load_gltf_model(scene.hand_path);
  const HandSkeletonGltf hand = skeleton_from_gltf(hand_model, scene.hand_path);
  const JointNodeRotations rotations(hand_model, hand, scene.hand_path);
  const Appended h = append_model(m, hand_model, scene.hand_path);
  roots.insert(roots.end(), h.roots.begin(), h.roots.end());
  for (int j = 0; j < kJointCount; ++j) to_trs(m.nodes[h.node_offset + hand.node[j]]);

  // Props, each under a node holding its placement (the same 16 numbers: row-vector Imath = glTF column-major).
  for (size_t i = 0; i < scene.props.size(); ++i) {
    const tinygltf::Model pm = load_gltf_model(scene.props[i].path);
    const Appended a = append_model(m, pm, scene.props[i].path);
    tinygltf::Node holder;
    holder.name = "prop:" + std::filesystem::path(scene.props[i].path).stem().string();
    const Imath::M44d& t = scene.props[i].transform;
    if (t != Imath::M44d())
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) holder.matrix.push_back(t[r][c]);
    holder.children = a.roots;
    add_node(m, holder, roots);
  }

  const render::RenderSettings& s = parts.settings;
  if (parts.camera.gltf_camera.empty()) {
    const auto& c = parts.camera;
    tinygltf::Camera cam;
    cam.type = "perspective";
    cam.name = "camera";
    cam.perspective.yfov = c.fov_deg * std::numbers::pi / 180.0;
    cam.perspective.aspectRatio = static_cast<double>(s.width) / s.height;
    cam.perspective.znear = 0.01;
    cam.perspective.zfar = 100.0;
    cam.extras = to_value({{"f_stop", c.f_stop}, {"focus_m", c.focus_m}});
    m.cameras.push_back(cam);
    tinygltf::Node n;
    n.name = "camera";
    n.camera = static_cast<int>(m.cameras.size()) - 1;
    place(n, c.position, looking_along(c.look_at - c.position, c.up));
    add_node(m, n, roots);
  }

  // Lights: punctual ones as KHR_lights_punctual (candela / lux, as the renderer reads them);
  // rectangular area lights and the studio rig as described by AreaLightExport.
  for (const auto& l : parts.lights.punctual) {
    tinygltf::Node n;
    n.name = l.name.empty() ? "light" : l.name;
    const char* type = l.type == render::PunctualLight::Type::Point ? "point"
                       : l.type == render::PunctualLight::Type::Spot ? "spot" : "directional";
    place(n, Imath::V3d(l.position), looking_along(Imath::V3d(l.direction), {0, 1, 0}));
    attach_light(n, add_light(m, n.name, type, l.color, l.intensity, l.range, l.inner_cone_rad, l.outer_cone_rad));
    add_node(m, n, roots);
  }
  if (!m.lights.empty()) use_extension(m, "KHR_lights_punctual");
  nlohmann::json area_list = nlohmann::json::array();
  std::vector<render::AreaLightDesc> areas = parts.lights.areas;
  render::EnvironmentDesc env = parts.environment;
  bool env_given = parts.environment_given;
  if (!env_given && !parts.lights.use_studio_rig) env = render::EnvironmentDesc{};  // black, as the renderer does
  if (parts.lights.use_studio_rig) {
    const render::StudioRig rig = render::default_studio_rig();
    areas.insert(areas.end(), rig.areas.begin(), rig.areas.end());
    if (!env_given) env = rig.environment;
    env_given = true;
    if (rig.cyclorama && parts.lights.studio_backdrop) {  // the renderer's own condition
      render::SceneGeometry g;
      render::append_cyclorama(g);
      tinygltf::Node n;
      n.name = g.meshes[0].name;
      n.mesh = add_render_mesh(m, g.meshes[0], g.materials[0]);
      add_node(m, n, roots);
    }
  }
  for (const auto& a : areas) add_area_light(m, a, opt.area_lights, roots, area_list);

  // The animation: shared key times, one LINEAR rotation sampler per joint node.
  const int frames = scene.sequence.frame_count();
  std::vector<float> times(frames);
  for (int f = 1; f <= frames; ++f) times[f - 1] = static_cast<float>(f / opt.fps);
  std::array<std::vector<float>, kJointCount> keys;
  std::array<Imath::Quatd, kJointCount> previous;
  for (int f = 1; f <= frames; ++f) {
    auto q = rotations.at(scene.sequence.pose(f));
    for (int j = 0; j < kJointCount; ++j) {
      if (f > 1 && (q[j] ^ previous[j]) < 0) q[j] = -q[j];  // shortest arc between keys
      previous[j] = q[j];
      keys[j].insert(keys[j].end(), {float(q[j].v.x), float(q[j].v.y), float(q[j].v.z), float(q[j].r)});
    }
  }
  tinygltf::Animation anim;
  anim.name = "gesture-sequence";
  const int input = add_float_accessor(m, times, TINYGLTF_TYPE_SCALAR, 1, 0, true);
  for (int j = 0; j < kJointCount; ++j) {
    tinygltf::AnimationSampler smp;
    smp.input = input;
    smp.output = add_float_accessor(m, keys[j], TINYGLTF_TYPE_VEC4, 4, 0, false);
    smp.interpolation = "LINEAR";
    anim.samplers.push_back(smp);
    tinygltf::AnimationChannel ch;
    ch.sampler = j;
    ch.target_node = h.node_offset + hand.node[j];
    ch.target_path = "rotation";
    anim.channels.push_back(ch);
    // The node's static rotation is the first key, so viewers without animation show frame 1.
    auto& node = m.nodes[ch.target_node];
    node.rotation.assign(keys[j].begin(), keys[j].begin() + 4);
    for (double& v : node.rotation) v = static_cast<double>(static_cast<float>(v));
  }
  nlohmann::json markers = nlohmann::json::array();
  for (const auto& mk : gesture_markers(scene.sequence, opt.fps))
    markers.push_back({{"frame", mk.frame}, {"time", mk.time}, {"gesture", mk.gesture}, {"event", mk.event}});
  anim.extras = to_value({{"markers", markers}});
  m.animations.push_back(anim);

  tinygltf::Scene sc;
  sc.name = std::filesystem::path(scene.path).stem().string();
  sc.nodes = roots;
  sc.extras = to_value({{"gesturetrace",
                         {{"fps", opt.fps},
                          {"frame_start", 1},
                          {"frame_end", frames},
                          {"time_start", 1 / opt.fps},
                          {"time_end", frames / opt.fps},
                          {"resolution", {s.width, s.height}},
                          {"spp", s.spp},
                          {"max_depth", s.max_depth},
                          {"environment", environment_json(env, env_given)},
                          {"area_lights", area_list},
                          {"area_lights_as", opt.area_lights == AreaLightExport::Spot ? "spot" : "emissive-quad"},
                          {"joint_nodes", [&] {
                             nlohmann::json jn = nlohmann::json::object();
                             for (int j = 0; j < kJointCount; ++j)
                               jn[std::string(kJointNames[j])] = h.node_offset + hand.node[j];
                             return jn;
                           }()}}}});
  m.scenes.push_back(sc);
  m.defaultScene = 0;
  if (m.buffers[0].data.empty()) m.buffers.clear();
  return m;
}

void write_glb(const tinygltf::Model& model, const std::string& path) {
  write_file_atomically(path, [&](const std::filesystem::path& tmp) {
    tinygltf::TinyGLTF writer;
    std::ofstream os(tmp, std::ios::binary);
    if (!os) throw std::runtime_error("cannot open " + tmp.string());
    if (!writer.WriteGltfSceneToStream(&model, os, false, true)) throw std::runtime_error("tinygltf could not serialise the model");
    os.flush();
    if (!os) throw std::runtime_error("write failed");
  });
}

}  // namespace gt::io
