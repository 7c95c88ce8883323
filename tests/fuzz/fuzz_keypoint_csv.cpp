// libFuzzer target: the whole decode job (pipeline::run_decode_job, `gesturetrace decode`) over landmark
// CSVs in every layout, aimed at the 2-D keypoint-classifier layouts (42 values x0,y0..x20,y20, with or
// without a header and pass-through columns): the first input byte picks the options the command line
// would (static rows, --aspect, --up, --min-margin), the rest is the CSV. Every output row is formatted
// as `decode` without -o does, into standard output, whose buffer here discards what it is given: writing
// a scratch file through the atomic writer (temporary, fsync, rename; not input handling, tested in
// tests/formats) took half of this target's time. The shipped decoding library is loaded once (the
// decoding_library target fuzzes its loader): loading it per input took 88% of the time before that.
// Anything but success or gt::InputError is a finding.
#include "decode/decoding_library.h"
#include "fuzz_input.h"
#include "pipeline/decode_job.h"

#include <iostream>
#include <streambuf>

namespace {
// Accepts and drops everything (std::cout then never fails, as with a working terminal).
struct Discard : std::streambuf {
  int overflow(int c) override { return traits_type::not_eof(c); }
  std::streamsize xsputn(const char*, std::streamsize n) override { return n; }
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const char* kUp[] = {"", "+x", "-x", "+y", "-y", "+z", "-z", "none"};
  static const double kAspect[] = {1.0, 16.0 / 9.0, 0.75, 1e-6};
  static const gt::decode::DecodingLibrary library =
      gt::decode::load_decoding_library(std::string(GT_SOURCE_DIR) + "/models/decoding.json");
  static Discard discard;
  static std::streambuf* const previous = std::cout.rdbuf(&discard);  // once; libFuzzer reports on stderr
  (void)previous;
  gt::pipeline::DecodeRequest r;
  r.input = gt::fuzz::write_input(data + 1, size - 1, "input.csv");
  r.output.clear();  // standard output
  r.static_rows = data[0] & 1;
  r.aspect = kAspect[(data[0] >> 1) & 3];
  r.up = kUp[(data[0] >> 3) & 7];
  if (data[0] & 0x40) r.min_margin = 0.05;
  try {
    gt::pipeline::run_decode_job(r, library);
  } catch (const gt::InputError&) {
  }
  return 0;
}
