// Geometry and per-frame instance transforms (pipeline/frame_pose.h): motion model -> skeleton -> bone
// world transforms at each motion step; bones rotate rigidly about their parent joints.
#include "pipeline/frame_pose.h"

#include "formats/gltf_scene.h"
#include "pipeline/scene_frames.h"
#include "pipeline/skin_pose.h"
#include "common/input_error.h"
#include "render/renderer.h"

namespace gt::pipeline {

render::SceneGeometry scene_geometry(const Scene& scene) {
  render::SceneGeometry geo = scene.hand_geometry;
  // The loader gives offsets relative to the glTF joint node; the skeleton's joint frames are the same
  // frames with any scale baked into bone lengths, so carry that difference into the offset.
  const BonePose rest = scene.hand.skeleton.rest_pose();
  for (auto& inst : geo.instances) {
    if (inst.joint < 0) continue;
    inst.offset = inst.offset * scene.hand.rest_world[inst.joint] * rest.world[inst.joint].inverse();
  }
  if (scene.hand_parts == HandParts::Skin) geo.instances.clear();  // load_scene checked there is a skin
  if (scene.hand_parts == HandParts::Bones) geo.skinned.clear();
  // Skinned meshes of the hand: deforming instances, posed per frame by SkinnedHand (pipeline/skin_pose.h).
  if (!geo.skinned.empty()) {
    const std::vector<SkinBinding> bindings = bind_skins(scene.hand_model, scene.hand_path, scene.hand, geo);
    for (const render::SkinnedInstance& s : geo.skinned) {
      render::MeshInstance inst;
      inst.mesh = s.mesh;
      inst.node_name = s.node_name;
      inst.deforms = true;
      const render::Mesh& mesh = geo.meshes[s.mesh];
      inst.vertex_joint.resize(mesh.positions.size());
      for (size_t v = 0; v < mesh.positions.size(); ++v)
        inst.vertex_joint[v] = bindings[s.skin].follow[mesh.skin.dominant(v)];
      geo.instances.push_back(std::move(inst));
    }
  }
  for (const Prop& prop : scene.props) {
    render::SceneGeometry pg = formats::load_gltf_geometry(prop.model, prop.path, prop.transform);
    for (auto& inst : pg.instances) inst.joint = -1;  // a prop is static even if a node carries a joint name
    geo.append(pg);
  }
  return geo;
}

std::vector<std::vector<Imath::M44d>> instance_transforms(const Scene& scene, const render::SceneGeometry& geo,
                                                          const render::RenderSettings& settings, int frame) {
  const std::vector<double> offsets = render::Renderer::motion_step_frame_offsets(settings);
  std::vector<BonePose> poses;
  poses.reserve(offsets.size());
  for (double dt : offsets) poses.push_back(scene_bones(scene, frame, dt));
  std::vector<std::vector<Imath::M44d>> out(geo.instances.size());
  for (size_t i = 0; i < geo.instances.size(); ++i) {
    const auto& inst = geo.instances[i];
    if (inst.joint < 0) {
      out[i] = {inst.offset};
      continue;
    }
    out[i].reserve(poses.size());
    for (const auto& p : poses) out[i].push_back(inst.offset * p.world[inst.joint]);
  }
  return out;
}

std::string gesture_description(const Scene& scene, int frame) {
  const FrameGesture st = scene_gesture(scene, frame);
  const auto& g = scene.library.gestures();
  if (st.from == st.to) return g[st.to].name;
  return g[st.from].name + " -> " + g[st.to].name;
}

}  // namespace gt::pipeline
