// libFuzzer target: the scene file loader (pipeline::load_scene, README "Scene file", render sections
// included; the hand's joint_map, hand_placement, skinning and hand_parts keys, issue 13), fed bytes as
// a scene JSON beside a models/ folder, confined
// to the allowed roots like the command (so a path out of them is refused, never read). Any outcome
// but success or gt::InputError (one clear line, exit 2 in the command) is a finding: a crash, a
// sanitizer report, a hang or another exception type (which the command would report as exit 1).
#include "common/input_policy.h"
#include "fuzz_input.h"
#include "pipeline/scene_file.h"
#include "pipeline/skin_pose.h"

#include <algorithm>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // Confined as the command confines it (issue 18): the scene's folder tree (the scratch folder), the
  // shipped models/ and the small corpus hands; any other path must be refused with an InputError.
  static const bool installed = [] {
    gt::InputPolicy p;
    p.confined = true;
    // As a worker run with --limit image_mpixels=1 --limit texture_mb=64: at the default 64 Mpixels a
    // 100-byte PNG can make stb_image allocate its inflate buffer for the declared size (up to 256 MB,
    // poisoned by ASan) before it finds no pixel data. A texture over the limit takes the same refusal
    // path as one over the default.
    p.limits.image_pixels = 1 << 20;
    p.limits.texture_bytes = 64 << 20;
    for (const auto& d : {gt::fuzz::scratch_folder(), std::filesystem::path(GT_SOURCE_DIR) / "models",
                          std::filesystem::path(GT_SOURCE_DIR) / "tests/fuzz/corpus/gltf"})
      if (const auto r = gt::canonical_root(d)) p.roots.push_back(*r);
    gt::set_policy(p);
    return true;
  }();
  (void)installed;
  const std::string& path = gt::fuzz::write_input(data, size, "scenes/input.json");
  try {
    const auto scene = gt::pipeline::load_scene(path);
    // Evaluate the sequence where a render would: first, last and a fractional (motion blur) time.
    // A skinned hand is posed there too, with the scene's skinning method.
    const int n = scene->sequence.frame_count();
    const auto& geo = scene->hand_geometry;
    const auto bindings = gt::pipeline::bind_skins(scene->hand_model, scene->hand_path, scene->hand, geo);
    std::vector<Imath::V3f> positions, normals;
    for (int f : {1, std::max(1, n / 2), n}) {
      (void)scene->sequence.state(f);
      const gt::BonePose pose = scene->hand.skeleton.solve(scene->sequence.pose(f + 0.25));
      for (size_t i = 0; i < geo.skinned.size(); ++i)
        gt::pipeline::pose_skinned_instance(geo, bindings, i, pose, scene->skinning, positions, normals);
    }
  } catch (const gt::InputError&) {
  }
  return 0;
}
