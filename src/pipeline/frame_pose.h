// Posing one frame (paper section 3; docs/architecture.md, one frame): the scene's hand and props as renderer
// geometry, built once from the glTF models the scene loaded, and per frame the world transform of every
// instance at every motion step over the shutter, from the motion model through the skeleton.
#pragma once

#include "pipeline/scene_file.h"
#include "render/render_settings.h"
#include "render/scene_geometry.h"

#include <Imath/ImathMatrix.h>

#include <string>
#include <vector>

namespace gt::pipeline {

// Hand geometry (bone meshes attached to joints, re-expressed against the skeleton's rest frames) plus
// props placed by the scene (static even if a node carries a joint name).
render::SceneGeometry scene_geometry(const Scene& scene);

// World transforms of every instance at each motion step of `frame` (render::Renderer::
// motion_step_frame_offsets); static instances get one.
std::vector<std::vector<Imath::M44d>> instance_transforms(const Scene& scene, const render::SceneGeometry& geometry,
                                                          const render::RenderSettings& settings, int frame);

// "one" while held, "one -> two" while moving.
std::string gesture_description(const Scene& scene, int frame);

}  // namespace gt::pipeline
