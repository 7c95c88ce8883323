// libFuzzer target: the decoding library loader (decode::parse_decoding_library, paper sections 4-5)
// from the file path, as the decode command reads it; a library that loads then decodes one fixed
// hand (every gesture's best fit runs). Anything but success or gt::InputError is a finding.
#include "decode/decoding_library.h"
#include "decode/stream_decoder.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = gt::fuzz::write_input(data, size, "decoding.json");
  try {
    const gt::decode::DecodingLibrary lib = gt::decode::load_decoding_library(path);
    gt::decode::Landmarks hand;  // a flat open hand, fingers along +y (units: palm-sized)
    for (int i = 0; i < gt::decode::kLandmarks; ++i) {
      const int finger = i == 0 ? 2 : (i - 1) / 4, k = i == 0 ? -1 : (i - 1) % 4;
      hand[i] = Imath::V3d(0.02 * (finger - 2), 0.09 + 0.025 * k, 0.001 * i);
    }
    hand[0] = Imath::V3d(0, 0, 0);
    (void)gt::decode::decode_snapshot(lib, hand);
  } catch (const gt::InputError&) {
  }
  return 0;
}
