// Data-set scenes (docs/training-data.md, issue 15): the `"dataset"` preset (N independent frames, each a
// random gesture from a list, posed at its held end pose or anywhere along a transition from another
// one) and the `"randomize"` section (camera on a sphere patch around the hand with distance and roll
// ranges, hand scale, wrist orientation). Every draw is a hash of (seed, frame, dimension), so a frame's
// values do not depend on which other frames a run renders, the thread count or the chunking.
#pragma once

#include "common/json_reader.h"
#include "hand/skeleton.h"
#include "motion/gesture_library.h"
#include "render/camera.h"
#include "render/material.h"
#include "render/render_settings.h"
#include "render/scene_geometry.h"

#include <Imath/ImathMatrix.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace gt::pipeline {

struct UniformRange {
  double lo = 0, hi = 0;
  double at(double u) const { return lo + (hi - lo) * u; }  // u in [0, 1)
};

// "randomize": {"seed": 1, "per": "frame" | "sequence",
//   "camera": {"target": [x, y, z], "distance_m": [lo, hi], "azimuth_deg": [lo, hi], "elevation_deg": [lo, hi],
//              "roll_deg": [lo, hi], "fov_deg": [lo, hi]},
//   "hand_scale": [lo, hi], "wrist_deg": [lo, hi]}
// Azimuth is about world +Y from +Z (the side the palm of the shipped hand faces), elevation above the
// XZ plane; roll turns the camera about its view axis. wrist_deg: each of three Euler angles (XYZ) of a
// rotation of the whole hand about its wrist joint. Any part left out keeps the scene's value.
struct Randomize {
  uint64_t seed = 0;
  bool per_frame = true;
  struct Camera {
    Imath::V3d target{0, 0.09, 0};
    UniformRange distance_m{0.45, 0.45}, azimuth_deg, elevation_deg, roll_deg;
    std::optional<UniformRange> fov_deg;
  };
  std::optional<Camera> camera;
  std::optional<UniformRange> hand_scale, wrist_deg;

  // "proportions": {"palm": [lo, hi], "fingers": [lo, hi], "segments": [lo, hi]}: factors of segment lengths
  // (joint centre to joint centre) within anatomical ranges (each in [0.8, 1.2]): `palm` one factor for the
  // four finger metacarpals, `fingers` one per digit for its phalanges (the thumb's metacarpal too),
  // `segments` one more per segment. Each rigid bone mesh scales with its segment about its joint.
  struct Proportions {
    std::optional<UniformRange> palm, fingers, segments;
  };
  std::optional<Proportions> proportions;

  // A colour range: `lo + t (hi - lo)` per channel, with one t for all three (a tone line: the skin-tone
  // range from one colour to another) or one t per channel (`per_channel`, backdrops).
  struct ColorRange {
    Imath::V3f lo{0.5f, 0.5f, 0.5f}, hi{0.5f, 0.5f, 0.5f};
  };
  // "materials": {"albedo": [[r, g, b], [r, g, b]], "roughness": [lo, hi]}: base colour (bones; skin: the
  // subsurface albedo, which is its base colour) and roughness of every hand material.
  struct Materials {
    std::optional<ColorRange> albedo;
    std::optional<UniformRange> roughness;
  };
  std::optional<Materials> materials;
  // "backdrop": {"albedo": [[r, g, b], [r, g, b]]}: base colour of every prop material (each channel drawn
  // on its own; a base-colour texture is multiplied by it).
  std::optional<ColorRange> backdrop_albedo;
  // "lights": {"key_azimuth_deg", "key_elevation_deg", "temperature_k", "intensity"}: the studio rig's key
  // light moved on its sphere around its target (azimuth about +Y from +Z, elevation above the XZ plane),
  // its colour a black body of that temperature (same luminance), and every rig light scaled by intensity.
  struct Lights {
    std::optional<UniformRange> key_azimuth_deg, key_elevation_deg, temperature_k, intensity;
  };
  std::optional<Lights> lights;
  // "environment": {"folder": dir, "rotation_deg": [lo, hi], "strength": [lo, hi]}: a lat-long map chosen
  // from the .exr/.hdr files of the folder (sorted by name; resolved against the scene file by load_scene),
  // turned about +Y.
  struct EnvironmentMaps {
    std::string folder;             // as written in the scene
    std::vector<std::string> maps;  // resolved paths, sorted (load_scene fills it; empty is an error)
    UniformRange rotation_deg{0, 0}, strength{1, 1};
  };
  std::optional<EnvironmentMaps> environment;
};

