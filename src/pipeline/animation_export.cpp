// Animated glTF export of a scene (issue 5; paper section 3 minor frames as LINEAR rotation keys). The
// hand file is copied first and unchanged except joint-node rotations, which the animation drives; props
// and generated parts (camera, lights, emitters, cyclorama) are appended, all in one GLB buffer.
#include "pipeline/animation_export.h"

#include "common/input_error.h"
#include "common/math.h"
#include "formats/gltf_builder.h"
#include "formats/gltf_node.h"
#include "render/studio_rig.h"

#include <Imath/ImathMatrixAlgo.h>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>

namespace gt::pipeline {
namespace {

using formats::add_float_accessor;
using formats::add_punctual_light;
using formats::add_render_mesh;
using formats::attach_light;
using formats::gltf_quat;
using formats::use_extension;

// Rotation part of a matrix with uniform scale (scale removed), as a pure rotation matrix.
Imath::M44d rotation_only(Imath::M44d m) {
  Imath::V3d s, h;
  Imath::extractAndRemoveScalingAndShear(m, s, h, false);
  m[3][0] = m[3][1] = m[3][2] = 0;
  return m;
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

void add_area_light(tinygltf::Model& m, const render::AreaLightDesc& a, AreaLightExport how, std::vector<int>& roots,
                    nlohmann::json& listed) {
  listed.push_back(area_light_json(a));
  tinygltf::Node n;
  n.name = a.name.empty() ? "area-light" : a.name;
  if (how == AreaLightExport::Spot) {
    // A Lambertian emitter of radiance L and area A has intensity L A cos(theta): on-axis match,
    // widest cone glTF allows.
    const Imath::V3d pos(a.position), dir = Imath::V3d(a.look_at - a.position).normalized();
    place(n, pos, looking_along(dir, Imath::V3d(a.up)));
    attach_light(n, add_punctual_light(m, n.name, "spot", a.color, double(a.intensity) * a.size.x * a.size.y, 0.0, 0.0,
                                       kPi / 2));
    use_extension(m, "KHR_lights_punctual");
  } else {
    render::SceneGeometry g;
    render::append_area_light(g, a);
    n.mesh = add_render_mesh(m, g.meshes[0], g.materials[0]);
  }
  n.extras = formats::to_gltf_value({{"gesturetrace_area_light", area_light_json(a)}});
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

// The hand as the renderer draws it: with "hand_parts" skin only the skinned meshes (bones only: only the
// rigid ones), and the scene's "skin" override written into a copy of each skinned mesh and its materials
// (base colour, roughness, extras.subsurface as formats/gltf_material.cpp reads it), so another renderer of
// the file (tools/cycles_render.py) sees the same surfaces.
void export_hand_parts(tinygltf::Model& m, int first, int count, HandParts parts, const std::optional<SkinMaterial>& skin) {
  std::map<int, int> mesh_copy, material_copy;
  for (int i = first; i < first + count; ++i) {
    tinygltf::Node& n = m.nodes[i];
    if (n.mesh < 0) continue;
    const bool skinned = n.skin >= 0;
    if ((parts == HandParts::Skin && !skinned) || (parts == HandParts::Bones && skinned)) {
      n.mesh = -1;
      continue;
    }
    if (!skinned || !skin) continue;
    auto mc = mesh_copy.find(n.mesh);
    if (mc == mesh_copy.end()) {
      tinygltf::Mesh mesh = m.meshes[n.mesh];
      for (tinygltf::Primitive& prim : mesh.primitives) {
        auto it = material_copy.find(prim.material);
        if (it == material_copy.end()) {
          tinygltf::Material mat;
          if (prim.material >= 0) {
            mat = m.materials[prim.material];
          } else {
            mat.pbrMetallicRoughness.metallicFactor = 0.0;
          }
          mat.name = (mat.name.empty() ? std::string("skin") : mat.name) + " (scene skin)";
          if (skin->albedo)
            mat.pbrMetallicRoughness.baseColorFactor = {skin->albedo->x, skin->albedo->y, skin->albedo->z, 1.0};
          if (skin->roughness) mat.pbrMetallicRoughness.roughnessFactor = *skin->roughness;
          nlohmann::json extras = {{"subsurface",
                                    {{"radius_mm",
                                      {1e3 * double(skin->radius_m.x), 1e3 * double(skin->radius_m.y),
                                       1e3 * double(skin->radius_m.z)}},
                                     {"ior", skin->ior}}}};
          mat.extras = formats::to_gltf_value(extras);
          m.materials.push_back(mat);
          it = material_copy.emplace(prim.material, static_cast<int>(m.materials.size()) - 1).first;
        }
        prim.material = it->second;
      }
      mesh.name += " (scene skin)";
      m.meshes.push_back(mesh);
      mc = mesh_copy.emplace(n.mesh, static_cast<int>(m.meshes.size()) - 1).first;
    }
    n.mesh = mc->second;
  }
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

JointNodeRotations::JointNodeRotations(const tinygltf::Model& model, const formats::HandSkeletonGltf& hand,
                                       const std::string& path)
    : hand_(&hand) {
  const auto world = formats::gltf_node_world_transforms(model, path);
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
    parent_inverse_[j] = world[pn].inverse();
    translate_[j] = j != kWrist && a < 0;  // under no joint: the node's translation must follow the bone
    if (a < 0) {
      parent_static_[j] = pr;  // helper chain above the hand's root joint: static in world
    } else {
      parent_joint_[j] = joint_of[a];
      parent_static_[j] = pr * rotation_only(world[a]).transposed();
    }
  }
}

Imath::V3d JointNodeRotations::translation(int j, const BonePose& posed) const {
  Imath::V3d local;
  parent_inverse_[j].multVecMatrix(posed.position[j], local);
  return local;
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
  // Node frames: the skeleton's frames turned by node_from_joint (identity when the file's are used).
  const auto& c = hand_->node_from_joint;
  std::array<Imath::Quatd, kJointCount> out;
  for (int j = 0; j < kJointCount; ++j) {
    const int pj = parent_joint_[j];
    const Imath::M44d parent_world = pj >= 0 ? parent_static_[j] * (c[pj] * rw[pj]) : parent_static_[j];
    out[j] = Imath::extractQuat((c[j] * rw[j]) * parent_world.transposed()).normalized();
  }
  return out;
}

tinygltf::Model build_animation_gltf(const Scene& scene, const AnimationExportOptions& opt) {
  if (!(opt.fps > 0) || !std::isfinite(opt.fps)) throw InputError("", "--fps", "expected a positive frame rate");
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = "gesturetrace export";
  m.buffers.resize(1);
  std::vector<int> roots;

  // Hand: copied first, so joint node indices are the hand file's own.
  const formats::HandSkeletonGltf& hand = scene.hand;
  const JointNodeRotations rotations(scene.hand_model, hand, scene.hand_path);
  const formats::AppendedModel h = formats::append_model(m, scene.hand_model, scene.hand_path);
  roots.insert(roots.end(), h.roots.begin(), h.roots.end());
  for (int j = 0; j < kJointCount; ++j) formats::matrix_to_trs(m.nodes[h.node_offset + hand.node[j]]);
  export_hand_parts(m, h.node_offset, static_cast<int>(scene.hand_model.nodes.size()), scene.hand_parts,
                    scene.skin_material);

  // Props, each under a node holding its placement (the same 16 numbers: row-vector Imath = glTF column-major).
  for (size_t i = 0; i < scene.props.size(); ++i) {
    const formats::AppendedModel a = formats::append_model(m, scene.props[i].model, scene.props[i].path);
    tinygltf::Node holder;
    holder.name = "prop:" + std::filesystem::path(scene.props[i].path).stem().string();
    const Imath::M44d& t = scene.props[i].transform;
    if (t != Imath::M44d())
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) holder.matrix.push_back(t[r][c]);
    holder.children = a.roots;
    add_node(m, holder, roots);
  }

  const render::RenderParts& parts = scene.render;
  render::RenderSettings s = parts.settings;
  if (opt.width) s.width = *opt.width;
  if (opt.height) s.height = *opt.height;
  if (parts.camera.gltf_camera.empty()) {
    const auto& c = parts.camera;
    tinygltf::Camera cam;
    cam.type = "perspective";
    cam.name = "camera";
    cam.perspective.yfov = c.fov_deg * kPi / 180.0;
    cam.perspective.aspectRatio = static_cast<double>(s.width) / s.height;
    cam.perspective.znear = 0.01;
    cam.perspective.zfar = 100.0;
    cam.extras = formats::to_gltf_value({{"f_stop", c.f_stop}, {"focus_m", c.focus_m}});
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
    const char* type = l.type == render::PunctualLight::Type::Point  ? "point"
                       : l.type == render::PunctualLight::Type::Spot ? "spot"
                                                                     : "directional";
    place(n, Imath::V3d(l.position), looking_along(Imath::V3d(l.direction), {0, 1, 0}));
    attach_light(
        n, add_punctual_light(m, n.name, type, l.color, l.intensity, l.range, l.inner_cone_rad, l.outer_cone_rad));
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
  // Joints not nested under their parent joint (flat under an armature): LINEAR translation channels too.
  for (int j = 0; j < kJointCount; ++j) {
    if (!rotations.moves(j)) continue;
    std::vector<float> tk;
    tk.reserve(3 * frames);
    for (int f = 1; f <= frames; ++f) {
      const Imath::V3d t = rotations.translation(j, hand.skeleton.solve(scene.sequence.pose(f)));
      tk.insert(tk.end(), {float(t.x), float(t.y), float(t.z)});
    }
    tinygltf::AnimationSampler smp;
    smp.input = input;
    smp.output = add_float_accessor(m, tk, TINYGLTF_TYPE_VEC3, 3, 0, false);
    smp.interpolation = "LINEAR";
    anim.samplers.push_back(smp);
    tinygltf::AnimationChannel ch;
    ch.sampler = static_cast<int>(anim.samplers.size()) - 1;
    ch.target_node = h.node_offset + hand.node[j];
    ch.target_path = "translation";
    anim.channels.push_back(ch);
    auto& node = m.nodes[ch.target_node];
    node.translation.assign(tk.begin(), tk.begin() + 3);
  }
  nlohmann::json markers = nlohmann::json::array();
  for (const auto& mk : gesture_markers(scene.sequence, opt.fps))
    markers.push_back({{"frame", mk.frame}, {"time", mk.time}, {"gesture", mk.gesture}, {"event", mk.event}});
  anim.extras = formats::to_gltf_value({{"markers", markers}});
  m.animations.push_back(anim);

  tinygltf::Scene sc;
  sc.name = std::filesystem::path(scene.path).stem().string();
  sc.nodes = roots;
  sc.extras =
      formats::to_gltf_value({{"gesturetrace",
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

}  // namespace gt::pipeline
