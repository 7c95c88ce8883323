// Exporting a scene's whole gesture sequence as one animated glTF 2.0 binary (issue 5): the hand model's
// node tree, meshes and materials, props placed by the scene, the camera, the lights (KHR_lights_punctual;
// rectangular area lights as emissive quads) and ONE animation with a LINEAR rotation channel per joint
// node, one key per minor frame (paper section 3), plus gesture arrive/depart markers in extras.
#pragma once

#include "common/name_table.h"
#include "formats/gltf_skeleton.h"
#include "hand/skeleton.h"
#include "pipeline/scene_file.h"
#include "render/render_settings.h"

#include <Imath/ImathMatrix.h>
#include <Imath/ImathQuat.h>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace tinygltf {
class Model;
}

namespace gt::pipeline {

// How rectangular area lights (the scene's or the default studio rig's) are written: as the emissive
// quads the renderer itself uses (exact in any path tracer that samples emissive meshes, e.g. Cycles), or
// as KHR_lights_punctual spot lights approximating them (on-axis intensity = radiance * area, 90 deg
// cone) for viewers without mesh lights.
enum class AreaLightExport { EmissiveQuad, Spot };
inline constexpr NameTable<AreaLightExport, 2> kAreaLightExportNames{
    {{"quad", AreaLightExport::EmissiveQuad}, {"spot", AreaLightExport::Spot}}};

struct AnimationExportOptions {
  double fps = 24.0;  // key times are frame / fps (frame 1 at 1/fps)
  AreaLightExport area_lights = AreaLightExport::EmissiveQuad;
  std::optional<int> width, height;  // the camera's aspect ratio (default: the scene's resolution)
};

// One gesture event on the time line (animation.extras.markers).
struct GestureMarker {
  int frame = 1;
  double time = 0.0;  // frame / fps
  std::string gesture;
  std::string event;  // "arrive": first frame showing the gesture exactly;
                      // "depart": last frame still showing it before the next transition
};

// Markers of a sequence in frame order: one "arrive" per step (the first gesture arrives at frame 1) and
// one "depart" per step that is followed by another.
std::vector<GestureMarker> gesture_markers(const motion::Sequence& sequence, double fps);

// The rotation of every joint node in its glTF parent node's frame for a pose. The hand glTF may put
// helper nodes (with rotation and uniform scale) between joints and scale its root: the rotation is
// derived from Skeleton::local_rotation through rotation-only world frames, so the node's world
// transform is the skeleton's bone transform times the node's own (constant) scale.
class JointNodeRotations {
 public:
  JointNodeRotations(const tinygltf::Model& hand_model, const formats::HandSkeletonGltf& hand, const std::string& path);
  // Unit quaternions (Imath order: r = w, v = x, y, z); the caller picks the hemisphere between keys.
  std::array<Imath::Quatd, kJointCount> at(const HandPose& pose) const;
  // Joints whose node does not hang (through helper nodes) under a joint node, e.g. all joints of a
  // hand flat under an armature (the WebXR generic hand, hand-skin.glb): their node translation moves
  // too. moves(j) says which; translation(j, posed) is the node's local translation at a pose.
  bool moves(int j) const { return translate_[j]; }
  Imath::V3d translation(int j, const BonePose& posed) const;

 private:
  std::array<bool, kJointCount> translate_{};
  std::array<Imath::M44d, kJointCount> parent_inverse_{};  // inverse world transform of the node's parent
  const formats::HandSkeletonGltf* hand_ = nullptr;
  std::array<int, kJointCount> parent_joint_{};  // nearest joint ancestor of the node's parent, -1 none
  std::array<bool, kJointCount> parent_is_joint_{};
  std::array<Imath::M44d, kJointCount> parent_static_{};  // rotation of the parent node relative to
                                                          // parent_joint_'s frame, or to world if none
};

// Builds the animated glTF: hand (first, so its node/mesh/material indices are those of the hand file),
// props (each under a node carrying its scene placement), camera "camera" (unless the scene uses a glTF
// camera by name), lights, and the animation "gesture-sequence". Scene extras: {"gesturetrace": {"fps",
// "frame_start", "frame_end", "resolution", "environment", "max_depth", "area_lights"}}.
tinygltf::Model build_animation_gltf(const Scene& scene, const AnimationExportOptions& options);

}  // namespace gt::pipeline
