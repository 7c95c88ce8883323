// SkinnedHand (pipeline/skin_pose.h): the scene's skinned meshes posed for every motion step of a frame. Apart
// from skin_pose.cpp so the loaders (and the fuzz targets that link only them) need no renderer.
#include "pipeline/scene_frames.h"
#include "pipeline/skin_pose.h"

#include "pipeline/scene_file.h"
#include "render/renderer.h"

#include <algorithm>

namespace gt::pipeline {

SkinnedHand::SkinnedHand(const Scene& scene, const render::SceneGeometry& geometry) : geometry_(geometry) {
  bindings_ = bind_skins(scene.hand_model, scene.hand_path, scene.hand, geometry);
  for (size_t i = 0; i < geometry.instances.size(); ++i)
    if (geometry.instances[i].deforms) instances_.push_back(static_cast<int>(i));
  if (instances_.size() != geometry.skinned.size())
    throw std::logic_error("SkinnedHand: deforming instances and skinned meshes differ in number");
}

std::vector<SkinnedHand::Deformed> SkinnedHand::pose(const Scene& scene, const render::RenderSettings& settings,
                                                     int frame) const {
  const std::vector<double> offsets = render::Renderer::motion_step_frame_offsets(settings);
  std::vector<BonePose> poses;
  for (double dt : offsets) poses.push_back(scene_bones(scene, frame, dt));
  std::vector<Deformed> out(instances_.size());
  for (size_t k = 0; k < instances_.size(); ++k) {
    Deformed& d = out[k];
    d.instance = instances_[k];
    d.positions.resize(poses.size());
    d.normals.resize(poses.size());
    for (size_t s = 0; s < poses.size(); ++s)
      pose_skinned_instance(geometry_, bindings_, k, poses[s], scene.skinning, d.positions[s], d.normals[s]);
    // A hand that holds still over the shutter is one step: identical to rendering without motion blur.
    bool still = true;
    for (size_t s = 1; s < poses.size() && still; ++s) still = d.positions[s] == d.positions[0];
    if (still) {
      d.positions.resize(1);
      d.normals.resize(1);
    }
  }
  return out;
}

void SkinnedHand::set_neighbour_vertices(render::Renderer& renderer, const Scene& scene,
                                         const render::RenderSettings& settings, int frame, int last_frame) const {
  if (instances_.empty()) return;
  render::RenderSettings still = settings;
  still.shutter = 0;
  std::vector<Deformed> at[3];
  for (int k = 0; k < 3; ++k) at[k] = pose(scene, still, std::clamp(frame - 1 + k, 1, std::max(1, last_frame)));
  for (size_t i = 0; i < instances_.size(); ++i)
    renderer.set_neighbour_vertices(instances_[i], std::move(at[0][i].positions[0]), std::move(at[1][i].positions[0]),
                                    std::move(at[2][i].positions[0]));
}

}  // namespace gt::pipeline
