// What a scene's frame shows, for sequences and data sets alike (pipeline/dataset.h): the hand's joint
// pose at a time within the frame's shutter, the gesture being rendered, and the frame's camera. Every
// consumer (instance transforms, skinning, decoding, annotations, the render job) asks here, so a
// data-set frame is posed, labelled and annotated the same way a sequence frame is.
#pragma once

#include "hand/skeleton.h"
#include "pipeline/scene_file.h"
#include "render/camera.h"

#include <string>

namespace gt::pipeline {

// The frame number the randomisation draws with: `frame`, or 0 for a per-sequence draw.
int randomize_frame(const Scene& scene, int frame);

// The joints of `frame` at dt frames from its time (motion steps over the shutter), world space, with
// the randomised hand scale and wrist orientation applied.
BonePose scene_bones(const Scene& scene, int frame, double dt = 0);

struct FrameGesture {
  int from = 0, to = 0;  // library indices
  double progress = 1;   // through the transition, 0..1 (1 while held)
  bool held = true;
};
FrameGesture scene_gesture(const Scene& scene, int frame);

// The scene camera with the frame's randomised position, roll and field of view (the scene's camera
// section when nothing is randomised).
render::CameraDesc scene_camera(const Scene& scene, int frame);
bool camera_varies(const Scene& scene);

// The crop window of `frame` (scene output.crop): the box of the 25 joints projected through `camera` on a
// width x height frame, made square about its centre with side = the larger side x (1 + 2 margin) (at least
// 8 px); joints behind the camera are left out (none in front: the centred square of the shorter side).
render::FilmWindow crop_window(const Scene& scene, int frame, const render::CameraDesc& camera, int width, int height);

}  // namespace gt::pipeline
