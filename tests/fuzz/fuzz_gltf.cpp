// libFuzzer target: glTF/GLB loading as the scene loads a hand, and as a prop (formats::load_gltf_model,
// formats::skeleton_from_gltf, formats::load_gltf_geometry; Khronos glTF 2.0), including skins (issue 13):
// skins and their inverse bind matrices, JOINTS_n/WEIGHTS_n, binding the skin joints to the skeleton
// (pipeline::bind_skins) and skinning every skinned mesh at a bent pose, linear and dual-quaternion.
// The input is written as .glb when it starts with the GLB magic, else as .gltf. Anything but success
// or gt::InputError is a finding.
#include "common/input_policy.h"
#include "formats/gltf_scene.h"
#include "formats/gltf_skeleton.h"
#include "fuzz_input.h"
#include "pipeline/skin_pose.h"

#include <cstring>
#include <optional>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // Confined to the scratch folder (issue 18): a buffer or image URI leaving it must be refused.
  static const bool installed = [] {
    gt::InputPolicy p;
    p.confined = true;
    // As a worker run with --limit image_mpixels=1 --limit texture_mb=64: at the default 64 Mpixels a
    // 100-byte PNG can make stb_image allocate its inflate buffer for the declared size (up to 256 MB,
    // poisoned by ASan) before it finds no pixel data. A texture over the limit takes the same refusal
    // path as one over the default.
    p.limits.image_pixels = 1 << 20;
    p.limits.texture_bytes = 64 << 20;
    p.roots = {*gt::canonical_root(gt::fuzz::scratch_folder())};
    gt::set_policy(p);
    return true;
  }();
  (void)installed;
  const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  const std::string& path = gt::fuzz::write_input(data, size, glb ? "model.glb" : "model.gltf");
  try {
    const tinygltf::Model model = gt::formats::load_gltf_model(path);
    // As a hand (scene_file.cpp): skeleton first, then geometry with the skin joints known.
    std::optional<gt::formats::HandSkeletonGltf> hand;
    try {
      hand = gt::formats::skeleton_from_gltf(model, path);
    } catch (const gt::InputError&) {
    }
    const gt::render::SceneGeometry geo =
        gt::formats::load_gltf_geometry(model, path, Imath::M44d(), hand ? &hand->node_joint : nullptr);
    if (hand && !geo.skinned.empty()) {
      const auto bindings = gt::pipeline::bind_skins(model, path, *hand, geo);
      gt::HandPose bent;  // every flexion joint at 40 degrees, the thumb at 20
      for (int f = 0; f < gt::kFingerCount; ++f)
        for (double& a : bent.fingers[f].flex_rad) a = (f == 0 ? 20 : 40) * 0.0174532925;
      const gt::BonePose pose = hand->skeleton.solve(bent);
      std::vector<Imath::V3f> positions, normals;
      for (size_t i = 0; i < geo.skinned.size(); ++i)
        for (auto method : {gt::render::SkinningMethod::Linear, gt::render::SkinningMethod::DualQuaternion})
          gt::pipeline::pose_skinned_instance(geo, bindings, i, pose, method, positions, normals);
    }
  } catch (const gt::InputError&) {
  }
  return 0;
}
