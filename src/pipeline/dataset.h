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

#include <Imath/ImathMatrix.h>

#include <cstdint>
#include <optional>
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

// The scene camera with the randomised position, roll and field of view of `frame` (frame 0 for a
// per-sequence draw is chosen by the caller).
render::CameraDesc randomized_camera(const Randomize& r, const render::CameraDesc& base, int frame);

// The hand's extra transform of `frame` (row vectors): scale and rotation about `wrist`; identity when
// neither is randomised.
Imath::M44d randomized_hand(const Randomize& r, const Imath::V3d& wrist, int frame);

}  // namespace gt::pipeline
