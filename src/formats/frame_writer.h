// Writes one rendered frame (render::FrameBuffers) as a multi-layer EXR for compositing or as a
// view-transformed PNG for viewing, atomically (temp name, fsync, rename). EXR layout and metadata
// follow OpenEXR conventions so Nuke/Blender/OIIO read the layers; the README documents them.
#pragma once

#include <array>
#include <cstddef>  // before render/frame_buffers.h, which uses size_t without including it
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Imath/ImathMatrix.h>

#include "common/name_table.h"
#include "formats/frame_pattern.h"
#include "formats/label_overlay.h"
#include "formats/view_transform.h"
#include "render/frame_buffers.h"

namespace gt::formats {

enum class ImageFormat { kExr, kPng };
inline constexpr NameTable<ImageFormat, 2> kImageFormatNames{{{"exr", ImageFormat::kExr}, {"png", ImageFormat::kPng}}};
inline std::string extension_of(ImageFormat f) { return std::string(name_of(kImageFormatNames, f)); }

// The EXR compressions a scene names (ExrOptions takes any OpenEXR name): lossless zip, none, or lossy
// DWAA at level 45 (Blender's default), lossy only on R, G, B.
enum class ExrCompression { kZip, kDwaa, kNone };
inline constexpr NameTable<ExrCompression, 3> kExrCompressionNames{
    {{"zip", ExrCompression::kZip}, {"dwaa", ExrCompression::kDwaa}, {"none", ExrCompression::kNone}}};
// The OpenEXR compression string ExrOptions::compression takes: "zip", "dwaa:45", "none".
std::string exr_compression_string(ExrCompression c);

// What is known about the frame besides its pixels. Written as EXR attributes / PNG text chunks.
struct FrameMetadata {
  int frame = 0;
  std::string gesture;           // being rendered: "one -> two" while moving, "two" while held
  std::string decoded_label;     // decoder's current label ("" if none yet)
  Imath::M44d world_to_camera;   // Imath row-vector convention (p_cam = p_world * M), as OpenEXR's
  Imath::M44d world_to_ndc;      // worldToCamera / worldToNDC standard attributes expect
  int spp = 0;                   // maximum samples per pixel
  float adaptive_threshold = 0;  // 0: every pixel took spp samples
  double mean_spp = -1.0;        // samples actually taken per pixel on average; < 0 = unknown (not written)
  uint64_t seed = 0;
  double render_seconds = -1.0;  // wall-clock render time; < 0 = unknown (not written)
  std::string software = "gesturetrace";
  bool denoised = false;  // the beauty is denoised (attribute gt:denoised = 1; absent otherwise)
};

// The denoiser's EXR layers, in this order (written as half when FrameBuffers has half buffers; read by
// formats/frame_reader): colour, albedo and normal means over the even (A) and odd (B) sample indices.
struct DenoiseLayer {
  const char* name;
  std::array<const char*, 3> channels;
};
// Motion vectors (FrameBuffers::motion), float, when present.
inline constexpr std::array<const char*, 4> kMotionChannels{"motionPrev.X", "motionPrev.Y", "motionNext.X",
                                                            "motionNext.Y"};
inline constexpr std::array<DenoiseLayer, 6> kDenoiseLayers{{
    {"colorA", {"colorA.R", "colorA.G", "colorA.B"}},
    {"colorB", {"colorB.R", "colorB.G", "colorB.B"}},
    {"albedoA", {"albedoA.R", "albedoA.G", "albedoA.B"}},
    {"albedoB", {"albedoB.R", "albedoB.G", "albedoB.B"}},
    {"NA", {"NA.X", "NA.Y", "NA.Z"}},
    {"NB", {"NB.X", "NB.Y", "NB.Z"}},
}};

struct ExrOptions {
  // "zip" (default, lossless), "zips", "piz", "none", or lossy "dwaa[:level]" / "dwab[:level]" (e.g.
  // "dwaa:45"); DWA is lossy only on R,G,B; Z, N, albedo and ids stay lossless.
  std::string compression = "zip";
  // Omit wall-clock values (DateTime, render time) so identical pixels give byte-identical files.
  bool deterministic_metadata = false;
  // Also write variance.R/G/B (float) and samples.count (uint): the noise of each pixel, for noise-aware
  // comparisons and adaptive-sampling diagnostics. Off by default: noisy floats double the file size.
  bool noise_aovs = false;
};
// Validates an EXR compression name; throws InputError(file, where, ...) naming the accepted ones.
void validate_exr_compression(const std::string& compression, const std::string& file = "",
                              const std::string& where = "/output/compression");

enum class PngAlpha {
  kStraight,        // RGBA PNG with straight (un-premultiplied) alpha, as the PNG spec requires
  kOverBackground,  // RGB PNG: premultiplied colour composited over `background` (linear) before the view
};
enum class Dither { kNone, kHash };  // 8 bit only; kHash = deterministic +-1 LSB triangular noise

struct PngOptions {
  ViewTransform view = ViewTransform::kSrgb;
  float exposure_stops = 0.0f;
  int bits = 8;  // 8 or 16
  Dither dither = Dither::kHash;
  PngAlpha alpha = PngAlpha::kStraight;
  std::array<float, 3> background = {0.0f, 0.0f, 0.0f};  // linear Rec.709, for kOverBackground
  bool burn_label = true;                                // burn metadata.decoded_label into the image (paper Fig. 1d)
  LabelStyle label_style;
  bool deterministic_metadata = false;  // as ExrOptions
  // zlib level 0-9. 1 is the default: on noisy path-traced 1280x720 frames it gave the same size as
  // 6 (1.66 MB) in a third of the time (measured, see docs/output.md).
  int compression_level = 1;
};

// A frame ready to be written: its pixels packed in the file's own layout (EXR channels in their half, float
// and uint formats; PNG quantised and dithered) and its header. What is left, the file format's own encoding
// (zip, PNG deflate) and the atomic write, is write(): the render job runs it on a thread of its own, beside
// the next frame's render. The packed pixels are 28 bytes a pixel for the default EXR (4 for an 8-bit PNG),
// a fraction of the FrameBuffers they come from.
struct EncodedFrame {
  std::filesystem::path path;
  OIIO::ImageSpec spec;
  OIIO::TypeDesc type;  // of data (UNKNOWN: data is already in each channel's own format)
  std::vector<unsigned char> data;
  // Writes path atomically (temp name, fsync, rename); throws std::runtime_error with the path on failure.
  void write() const;
};

// encode_* check the film and pack it; write_* = encode_*(...).write().
EncodedFrame encode_exr(const render::FrameBuffers& film, const FrameMetadata& meta, const ExrOptions& options,
                        const std::filesystem::path& path);
EncodedFrame encode_png(const render::FrameBuffers& film, const FrameMetadata& meta, const PngOptions& options,
                        const std::filesystem::path& path);

// Free functions: write exactly `path` (atomically). Throw std::runtime_error with the path on failure.
void write_exr(const render::FrameBuffers& film, const FrameMetadata& meta, const ExrOptions& options,
               const std::filesystem::path& path);
void write_png(const render::FrameBuffers& film, const FrameMetadata& meta, const PngOptions& options,
               const std::filesystem::path& path);

// The display-referred image write_png would quantise (float, RGBA straight or RGB composited,
// label burnt in if enabled): exposed for tests and previews.
OIIO::ImageBuf png_display_image(const render::FrameBuffers& film, const FrameMetadata& meta,
                                 const PngOptions& options);

struct OutputOptions {
  ImageFormat format = ImageFormat::kExr;
  ExrOptions exr;
  PngOptions png;
};

// A frame folder: names frames from the pattern, creates the folder, writes frames.
class FrameWriter {
 public:
  // Creates folder if needed and checks it is writable (probe file): throws InputError("",
  // "output folder", "cannot write <folder>: <reason>") as one line otherwise. Validates the pattern
  // (InputError) and, for PNG with burn_label, the font (std::runtime_error).
  FrameWriter(std::filesystem::path folder, const std::string& name_pattern, OutputOptions options);

  std::filesystem::path path_for(int frame) const;  // folder / "counting.0017.exr"
  std::string file_name(int frame) const;           // "counting.0017.exr"
  bool exists(int frame) const;                     // for --skip-existing: a complete final file exists
  const std::filesystem::path& folder() const { return folder_; }
  const OutputOptions& options() const { return options_; }

  // The frame packed for path_for(meta.frame), to be written by EncodedFrame::write().
  EncodedFrame encode(const render::FrameBuffers& film, const FrameMetadata& meta) const;
  // Writes the frame to path_for(meta.frame) and returns that path: encode(film, meta).write().
  std::filesystem::path write(const render::FrameBuffers& film, const FrameMetadata& meta) const;

 private:
  std::filesystem::path folder_;
  FramePattern pattern_;
  OutputOptions options_;
};

}  // namespace gt::formats
