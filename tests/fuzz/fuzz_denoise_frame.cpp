// libFuzzer target: the EXR layer reader of `gesturetrace denoise` (formats::read_exr_header,
// formats::missing_denoise_channel, formats::read_exr_frame; the frames a render wrote with
// --denoise-features, pipeline/denoise_job.h), fed bytes as a frame file of a denoise folder: the
// header (size against the frame_mpixels limit, channels), every layer the denoiser reads (beauty,
// depth, normals, albedo, bone ids, variance, the half buffers, motion vectors, noisy) and the gt:*
// metadata. OpenEXR decompresses in the calling thread (OIIO exr_threads -1): its thread pool's task
// hand-offs were a third of this target's time, for frames of a few pixels, and made coverage depend on
// thread timing. Frames are limited to 65,536 pixels (256 x 256; --limit frame_mpixels takes whole megapixels):
// a header declaring up to the default 64 Mpixels (legal, its chunk table can point into a 2 KB file) made
// every layer read allocate and ASan poison up to 256 MB, most of this target's time; larger frames take
// the same refusal path as frames above the default. Anything but success or gt::InputError is a finding.
#include "common/input_policy.h"
#include "formats/frame_reader.h"
#include "fuzz_input.h"

#include <OpenImageIO/imageio.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const bool installed = [] {
    gt::InputPolicy p;
    p.limits.frame_pixels = 1 << 16;
    gt::set_policy(p);
    return OIIO::attribute("exr_threads", -1);
  }();
  (void)installed;
  const std::string& path = gt::fuzz::write_input(data, size, "frame.0001.exr");
  try {
    const gt::formats::ExrHeader header = gt::formats::read_exr_header(path);
    const bool complete = gt::formats::missing_denoise_channel(header).empty();
    (void)gt::formats::read_exr_frame(path, complete);
  } catch (const gt::InputError&) {
  }
  return 0;
}
