// The scene file (README "Scene file"): one JSON naming the hand model glTF, the render gesture
// library, the decoding library, the sequence, props, camera, lights, environment, render settings
// and output. Paths are relative to the scene file. Loaded once per process, for any frame range.
#pragma once

#include "io/hand_skeleton_gltf.h"
#include "motion/gesture_library.h"
#include "motion/sequence.h"

#include <Imath/ImathMatrix.h>
#include <nlohmann/json.hpp>

#include <memory>
#include <string>
#include <vector>

namespace gt::io {

struct OutputSettings {
  std::string folder;                 // absolute or relative to the working directory
  std::string name = "frame.####";    // #### = zero-padded frame number
  std::string format = "exr";         // exr | png
  int png_bits = 8;                   // 8 | 16
  std::string view = "srgb";          // PNG view transform: srgb | filmic
  double exposure = 0.0;              // stops, PNG only
  std::string compression = "zip";    // EXR: zip | dwaa
  bool noise_aovs = false;             // EXR: also write variance.RGB and samples.count
  bool burn_labels = true;            // decoded label drawn below the hand in PNG frames
};

struct PropRef {
  std::string path;                   // glTF, resolved against the scene folder
  Imath::M44d transform;              // placement in world (row vectors)
};

struct Scene {
  std::string path;                   // the scene file
  nlohmann::json doc;                 // whole document, for the render sections
  std::string hand_path, gestures_path, decoding_path;
  HandSkeletonGltf hand;
  motion::GestureLibrary library;
  motion::Sequence sequence;          // refers to `library`: Scene is not copyable or movable
  std::vector<PropRef> props;
  OutputSettings output;

  Scene() = default;
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;
};

// Reads and validates everything except the render sections (camera, lights, environment, render),
// which io/render_scene_json parses. Throws InputError(file, JSON pointer, what).
std::unique_ptr<Scene> load_scene(const std::string& path);

// Resolve `relative` against the folder of `file` (absolute paths pass through).
std::string resolve_relative(const std::string& file, const std::string& relative);

// {"translation": [x,y,z], "rotation_deg": [x,y,z] (XYZ Euler), "scale": s} -> row-vector matrix.
Imath::M44d parse_placement(const nlohmann::json& j, const std::string& file, const std::string& pointer);

}  // namespace gt::io
