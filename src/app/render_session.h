// One render job: a scene loaded once, the frames to render, the renderer, the decoder's labels and
// the frame folder (issue "Film-quality rendering", DESIGN.md pipeline). The `render` command and
// benchmarks drive it; every frame's pixels depend only on (scene, settings, frame number).
#pragma once

#include "io/frame_writer.h"
#include "io/scene_file.h"
#include "render/renderer.h"
#include "render/render_settings.h"
#include "render/scene_geometry.h"

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace gt::app {

// What the decoder read at each frame (frame 1 .. N), computed from joint positions alone.
struct FrameLabel {
  std::string label;         // "" when the scene has no decoding library
  bool snapshot = false;
  int fingers_matched = 0;
};

// The decoder runs over the whole sequence from frame 1 (it is cheap: positions only), so a frame
// rendered alone carries the same label as in a full run.
std::vector<FrameLabel> decode_sequence(const io::Scene& scene, int last_frame);

// Hand geometry (bone meshes attached to joints, re-expressed against the skeleton's rest frames)
// plus props placed by the scene.
render::SceneGeometry load_scene_geometry(const io::Scene& scene);

// World transforms of every instance at each motion step of `frame`.
std::vector<std::vector<Imath::M44d>> instance_transforms(const io::Scene& scene, const render::SceneGeometry& geo,
                                                          const render::RenderSettings& settings, int frame);

// Camera matrices for EXR metadata (Imath row vectors, OpenEXR worldToCamera / worldToNDC).
void camera_matrices(const render::CameraDesc& cam, int width, int height, Imath::M44d& world_to_camera,
                     Imath::M44d& world_to_ndc);

// "one" while held, "one -> two" while moving.
std::string gesture_description(const io::Scene& scene, int frame);

}  // namespace gt::app