// "dataset": {"frames": N, "seed": 7, "gestures": [names] (default: the whole library),
//             "moving_fraction": 0.3 (share of frames along a transition), "minor_frames": 12}
struct DatasetSpec {
  int frames = 1;
  uint64_t seed = 0;
  std::vector<int> gestures;  // library indices
  double moving_fraction = 0;
  int minor_frames = 12;  // a transition's length in frames: motion blur of a moving frame covers 1/minor_frames
};

// What one data-set frame renders.
struct DatasetFrame {
  int from = 0, to = 0;  // library indices (equal while held)
  double progress = 1;   // along from -> to
  bool held = true;
};

// Parse the sections (Object::finish is called; errors are InputError naming the file and field:
// reversed ranges, negative or zero counts, unknown keys, unknown gestures, a range outside its domain).
DatasetSpec parse_dataset(const json::Value& section, const motion::GestureLibrary& library);
Randomize parse_randomize(const json::Value& section);

// A uniform number in [0, 1) from (seed, frame, dimension): splitmix64 of their combination.
double hash_uniform(uint64_t seed, uint64_t frame, uint32_t dimension);

DatasetFrame dataset_frame(const DatasetSpec& spec, int frame);

// Factors of every joint's rest translation (its segment from the parent) for `frame`: 1 for the wrist and
// the metacarpal bases (the palm's layout), all 1 without "proportions".
std::array<double, kJointCount> segment_factors(const Randomize& r, int frame);
// The rest pose of `base` with segment lengths scaled by `factors` (Skeleton::rest translations).
std::array<JointRest, kJointCount> scaled_rest(const std::array<JointRest, kJointCount>& base,
                                               const std::array<double, kJointCount>& factors);
// The scale of joint j's bone mesh: the factor of the segment it spans (to its first child); 1 for the wrist.
double bone_mesh_factor(const std::array<double, kJointCount>& factors, int joint);

// A black body's colour at `kelvin` (1667-25000 K; Kim et al. 2002 Planckian locus) in linear Rec.709 with
// luminance 1.
Imath::V3f blackbody_rgb(double kelvin);

// Whether materials, lights, environment or backdrop vary (the render job then builds the renderer of each
// frame from randomized_look; camera and hand vary without a rebuild).
bool look_varies(const Randomize& r);

// The studio rig as explicit lights (areas named "studio-key", "studio-fill", "studio-rim"), its dim
// environment and, when the scene shows it, its cyclorama appended to geo; the same image as the implicit
// rig. Nothing when the scene names its own lights. Done once per job before randomized_look.
void make_studio_rig_explicit(render::SceneGeometry& geo, render::RenderParts& parts);

// The draws of `frame` applied to a copy of the job's geometry and render parts: hand materials (those of
// joint-attached or deforming instances), backdrop materials (every other non-emissive one), the explicit
// studio rig's key moved and tinted and every rig light (and its environment) scaled, the environment map.
void randomized_look(const Randomize& r, int frame, render::SceneGeometry& geo, render::RenderParts& parts);

// The scene camera with the randomised position, roll and field of view of `frame` (frame 0 for a
// per-sequence draw is chosen by the caller).
render::CameraDesc randomized_camera(const Randomize& r, const render::CameraDesc& base, int frame);

// The hand's extra transform of `frame` (row vectors): scale and rotation about `wrist`; identity when
// neither is randomised.
Imath::M44d randomized_hand(const Randomize& r, const Imath::V3d& wrist, int frame);

}  // namespace gt::pipeline
