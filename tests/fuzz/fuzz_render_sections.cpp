// libFuzzer target: the render sections of a scene (pipeline::parse_render_parts: "camera", "lights",
// "environment", "render"; README "Scene file") without loading any model, so the fuzzer spends its time
// on the section parser itself. Confined like the command (common/input_policy.h): an environment map
// path may only resolve inside the scratch folder. Anything but success or gt::InputError is a finding.
#include "common/input_policy.h"
#include "fuzz_input.h"
#include "pipeline/render_sections.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const bool installed = [] {
    gt::InputPolicy p;
    p.confined = true;
    p.roots = {*gt::canonical_root(gt::fuzz::scratch_folder())};
    gt::set_policy(p);
    return true;
  }();
  (void)installed;
  const std::string path = (gt::fuzz::scratch_folder() / "scenes/sections.json").string();
  const nlohmann::json doc = nlohmann::json::parse(data, data + size, nullptr, false);
  if (doc.is_discarded()) return 0;
  try {
    (void)gt::pipeline::parse_render_parts(doc, path);
  } catch (const gt::InputError&) {
  }
  return 0;
}
