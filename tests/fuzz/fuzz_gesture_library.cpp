// libFuzzer target: the render gesture library loader (motion::load_gesture_library, paper section 2)
// and, for a library that loads, a sequence through every gesture (motion::parse_sequence). Anything
// but success or gt::InputError is a finding.
#include "fuzz_input.h"
#include "motion/gesture_library.h"
#include "motion/sequence.h"

#include <nlohmann/json.hpp>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = gt::fuzz::write_input(data, size, "gestures.json");
  try {
    const gt::motion::GestureLibrary lib = gt::motion::load_gesture_library(path);
    nlohmann::json names = nlohmann::json::array();
    for (const auto& g : lib.gestures()) names.push_back(g.name);
    const nlohmann::json sec = {
        {"gestures", names}, {"minor_frames", 3}, {"hold_frames", 1}, {"timing", "minimum-jerk"}};
    const gt::motion::Sequence seq = gt::motion::parse_sequence(gt::json::Value(sec, "scene.json", "/sequence"), lib);
    for (int f = 1; f <= seq.frame_count(); ++f) (void)seq.pose(f - 0.5);
  } catch (const gt::InputError&) {
  }
  return 0;
}
