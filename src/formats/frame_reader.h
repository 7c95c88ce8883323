// Reads a frame written by formats/frame_writer (write_exr) back into render::FrameBuffers and its
// metadata: what `gesturetrace denoise FOLDER` filters. Bad files are InputErrors naming the file and
// the missing layer or what else is wrong (one line).
#pragma once

#include "formats/frame_writer.h"
#include "render/frame_buffers.h"

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace gt::formats {

struct ExrHeader {
  int width = 0, height = 0;
  std::vector<std::string> channels;
  bool has(const std::string& channel) const;
};

// Opens the file and reads its header only, and checks that every scanline is in the file (a truncated
// file fails here). Throws InputError(path, "", "cannot read EXR: ..." / "truncated EXR: ..." / a frame
// over the frame_mpixels limit).
ExrHeader read_exr_header(const std::filesystem::path& path);

// The first channel the denoiser needs that the header lacks ("" if none): R, G, B, A, Z, N.*,
// albedo.*, boneid.id and every kDenoiseLayers channel.
std::string missing_denoise_channel(const ExrHeader& header);

struct ReadFrame {
  render::FrameBuffers film;  // rgba, depth, normal, albedo, bone_id, the half buffers when present;
                              // variance and samples when written, else zero
  FrameMetadata meta;
};

// The float layers are read in row strips of all their channels, at most this many floats at a time
// (fewer channels per pass when one row of them would pass it).
inline constexpr size_t kFrameReadBudgetFloats = (size_t{32} << 20) / sizeof(float);

// Reads the whole frame. require_denoise_layers: throw InputError(path, "layer <name>", "missing ...")
// when a channel of missing_denoise_channel is absent. budget_floats: for tests of the strip logic.
ReadFrame read_exr_frame(const std::filesystem::path& path, bool require_denoise_layers,
                         size_t budget_floats = kFrameReadBudgetFloats);

}  // namespace gt::formats
