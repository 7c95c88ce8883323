// libFuzzer target: the data-set sections of a scene (issue 15, docs/training-data.md): "dataset"
// (pipeline::parse_dataset against the shipped gesture library) and "randomize" (parse_randomize: camera,
// hand scale, wrist, proportions, materials, backdrop, lights, environment ranges), then every draw the
// render job makes from them at the first frames and at the last and a huge frame number: the data-set
// frame, segment factors and the scaled rest pose, the camera, the hand transform, and the look (materials,
// the explicit studio rig moved, tinted and scaled) applied to a copy of a small scene. No file is opened:
// an environment folder is resolved by load_scene, which the `scene` target covers. Anything but success
// or gt::InputError is a finding.
#include "common/json_reader.h"
#include "fuzz_input.h"
#include "motion/gesture_library.h"
#include "pipeline/dataset.h"
#include "render/render_settings.h"
#include "render/scene_geometry.h"

#include <algorithm>
#include <climits>

namespace {

// A hand instance (joint-attached) and a backdrop instance, one material each, as the look draws see them.
gt::render::SceneGeometry small_scene() {
  gt::render::SceneGeometry g;
  g.materials.resize(2);
  gt::render::Mesh m;
  m.positions = {{0, 0, 0}, {0.01f, 0, 0}, {0, 0.01f, 0}};
  m.indices = {0, 1, 2};
  m.material = 0;
  g.meshes.push_back(m);
  m.material = 1;
  g.meshes.push_back(m);
  gt::render::MeshInstance hand;
  hand.mesh = 0;
  hand.joint = 3;
  g.instances.push_back(hand);
  gt::render::MeshInstance backdrop;
  backdrop.mesh = 1;
  g.instances.push_back(backdrop);
  return g;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const gt::motion::GestureLibrary lib =
      gt::motion::load_gesture_library(std::string(GT_SOURCE_DIR) + "/models/gestures.json");
  const nlohmann::json doc = nlohmann::json::parse(data, data + size, nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) return 0;
  try {
    const gt::json::Value root = gt::json::root(doc, "scenes/dataset.json");
    gt::json::Object o(root);
    if (const auto d = o.find("dataset")) {
      const gt::pipeline::DatasetSpec spec = gt::pipeline::parse_dataset(*d, lib);
      for (const int f : {0, 1, spec.frames / 2, spec.frames - 1}) (void)gt::pipeline::dataset_frame(spec, std::max(0, f));
    }
    if (const auto r = o.find("randomize")) {
      const gt::pipeline::Randomize rz = gt::pipeline::parse_randomize(*r);
      std::array<gt::JointRest, gt::kJointCount> base{};
      for (auto& j : base) j.translation = {0, 0.02, 0.005};
      gt::render::SceneGeometry geo = small_scene();
      gt::render::RenderParts parts;
      if (rz.lights) gt::pipeline::make_studio_rig_explicit(geo, parts);
      for (const int f : {0, 1, 2, 12345, INT_MAX}) {
        const auto factors = gt::pipeline::segment_factors(rz, f);
        (void)gt::pipeline::scaled_rest(base, factors);
        for (int j = 0; j < gt::kJointCount; ++j) (void)gt::pipeline::bone_mesh_factor(factors, j);
        (void)gt::pipeline::randomized_camera(rz, parts.camera, f);
        (void)gt::pipeline::randomized_hand(rz, {0, 0.02, 0}, f);
        if (gt::pipeline::look_varies(rz)) {
          gt::render::SceneGeometry g = geo;
          gt::render::RenderParts p = parts;
          gt::pipeline::randomized_look(rz, f, g, p);
        }
      }
    }
  } catch (const gt::InputError&) {
  }
  return 0;
}
