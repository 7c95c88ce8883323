// The offline renderer: owns the Embree device and scenes (built once), the lights, environment and
// camera; per frame it takes instance transforms over the shutter and fills FrameBuffers by tiles in
// parallel (TBB), each pixel accumulated by one task in sample order, so the result is bit-identical for
// any thread count and any frame range (docs/architecture.md, determinism).
#pragma once

#include "render/frame_buffers.h"
#include "render/render_settings.h"
#include "render/scene_geometry.h"

#include <Imath/ImathMatrix.h>

#include <atomic>
#include <memory>
#include <optional>
#include <vector>

namespace gt::render {

class Renderer {
 public:
  // Copies the geometry, applies settings.material_override, adds the studio rig if parts.lights says so
  // and area lights as emissive quads, builds one BVH per mesh. Static instances start at their offset
  // (world) transform; joint-attached ones at offset too until set_instance_transforms is called.
  // Throws gt::InputError("", "/camera/gltf_camera", ...) for an unknown glTF camera, "/environment/map"
  // for an unreadable map, std::invalid_argument for inconsistent geometry.
  Renderer(const SceneGeometry& geometry, const RenderParts& parts);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  const RenderSettings& settings() const;
  // The camera rays come from (scene camera or glTF camera): its matrices are the EXR metadata's.
  const Camera& camera() const;
  // Replaces the scene camera for the next frames (data sets: a camera per frame). Throws
  // gt::InputError("", "/camera", ...) for a degenerate view.
  void set_camera(const CameraDesc& desc);
  // Number of instances the caller transforms (those of the geometry given to the constructor).
  int instance_count() const;

  // Offsets, in frames, of the motion steps relative to the frame time: settings.motion_steps values
  // evenly spaced over [-shutter/2, +shutter/2] (one value 0 when shutter is 0 or motion_steps is 1).
  static std::vector<double> motion_step_frame_offsets(const RenderSettings& settings);

  // World transforms per caller instance, per motion step (at motion_step_frame_offsets; static
  // instances may pass 1 step). Throws std::invalid_argument on a size mismatch.
  void set_instance_transforms(const std::vector<std::vector<Imath::M44d>>& per_instance_steps);
  // World vertices of a deforming (skinned) caller instance per motion step (TracingScene::
  // set_deformed_vertices); call before set_instance_transforms, which commits the frame.
  void set_deformed_vertices(int instance, const std::vector<std::vector<Imath::V3f>>& positions,
                             const std::vector<std::vector<Imath::V3f>>& normals);

  // For RenderSettings::motion_vectors: each caller instance's world transform at the previous, this
  // and the next frame time (no shutter; at the sequence ends pass this frame's as the neighbour).
  void set_neighbour_transforms(const std::vector<Imath::M44d>& previous, const std::vector<Imath::M44d>& current,
                                const std::vector<Imath::M44d>& next);

  // For RenderSettings::motion_vectors on a deforming (skinned) caller instance: its world vertices at
  // the previous, this and the next frame time (no shutter), so its vectors follow the skin exactly.
  // Without them a deforming instance's vectors come from set_neighbour_transforms like any other.
  void set_neighbour_vertices(int instance, std::vector<Imath::V3f> previous, std::vector<Imath::V3f> current,
                              std::vector<Imath::V3f> next);

  // Renders frame `frame` (its number enters the sample hashes) into fb (resized to the resolution).
  void render(int frame, FrameBuffers& fb);

  // While *flag is true, render() starts no further tile row and returns early, leaving fb incomplete
  // (SIGINT/SIGTERM in the render command: stop within a second, whatever the resolution). nullptr = never.
  void set_cancel_flag(const std::atomic<bool>* flag);

  // The first surface along a ray at the frame time (ray time 0.5, the shutter's centre), for queries
  // outside the image loop (pipeline/annotations: keypoint visibility): its distance and the hand joint
  // it belongs to (TracingScene::hit_joint; -1 for props, the rig and the backdrop). Read-only; valid
  // after set_instance_transforms.
  struct Probe {
    float t = 0;
    int joint = -1;
  };
  std::optional<Probe> first_hit(const Imath::V3f& origin, const Imath::V3f& dir, float tfar) const;

  // Rays traced by the last render() (camera + extension + shadow), for benchmarks.
  uint64_t last_ray_count() const;
  // Camera samples taken in the last render() (width x height x spp unless adaptive sampling stopped pixels).
  uint64_t last_sample_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gt::render
