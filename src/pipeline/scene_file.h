// The scene file (README "Scene file"): one JSON naming the hand model glTF, the render gesture library,
// the decoding library, the sequence, props, camera, lights, environment, render settings and output.
// load_scene() reads the whole document through one JSON reader (every key of every section is checked,
// unknown ones before any file is loaded), then loads every file it names once: glTF models with their
// images, both libraries. Paths are relative to the scene file. One Scene serves any frame range.
#pragma once

#include "decode/decoding_library.h"
#include "formats/frame_writer.h"
#include "formats/gltf_skeleton.h"
#include "formats/view_transform.h"
#include "motion/gesture_library.h"
#include "motion/sequence.h"
#include "pipeline/dataset.h"
#include "pipeline/skin_material.h"
#include "render/render_settings.h"
#include "render/scene_geometry.h"
#include "render/skinning.h"
#include "common/name_table.h"

#include <Imath/ImathMatrix.h>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace gt::pipeline {

struct OutputSettings {
  std::string folder;               // absolute or relative to the working directory
  std::string name = "frame.####";  // #### = zero-padded frame number
  formats::ImageFormat format = formats::ImageFormat::kExr;
  int png_bits = 8;                                             // 8 | 16
  formats::ViewTransform view = formats::ViewTransform::kSrgb;  // PNG view transform
  double exposure = 0.0;                                        // stops, PNG only
  formats::ExrCompression compression = formats::ExrCompression::kZip;
  bool noise_aovs = false;        // EXR: also write variance.RGB and samples.count
  bool burn_labels = true;        // decoded label drawn below the hand in PNG frames
  bool denoise = false;           // denoise every frame from its own half buffers (docs/denoising.md)
  bool denoise_features = false;  // EXR: write the denoiser's half-buffer layers (implied by denoise)
  bool annotations = false;       // per-frame keypoints, camera, boxes, gesture (docs/training-data.md)
  // "crop": {"size": N, "margin": m}: each frame is the square window around the hand's projected joints
  // (side = the larger box side x (1 + 2 m)) of the render resolution's frame, rendered at N x N with K
  // adjusted (pipeline/scene_frames.h crop_window). size 0 = off.
  struct Crop {
    int size = 0;
    double margin = 0.2;
  } crop;
};

// What of the hand file renders: its skinned meshes, its rigid (bone) meshes, or both (bones inside a
// translucent skin).
enum class HandParts { Both, Skin, Bones };
inline constexpr NameTable<HandParts, 3> kHandPartsNames{
    {{"both", HandParts::Both}, {"skin", HandParts::Skin}, {"bones", HandParts::Bones}}};

struct Prop {
  std::string path;       // glTF, resolved against the scene folder
  Imath::M44d transform;  // placement in world (row vectors)
  tinygltf::Model model;  // read once
};

struct Scene {
  std::string path;  // the scene file
  std::string hand_path, gestures_path, decoding_path;
  tinygltf::Model hand_model;  // the hand glTF, read once (images decoded once)
  formats::HandSkeletonGltf hand;
  render::SceneGeometry hand_geometry;  // the hand file's meshes, skins, materials (read once, checked at load)
  std::vector<formats::JointMapEntry> joint_map;                     // scene "joint_map": node name -> WebXR joint
  render::SkinningMethod skinning = render::SkinningMethod::Linear;  // scene "skinning"
  HandParts hand_parts = HandParts::Both;  // scene "hand_parts": which of the hand file's meshes render
  std::optional<SkinMaterial> skin_material;  // scene "skin" (applied to hand_geometry; kept for export)
  motion::GestureLibrary library;
  motion::Sequence sequence;           // refers to `library`: Scene is not copyable or movable
  std::optional<DatasetSpec> dataset;  // "dataset" instead of "sequence": N independent frames (sequence holds N)
  std::optional<Randomize> randomize;  // "randomize": camera, hand scale, wrist (pipeline/dataset.h)
  std::optional<decode::DecodingLibrary> decoding;  // absent when the scene names none
  std::vector<Prop> props;
  OutputSettings output;
  render::RenderParts render;  // camera, lights, environment, render settings

  Scene() = default;
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;
};

// Throws InputError(file, JSON pointer, what) for the scene or any file it names.
std::unique_ptr<Scene> load_scene(const std::string& path);

// Resolve `relative` against the folder of `file` (absolute paths pass through).
std::string resolve_relative(const std::string& file, const std::string& relative);

// {"translation": [x,y,z], "rotation_deg": [x,y,z] (XYZ Euler), "scale": s} -> row-vector matrix; the
// object's other keys must have been asked already (props also carry "gltf").
Imath::M44d parse_placement(json::Object& placement);

}  // namespace gt::pipeline
