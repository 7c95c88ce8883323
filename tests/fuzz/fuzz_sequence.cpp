// libFuzzer target: the "sequence" section (motion::parse_sequence: gesture lists, minor/hold frames,
// timing, the "random" randomiser with count/seed/from) against the shipped gesture library, then the
// motion model at the first, middle and last frame. Anything but success or gt::InputError is a finding.
#include "common/json_reader.h"
#include "fuzz_input.h"
#include "motion/gesture_library.h"
#include "motion/sequence.h"

#include <algorithm>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const gt::motion::GestureLibrary lib =
      gt::motion::load_gesture_library(std::string(GT_SOURCE_DIR) + "/models/gestures.json");
  const nlohmann::json doc = nlohmann::json::parse(data, data + size, nullptr, false);
  if (doc.is_discarded()) return 0;
  try {
    const gt::json::Value v = gt::json::root(doc, "sequence.json");
    const gt::motion::Sequence s = gt::motion::parse_sequence(v, lib);
    const int n = s.frame_count();
    for (int f : {1, std::max(1, n / 2), n}) {
      (void)s.state(f);
      (void)s.pose(f + 0.5);
    }
  } catch (const gt::InputError&) {
  }
  return 0;
}
