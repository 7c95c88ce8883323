// libFuzzer target: the landmark CSV reader (decode::LandmarkCsvReader, both layouts) streaming into
// the decoder with the shipped models/decoding.json, as `gesturetrace decode` runs. Anything but
// success or gt::InputError (file, line N, what) is a finding, including NaN reaching the decoder.
#include "decode/landmark_csv.h"
#include "decode/stream_decoder.h"
#include "fuzz_input.h"

#include <sstream>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const gt::decode::DecodingLibrary lib =
      gt::decode::load_decoding_library(std::string(GT_SOURCE_DIR) + "/models/decoding.json");
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    gt::decode::LandmarkCsvReader reader(in, "input.csv");
    gt::decode::StreamDecoder decoder(lib);
    gt::decode::LandmarkRow row;
    int rows = 0;
    while (reader.next(row) && ++rows < 10000) {
      (void)decoder.observe(row.points);
      (void)gt::decode::decode_snapshot(lib, row.points);
    }
  } catch (const gt::InputError&) {
  }
  return 0;
}
