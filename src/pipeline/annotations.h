// Ground truth of one rendered frame (docs/training-data.md): the 25 WebXR joints at the frame time
// (the shutter's centre) projected through the render camera (render/camera_projection.h), each one's
// visibility by a ray cast from the camera centre, 3-D keypoints in camera and world space, K and the
// extrinsics, the hand's boxes from the bone-id mask and from the keypoints, the subject's handedness
// from the posed geometry, and the gesture being rendered with the decoder's label.
#pragma once

#include "formats/annotation_row.h"
#include "hand/skeleton.h"
#include "pipeline/frame_labels.h"
#include "pipeline/scene_file.h"
#include "render/camera_projection.h"
#include "render/frame_buffers.h"
#include "render/renderer.h"

#include <Imath/ImathVec.h>

#include <string>

namespace gt::pipeline {

// A joint counts as seen when the first surface the camera ray meets belongs to a bone touching it (its
// own bone, the one ending at it, and for the wrist the metacarpals) and lies within this distance of the
// joint centre: the bone's or skin's surface around the joint. Anything else in front is an occluder.
inline constexpr double kJointSurfaceRadiusM = 0.02;

// Visibility of a joint at `world` (its projection (u, v) given): outside if behind the camera or outside
// [0, width] x [0, height]; otherwise by the ray cast described above (renderer at this frame's pose).
formats::KeypointVisibility joint_visibility(const render::Renderer& renderer, const Imath::V3d& camera_position,
                                             int joint, const Imath::V3d& world, const render::Projection& p, int width,
                                             int height);

// Whether the hit joint counts as the surface of `joint`.
bool touches_joint(int joint, int hit_joint);

// "left" or "right": the subject's own hand. Right when (radial x distal) . palmar > 0, with radial the
// index MCP minus the pinky MCP, distal the middle MCP minus the wrist and palmar minus the wrist frame's
// +Y (WebXR: +Y dorsal; fingers flex toward -Y).
std::string handedness(const BonePose& pose);

// The whole row of frame `frame` (renderer posed at it and fb rendered from it). The camera is the
// renderer's.
formats::AnnotationRow annotate_frame(const Scene& scene, const render::Renderer& renderer, int frame,
                                      const std::string& file, const FrameLabel& label, const render::FrameBuffers& fb);

}  // namespace gt::pipeline
