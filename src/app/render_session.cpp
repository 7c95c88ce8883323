// Wiring the pipeline of DESIGN.md for one frame: motion model -> skeleton -> instance transforms
// over the shutter -> renderer; decoder fed from joint positions only (paper section 5).
#include "app/render_session.h"

#include "decode/decoding_library.h"
#include "decode/stream_decoder.h"
#include "io/gltf_scene.h"

#include <Imath/ImathMatrixAlgo.h>
#include <tiny_gltf.h>

#include <cmath>
#include <numbers>

namespace gt::app {

std::vector<FrameLabel> decode_sequence(const io::Scene& scene, int last_frame) {
  std::vector<FrameLabel> out(last_frame + 1);
  if (scene.decoding_path.empty()) return out;
  decode::StreamDecoder decoder(decode::load_decoding_library(scene.decoding_path));
  for (int f = 1; f <= last_frame; ++f) {
    const BonePose bones = scene.hand.skeleton.solve(scene.sequence.pose(f));
    decode::Landmarks lm;
    for (int i = 0; i < kLandmarkCount; ++i) lm[i] = bones.position[landmark_joint(i)];
    const auto ev = decoder.observe(lm);
    out[f].label = decoder.current_label();
    if (ev) {
      out[f].snapshot = ev->snapshot;
      out[f].fingers_matched = ev->fingers_matched;
    } else {
      out[f].fingers_matched = decoder.current().fingers_matched;
    }
  }
  return out;
}

render::SceneGeometry load_scene_geometry(const io::Scene& scene) {
  const tinygltf::Model model = io::load_gltf_model(scene.hand_path);
  render::SceneGeometry geo = io::load_gltf_geometry(model, scene.hand_path);
  // The loader gives offsets relative to the glTF joint node; the skeleton's joint frames are the same
  // frames with any scale baked into bone lengths, so carry that difference into the offset.
  const BonePose rest = scene.hand.skeleton.rest_pose();
  for (auto& inst : geo.instances) {
    if (inst.joint < 0) continue;
    inst.offset = inst.offset * scene.hand.rest_world[inst.joint] * rest.world[inst.joint].inverse();
  }
  for (const auto& prop : scene.props) {
    const tinygltf::Model pm = io::load_gltf_model(prop.path);
    render::SceneGeometry pg = io::load_gltf_geometry(pm, prop.path, prop.transform);
    for (auto& inst : pg.instances) {
      if (inst.joint >= 0) {  // a prop is static even if a node happens to carry a joint name
        inst.joint = -1;
      }
    }
    geo.append(pg);
  }
  return geo;
}

std::vector<std::vector<Imath::M44d>> instance_transforms(const io::Scene& scene, const render::SceneGeometry& geo,
                                                          const render::RenderSettings& settings, int frame) {
  const std::vector<double> offsets = render::Renderer::motion_step_frame_offsets(settings);
  std::vector<BonePose> poses;
  poses.reserve(offsets.size());
  for (double dt : offsets) poses.push_back(scene.hand.skeleton.solve(scene.sequence.pose(frame + dt)));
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

void camera_matrices(const render::CameraDesc& cam, int width, int height, Imath::M44d& world_to_camera,
                     Imath::M44d& world_to_ndc) {
  // Camera looks down its -Z with +Y up (OpenEXR/glTF convention).
  const Imath::V3d fwd = (cam.look_at - cam.position).normalized();
  const Imath::V3d right = fwd.cross(cam.up).normalized();
  const Imath::V3d up = right.cross(fwd);
  const Imath::M44d cam_to_world(right.x, right.y, right.z, 0, up.x, up.y, up.z, 0, -fwd.x, -fwd.y, -fwd.z, 0,
                                 cam.position.x, cam.position.y, cam.position.z, 1);
  world_to_camera = cam_to_world.inverse();
  const double t = std::tan(cam.fov_deg * std::numbers::pi / 360.0);
  const double aspect = static_cast<double>(width) / height;
  const double n = 0.01, f = 100.0;
  // Row-vector perspective projection to NDC [-1, 1]^2 (OpenGL style).
  Imath::M44d proj(1.0 / (aspect * t), 0, 0, 0, 0, 1.0 / t, 0, 0, 0, 0, -(f + n) / (f - n), -1, 0, 0,
                   -2.0 * f * n / (f - n), 0);
  world_to_ndc = world_to_camera * proj;
}

std::string gesture_description(const io::Scene& scene, int frame) {
  const motion::FrameState st = scene.sequence.state(frame);
  const auto& g = scene.library.gestures();
  if (st.from_gesture == st.to_gesture) return g[st.to_gesture].name;
  return g[st.from_gesture].name + " -> " + g[st.to_gesture].name;
}

}  // namespace gt::app
