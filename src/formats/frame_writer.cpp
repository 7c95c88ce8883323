// EXR and PNG frame output through OpenImageIO (see frame_writer.h). EXR: premultiplied linear half
// RGBA, float Z, half N and albedo layers, native UINT bone ids. PNG: view transform, optional label
// burn-in (paper Fig. 1d), deterministic dither.
#include "formats/frame_writer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <ctime>
#include <limits>
#include <stdexcept>
#include <vector>

#include <Imath/half.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/parallel.h>
#include <unistd.h>

#include "common/input_error.h"
#include "formats/atomic_file.h"

namespace gt::formats {
namespace fs = std::filesystem;

std::string exr_compression_string(ExrCompression c) {
  switch (c) {
    case ExrCompression::kDwaa:
      return "dwaa:45";
    case ExrCompression::kNone:
      return "none";
    default:
      return "zip";
  }
}

void validate_exr_compression(const std::string& c, const std::string& file, const std::string& where) {
  for (const char* ok : {"zip", "zips", "piz", "none", "dwaa", "dwab"})
    if (c == ok) return;
  const auto colon = c.find(':');
  if (colon != std::string::npos) {
    const std::string base = c.substr(0, colon), level = c.substr(colon + 1);
    const bool digits = !level.empty() && level.size() <= 4 &&
                        std::all_of(level.begin(), level.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
    if ((base == "dwaa" || base == "dwab") && digits && std::stoi(level) >= 1) return;
  }
  throw InputError(
      file, where,
      "unknown EXR compression \"" + c + "\" (expected zip, zips, piz, none, dwaa[:level] or dwab[:level])");
}

namespace {

void check_film(const render::FrameBuffers& f, const fs::path& path) {
  const size_t n = static_cast<size_t>(std::max(f.width, 0)) * static_cast<size_t>(std::max(f.height, 0));
  if (f.width <= 0 || f.height <= 0 || f.rgba.size() != 4 * n || f.depth.size() != n || f.normal.size() != 3 * n ||
      f.albedo.size() != 3 * n || f.bone_id.size() != n || f.variance.size() != 3 * n || f.samples.size() != n ||
      (f.has_halves() &&
       (f.color_half[0].size() != 3 * n || f.color_half[1].size() != 3 * n || f.albedo_half[0].size() != 3 * n ||
        f.albedo_half[1].size() != 3 * n || f.normal_half[0].size() != 3 * n || f.normal_half[1].size() != 3 * n)) ||
      (!f.noisy.empty() && f.noisy.size() != 3 * n) || (!f.motion.empty() && f.motion.size() != 4 * n)) {
    throw std::runtime_error(path.string() + ": cannot write: frame buffers are empty or their sizes disagree with " +
                             std::to_string(f.width) + "x" + std::to_string(f.height));
  }
}

std::string utc_datetime() {
  // EXIF/TIFF DateTime format "YYYY:MM:DD HH:MM:SS", UTC.
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y:%m:%d %H:%M:%S", &tm);
  return buf;
}

Imath::M44f to_float(const Imath::M44d& m) {
  Imath::M44f r;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) r[i][j] = static_cast<float>(m[i][j]);
  return r;
}

void add_common_metadata(OIIO::ImageSpec& spec, const FrameMetadata& meta, bool deterministic) {
  spec.attribute("Software", meta.software);
  spec.attribute("gt:frame", meta.frame);
  spec.attribute("gt:gesture", meta.gesture);
  spec.attribute("gt:decoded_label", meta.decoded_label);
  spec.attribute("gt:spp", meta.spp);
  spec.attribute("gt:adaptive_threshold", meta.adaptive_threshold);
  if (meta.denoised) spec.attribute("gt:denoised", 1);
  if (meta.mean_spp >= 0.0) spec.attribute("gt:mean_spp", static_cast<float>(meta.mean_spp));
  // EXR has no 64-bit integer attribute; seeds that fit stay ints, larger ones are written as text.
  if (meta.seed <= static_cast<uint64_t>(std::numeric_limits<int>::max()))
    spec.attribute("gt:seed", static_cast<int>(meta.seed));
  else
    spec.attribute("gt:seed", std::to_string(meta.seed));
  // OIIO's EXR writer stamps the current time as DateTime unless the attribute is present; an empty
  // value makes it omit DateTime altogether (measured, OIIO 2.4.7). That is what makes deterministic
  // files byte-identical.
  spec.attribute("DateTime", deterministic ? std::string() : utc_datetime());
  if (!deterministic) {
    if (meta.render_seconds >= 0.0) spec.attribute("gt:render_seconds", static_cast<float>(meta.render_seconds));
  }
}

void store16(unsigned char* p, uint16_t v) { std::memcpy(p, &v, 2); }

// Writes spec + native data to `temp`, choosing the OIIO plugin by the final name's extension
// (the temporary name ends in ".tmp.<pid>").
void write_with_oiio(const fs::path& final_path, const fs::path& temp, const OIIO::ImageSpec& spec,
                     OIIO::TypeDesc data_type, const void* data) {
  auto out = OIIO::ImageOutput::create(final_path.string());
  if (!out) throw std::runtime_error("no OIIO writer for this extension: " + OIIO::geterror());
  if (!out->open(temp.string(), spec)) throw std::runtime_error(out->geterror());
  if (!out->write_image(data_type, data)) {
    const std::string err = out->geterror();
    out->close();
    throw std::runtime_error(err);
  }
  if (!out->close()) throw std::runtime_error(out->geterror());
}

}  // namespace

EncodedFrame encode_exr(const render::FrameBuffers& f, const FrameMetadata& meta, const ExrOptions& opt,
                        const fs::path& path) {
  check_film(f, path);
  validate_exr_compression(opt.compression);
  using OIIO::TypeDesc;
  std::vector<std::string> names = {"R",   "G",   "B",        "A",        "Z",        "N.X",
                                    "N.Y", "N.Z", "albedo.R", "albedo.G", "albedo.B", "boneid.id"};
  std::vector<TypeDesc> formats = {TypeDesc::HALF,  TypeDesc::HALF, TypeDesc::HALF, TypeDesc::HALF,
                                   TypeDesc::FLOAT, TypeDesc::HALF, TypeDesc::HALF, TypeDesc::HALF,
                                   TypeDesc::HALF,  TypeDesc::HALF, TypeDesc::HALF, TypeDesc::UINT};
  if (opt.noise_aovs) {
    names.insert(names.end(), {"variance.R", "variance.G", "variance.B", "samples.count"});
    formats.insert(formats.end(), {TypeDesc::FLOAT, TypeDesc::FLOAT, TypeDesc::FLOAT, TypeDesc::UINT});
  }
  // Denoiser layers (only when the buffers hold them, so default files do not change): the raw beauty
  // of a denoised frame, and the half buffers (frame_writer.h).
  const bool noisy = !f.noisy.empty(), halves = f.has_halves();
  const auto add_half_layer = [&](const std::array<const char*, 3>& three) {
    for (const char* c : three) {
      names.push_back(c);
      formats.push_back(TypeDesc::HALF);
    }
  };
  if (noisy) add_half_layer({"noisy.R", "noisy.G", "noisy.B"});
  if (halves)
    for (const auto& layer : kDenoiseLayers) add_half_layer(layer.channels);
  const bool motion = !f.motion.empty();
  if (motion)
    for (const char* c : kMotionChannels) {
      names.push_back(c);
      formats.push_back(TypeDesc::FLOAT);
    }
  OIIO::ImageSpec spec(f.width, f.height, static_cast<int>(names.size()), TypeDesc::HALF);
  spec.channelnames = names;
  spec.channelformats = formats;
  spec.alpha_channel = 3;
  spec.z_channel = 4;
  spec.attribute("compression", opt.compression);
  spec.attribute("oiio:ColorSpace", "Linear");
  add_common_metadata(spec, meta, opt.deterministic_metadata);
  const Imath::M44f w2c = to_float(meta.world_to_camera), w2n = to_float(meta.world_to_ndc);
  spec.attribute("worldToCamera", TypeDesc::TypeMatrix44, &w2c);
  spec.attribute("worldToNDC", TypeDesc::TypeMatrix44, &w2n);

  // Natively packed pixels: 4 half + 1 float + 6 half + 1 uint32 = 28 bytes (+ 3 float + 1 uint32 with the
  // noise AOVs). Written with TypeDesc::UNKNOWN so OIIO does no conversion (float into a UINT channel would
  // be normalised).
  const size_t kPixelBytes = 4 * 2 + 4 + 6 * 2 + 4 + (opt.noise_aovs ? 3 * 4 + 4 : 0) + (noisy ? 3 * 2 : 0) +
                             (halves ? kDenoiseLayers.size() * 3 * 2 : 0) + (motion ? 4 * 4 : 0);
  const size_t n = static_cast<size_t>(f.width) * static_cast<size_t>(f.height);
  EncodedFrame e;
  e.path = path;
  e.type = TypeDesc::UNKNOWN;
  std::vector<unsigned char>& packed = e.data;
  packed.resize(n * kPixelBytes);
  for (size_t i = 0; i < n; ++i) {
    unsigned char* p = packed.data() + i * kPixelBytes;
    const auto put_half = [&p](float v) {
      // Keep half channels finite: a firefly above 65504 would become +inf, NaN would poison
      // compositing filters and compare statistics.
      v = std::isnan(v) ? 0.0f : std::clamp(v, -65504.0f, 65504.0f);
      const Imath::half h(v);
      const uint16_t bits = h.bits();
      std::memcpy(p, &bits, 2);
      p += 2;
    };
    for (int c = 0; c < 4; ++c) put_half(f.rgba[4 * i + c]);
    float z = f.depth[i];
    if (!std::isfinite(z)) z = render::FrameBuffers::kBackgroundDepth;  // keep compare statistics finite
    std::memcpy(p, &z, 4);
    p += 4;
    for (int c = 0; c < 3; ++c) put_half(f.normal[3 * i + c]);
    for (int c = 0; c < 3; ++c) put_half(f.albedo[3 * i + c]);
    const uint32_t id = f.bone_id[i];
    std::memcpy(p, &id, 4);
    p += 4;
    if (opt.noise_aovs) {
      for (int c = 0; c < 3; ++c) {
        float v = f.variance[3 * i + c];
        if (!std::isfinite(v)) v = 0.0f;
        std::memcpy(p, &v, 4);
        p += 4;
      }
      const uint32_t count = f.samples[i];
      std::memcpy(p, &count, 4);
      p += 4;
    }
    if (noisy)
      for (int c = 0; c < 3; ++c) put_half(f.noisy[3 * i + c]);
    if (halves)
      for (const std::vector<float>* layer : {&f.color_half[0], &f.color_half[1], &f.albedo_half[0], &f.albedo_half[1],
                                              &f.normal_half[0], &f.normal_half[1]})
        for (int c = 0; c < 3; ++c) put_half((*layer)[3 * i + c]);
    if (motion)
      for (int c = 0; c < 4; ++c) {
        float v = f.motion[4 * i + c];
        if (!std::isfinite(v)) v = 0.0f;
        std::memcpy(p, &v, 4);
        p += 4;
      }
  }
  e.spec = std::move(spec);
  return e;
}

void write_exr(const render::FrameBuffers& f, const FrameMetadata& meta, const ExrOptions& opt, const fs::path& path) {
  encode_exr(f, meta, opt, path).write();
}

OIIO::ImageBuf png_display_image(const render::FrameBuffers& f, const FrameMetadata& meta, const PngOptions& opt) {
  const bool straight = opt.alpha == PngAlpha::kStraight;
  const int nch = straight ? 4 : 3;
  OIIO::ImageBuf img(OIIO::ImageSpec(f.width, f.height, nch, OIIO::TypeDesc::FLOAT));
  float* px = static_cast<float*>(img.localpixels());
  // Per-pixel work is independent; rows run in parallel (the pow/exp2 calls dominate PNG time).
  OIIO::parallel_for(0, f.height, [&](int y) {
    for (size_t i = static_cast<size_t>(y) * f.width, e = i + f.width; i < e; ++i) {
      const float* in = &f.rgba[4 * i];
      float a = std::isfinite(in[3]) ? std::clamp(in[3], 0.0f, 1.0f) : 0.0f;
      float lin[3], disp[3];
      if (straight) {
        // Un-premultiply so the view transform sees the surface colour, then re-premultiply the display
        // value so the label overlay composites correctly; quantisation un-premultiplies again.
        for (int c = 0; c < 3; ++c) lin[c] = a > 0.0f ? in[c] / a : 0.0f;
      } else {
        for (int c = 0; c < 3; ++c) lin[c] = in[c] + (1.0f - a) * opt.background[c];
        a = 1.0f;
      }
      apply_view_transform(opt.view, opt.exposure_stops, lin, disp);
      float* o = px + i * nch;
      for (int c = 0; c < 3; ++c) o[c] = disp[c] * a;
      if (straight) o[3] = a;
    }
  });
  if (opt.burn_label) burn_label(img, meta.decoded_label, opt.label_style);
  return img;
}

EncodedFrame encode_png(const render::FrameBuffers& f, const FrameMetadata& meta, const PngOptions& opt,
                        const fs::path& path) {
  check_film(f, path);
  if (opt.bits != 8 && opt.bits != 16)
    throw std::runtime_error(path.string() + ": cannot write: PNG bit depth must be 8 or 16, not " +
                             std::to_string(opt.bits));
  const OIIO::ImageBuf img = png_display_image(f, meta, opt);
  const int nch = img.spec().nchannels;
  const float* px = static_cast<const float*>(img.localpixels());
  const size_t n = static_cast<size_t>(f.width) * static_cast<size_t>(f.height);

  OIIO::ImageSpec spec(f.width, f.height, nch, opt.bits == 8 ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::UINT16);
  if (nch == 4) {
    spec.alpha_channel = 3;
    // Our data is already straight; without this OIIO's PNG writer would divide by alpha again.
    spec.attribute("oiio:UnassociatedAlpha", 1);
  }
  spec.attribute("oiio:ColorSpace", "sRGB");
  spec.attribute("png:compressionLevel", std::clamp(opt.compression_level, 0, 9));
  spec.attribute("gt:view_transform", view_transform_name(opt.view));
  spec.attribute("gt:exposure_stops", opt.exposure_stops);
  add_common_metadata(spec, meta, opt.deterministic_metadata);

  EncodedFrame e;
  e.path = path;
  e.type = opt.bits == 8 ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::UINT16;
  e.data.resize(n * nch * (opt.bits == 8 ? 1 : 2));
  uint8_t* data8 = e.data.data();
  OIIO::parallel_for(0, f.height, [&](int y) {
    for (int x = 0; x < f.width; ++x) {
      const size_t i = static_cast<size_t>(y) * f.width + x;
      const float* p = px + i * nch;
      const float a = nch == 4 ? p[3] : 1.0f;
      for (int c = 0; c < nch; ++c) {
        float v = p[c];
        if (c < 3 && nch == 4) v = a > 0.0f ? std::min(v / a, 1.0f) : 0.0f;  // straight alpha in the file
        if (opt.bits == 16)
          store16(data8 + 2 * (i * nch + c), quantize16(v));  // native byte order, as a uint16_t array
        else if (opt.dither == Dither::kHash && c < 3)
          data8[i * nch + c] = quantize8_dithered(v, x, y, c);
        else
          data8[i * nch + c] = quantize8(v);
      }
    }
  });
  e.spec = std::move(spec);
  return e;
}

void write_png(const render::FrameBuffers& f, const FrameMetadata& meta, const PngOptions& opt, const fs::path& path) {
  encode_png(f, meta, opt, path).write();
}

void EncodedFrame::write() const {
  write_file_atomically(path, [&](const fs::path& temp) { write_with_oiio(path, temp, spec, type, data.data()); });
}

FrameWriter::FrameWriter(fs::path folder, const std::string& name_pattern, OutputOptions options)
    : folder_(std::move(folder)), pattern_(name_pattern, extension_of(options.format)), options_(std::move(options)) {
  if (options_.format == ImageFormat::kExr) validate_exr_compression(options_.exr.compression);
  if (options_.format == ImageFormat::kPng) {
    if (options_.png.bits != 8 && options_.png.bits != 16)
      throw InputError("", "/output/bits", "PNG bit depth must be 8 or 16, not " + std::to_string(options_.png.bits));
    if (options_.png.burn_label) check_label_font(options_.png.label_style);
  }
  std::error_code ec;
  const auto cannot = [&](const std::string& why) {
    throw InputError("", "output folder", "cannot write " + folder_.string() + ": " + why);
  };
  if (fs::exists(folder_, ec) && !fs::is_directory(folder_, ec)) cannot("it exists and is not a folder");
  fs::create_directories(folder_, ec);
  if (ec) cannot(ec.message());
  // Probe: as root, permission bits say little; only creating a file proves the folder is writable.
  try {
    write_text_atomically(folder_ / ".gesturetrace-write-probe", "");
    fs::remove(folder_ / ".gesturetrace-write-probe", ec);
  } catch (const std::exception& e) {
    cannot(e.what());
  }
}

std::string FrameWriter::file_name(int frame) const { return pattern_.file_name(frame); }

fs::path FrameWriter::path_for(int frame) const { return folder_ / pattern_.file_name(frame); }

bool FrameWriter::exists(int frame) const {
  std::error_code ec;
  const fs::path p = path_for(frame);
  // Final names only ever appear by rename of a complete file, so existence means complete.
  return fs::is_regular_file(p, ec) && fs::file_size(p, ec) > 0;
}

EncodedFrame FrameWriter::encode(const render::FrameBuffers& film, const FrameMetadata& meta) const {
  const fs::path p = path_for(meta.frame);
  return options_.format == ImageFormat::kExr ? encode_exr(film, meta, options_.exr, p)
                                              : encode_png(film, meta, options_.png, p);
}

fs::path FrameWriter::write(const render::FrameBuffers& film, const FrameMetadata& meta) const {
  const EncodedFrame e = encode(film, meta);
  e.write();
  return e.path;
}

}  // namespace gt::formats
