// libFuzzer target: the EXR layer reader of `gesturetrace denoise` (formats::read_exr_header,
// formats::missing_denoise_channel, formats::read_exr_frame; the frames a render wrote with
// --denoise-features, pipeline/denoise_job.h), fed bytes as a frame file of a denoise folder: the
// header (size against the frame_mpixels limit, channels), every layer the denoiser reads (beauty,
// depth, normals, albedo, bone ids, variance, the half buffers, motion vectors, noisy) and the gt:*
// metadata. Anything but success or gt::InputError is a finding.
#include "formats/frame_reader.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = gt::fuzz::write_input(data, size, "frame.0001.exr");
  try {
    const gt::formats::ExrHeader header = gt::formats::read_exr_header(path);
    const bool complete = gt::formats::missing_denoise_channel(header).empty();
    (void)gt::formats::read_exr_frame(path, complete);
  } catch (const gt::InputError&) {
  }
  return 0;
}
