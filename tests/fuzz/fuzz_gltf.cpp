// libFuzzer target: glTF/GLB loading as a hand model and as a prop (formats::load_gltf_model,
// formats::skeleton_from_gltf, formats::load_gltf_geometry; Khronos glTF 2.0). The input is written as .glb
// when it starts with the GLB magic, else as .gltf. Anything but success or gt::InputError is a finding.
#include "common/input_policy.h"
#include "fuzz_input.h"
#include "formats/gltf_scene.h"
#include "formats/gltf_skeleton.h"

#include <cstring>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // Confined to the scratch folder (issue 18): a buffer or image URI leaving it must be refused.
  static const bool installed = [] {
    gt::InputPolicy p;
    p.confined = true;
    p.roots = {*gt::canonical_root(gt::fuzz::scratch_folder())};
    gt::set_policy(p);
    return true;
  }();
  (void)installed;
  const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  const std::string path = gt::fuzz::write_input(data, size, glb ? "model.glb" : "model.gltf");
  try {
    const tinygltf::Model model = gt::formats::load_gltf_model(path);
    try {
      (void)gt::formats::load_gltf_geometry(model, path);
    } catch (const gt::InputError&) {
    }
    (void)gt::formats::skeleton_from_gltf(model, path);
  } catch (const gt::InputError&) {
  }
  return 0;
}
