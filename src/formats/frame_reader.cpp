// EXR frames back into FrameBuffers (formats/frame_reader.h) through OIIO: the float layers in one pass of
// row strips (channel groups only for hostile widths), the bone ids in a second.
#include "formats/frame_reader.h"

#include "common/input_error.h"
#include "common/input_policy.h"
#include "common/printable.h"

#include <OpenEXR/openexr.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <map>
#include <memory>
#include <set>

namespace gt::formats {
namespace fs = std::filesystem;

namespace {

// The header and chunk table, read with the OpenEXR core API (hardened against hostile files) before
// OpenImageIO sees the file: the data window against the frame_mpixels limit (issue 18; OpenImageIO's
// reader allocates the line offset table of any declared height first: the denoise_frame fuzz target
// found 1.6 GB and 7 CPU seconds for a 379-byte file), then every chunk of pixels inside the file (each
// chunk's offset + size checked against the file's size), so a frame cut short by a crashed copy fails in
// the check pass of `denoise`, before any output exists, not halfway through the folder.
// (Imf::InputFile::isComplete() was tried first: it only checks that the offsets are non-zero, and a file
// cut after its offset table passes it.)
void silent(exr_const_context_t, exr_result_t, const char*) {}

// The size of an attribute value of a fixed-size OpenEXR type, -1 for the others (string, chlist, preview,
// vectors, opaque types). OpenEXR's C++ reader reads such a value as its type's size whatever size the
// attribute declares, and then goes on from there; the core API skips the declared size. A header on
// which the two disagree reads as two different headers (the denoise_frame fuzz target found one whose
// second reading declared a 1.9 GB string), so the sizes must match.
int fixed_attribute_size(const std::string& type) {
  static const std::map<std::string, int> sizes = {
      {"box2i", 16},  {"box2f", 16},         {"chromaticities", 32}, {"compression", 1}, {"double", 8},
      {"envmap", 1},  {"float", 4},          {"int", 4},             {"keycode", 28},    {"lineOrder", 1},
      {"m33f", 36},   {"m33d", 72},          {"m44f", 64},           {"m44d", 128},      {"rational", 8},
      {"tiledesc", 9}, {"timecode", 8},      {"v2i", 8},             {"v2f", 8},         {"v2d", 16},
      {"v3i", 12},    {"v3f", 12},           {"v3d", 24},            {"deepImageState", 1}};
  const auto it = sizes.find(type);
  return it == sizes.end() ? -1 : it->second;
}

// Bytes of a channel list as OpenEXR's C++ reader parses it: entries of a name, its NUL and 16 bytes, up
// to and including an empty name; npos if it runs past the value.
size_t chlist_length(const std::string& v) {
  size_t p = 0;
  for (;;) {
    const size_t end = v.find('\0', p);
    if (end == std::string::npos) return std::string::npos;
    if (end == p) return p + 1;  // the empty name ends the list
    p = end + 1 + 16;
    if (p > v.size()) return std::string::npos;
  }
}

// Every header attribute's declared size fits in the file. OpenEXR 3.1's core reader allocates an
// attribute's declared size before reading it (the denoise_frame fuzz target found a 2 KB file whose
// "Software" string declared 1.7 GB: 2 GB of RSS under ASan), so the attribute list (name, type, int32
// size, value; an empty name ends a header; a multi-part file ends its headers with an empty one) is walked
// here first, seeking over each value.
void check_header_sizes(const fs::path& path, uint64_t size) {
  std::ifstream in(path, std::ios::binary);
  const auto fail = [&](const std::string& what) { throw InputError(path.string(), "", "not an EXR frame: " + what); };
  unsigned char head[8];
  if (!in.read(reinterpret_cast<char*>(head), 8) || head[0] != 0x76 || head[1] != 0x2f || head[2] != 0x31 ||
      head[3] != 0x01)
    fail("no OpenEXR magic number");
  const bool multipart = (head[5] & 0x10) != 0;  // version flags, bit 12
  const auto read_string = [&](std::string& out) {
    out.clear();
    char c = 0;
    while (in.get(c) && c != 0) {
      if (out.size() >= 255) fail("header name longer than 255 bytes");
      out.push_back(c);
    }
    if (!in) fail("header cut short");
  };
  for (;;) {
    std::string name, type;
    int attributes = 0;
    std::set<std::string> seen;
    for (;;) {
      read_string(name);
      if (name.empty()) break;
      read_string(type);
      unsigned char b[4];
      if (!in.read(reinterpret_cast<char*>(b), 4)) fail("header cut short");
      const int32_t n =
          static_cast<int32_t>(uint32_t{b[0]} | uint32_t{b[1]} << 8 | uint32_t{b[2]} << 16 | uint32_t{b[3]} << 24);
      const uint64_t at = static_cast<uint64_t>(in.tellg());
      if (n < 0 || static_cast<uint64_t>(n) > size - std::min(size, at))
        fail("header attribute '" + printable(name) + "' declares " + std::to_string(n) + " bytes, more than the " +
             std::to_string(size) + "-byte file holds");
      if (!seen.insert(name).second) fail("header attribute '" + printable(name) + "' appears twice");
      if (const int expected = fixed_attribute_size(type); expected >= 0 && n != expected)
        fail("header attribute '" + printable(name) + "' of type " + printable(type) + " declares " +
             std::to_string(n) + " bytes, not " + std::to_string(expected));
      if (type == "chlist") {
        // OpenEXR's C++ reader parses a channel list up to its empty name, not by its declared size.
        std::string value(static_cast<size_t>(n), '\0');
        if (!in.read(value.data(), n)) fail("header cut short");
        if (chlist_length(value) != value.size())
          fail("header attribute '" + printable(name) + "': its channel list does not end at its declared " +
               std::to_string(n) + " bytes");
      } else {
        in.seekg(n, std::ios::cur);
      }
      ++attributes;
    }
    if (!multipart || attributes == 0) return;
  }
}

// What the OpenEXR core API read from the header, for the check against OpenImageIO's reading of it.
struct CoreHeader {
  int64_t x = 0, y = 0, width = 0, height = 0;
  int channels = 0;
};

CoreHeader check_complete(const fs::path& path) {
  std::error_code ec;
  const uint64_t size = fs::file_size(path, ec);
  if (ec) throw InputError(path.string(), "", "cannot read EXR: " + ec.message());
  check_header_sizes(path, size);
  exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
  init.error_handler_fn = &silent;  // the default handler prints to stderr: errors are ours to report
  exr_context_t ctx = nullptr;
  const exr_result_t started = exr_start_read(&ctx, path.c_str(), &init);
  struct Finish {
    exr_context_t* c;
    ~Finish() { exr_finish(c); }
  } finish{&ctx};
  if (ec || started != EXR_ERR_SUCCESS)
    throw InputError(path.string(), "", std::string("cannot read EXR: ") + exr_get_default_error_message(started));
  exr_storage_t storage = EXR_STORAGE_LAST_TYPE;
  int lines = 0;
  exr_attr_box2i_t dw{};
  if (exr_get_storage(ctx, 0, &storage) != EXR_ERR_SUCCESS || storage != EXR_STORAGE_SCANLINE ||
      exr_get_scanlines_per_chunk(ctx, 0, &lines) != EXR_ERR_SUCCESS || lines < 1 ||
      exr_get_data_window(ctx, 0, &dw) != EXR_ERR_SUCCESS)
    throw InputError(path.string(), "", "not a scanline EXR frame (gesturetrace writes scanline frames)");
  const int64_t w = int64_t{dw.max.x} - dw.min.x + 1, h = int64_t{dw.max.y} - dw.min.y + 1;
  if (w < 1 || h < 1) throw InputError(path.string(), "", "EXR frame with an empty data window");
  check_limit(path.string(), "", "frame_mpixels", w * h,
              "frame of " + std::to_string(w) + "x" + std::to_string(h) + " pixels");
  // OpenImageIO decodes a whole chunk of scanlines with every channel, as float, whatever rows and
  // channels are asked for: a legal 2-million-pixel-wide header in DWAA chunks of 32 rows made it
  // allocate 3.3 GB (the denoise_frame fuzz target).
  const exr_attr_chlist_t* channels = nullptr;
  if (exr_get_channels(ctx, 0, &channels) != EXR_ERR_SUCCESS || channels == nullptr || channels->num_channels < 1)
    throw InputError(path.string(), "", "EXR frame without channels");
  const int64_t rows = std::min<int64_t>(lines, h);
  check_limit(path.string(), "", "frame_chunk_mb", rows * w * channels->num_channels * 4,
              "a chunk of " + std::to_string(rows) + " scanlines x " + std::to_string(w) + " pixels x " +
                  std::to_string(channels->num_channels) + " channels");
  for (int64_t y = dw.min.y; y <= dw.max.y; y += lines) {
    exr_chunk_info_t c{};
    if (exr_read_scanline_chunk_info(ctx, 0, static_cast<int>(y), &c) != EXR_ERR_SUCCESS || c.data_offset > size ||
        c.packed_size > size - c.data_offset)
      throw InputError(path.string(), "",
                       "truncated EXR: the pixels of scanline " + std::to_string(y) + " are not in the file");
  }
  return CoreHeader{dw.min.x, dw.min.y, w, h, channels->num_channels};
}

std::unique_ptr<OIIO::ImageInput> open_exr(const fs::path& path) {
  const CoreHeader core = check_complete(path);  // header, size limits and chunk table first
  auto in = OIIO::ImageInput::open(path.string());
  // OpenImageIO's messages name the file; the error's file part already does.
  if (!in) throw InputError(path.string(), "", "cannot read EXR: " + without_name(OIIO::geterror(), path.string()));
  if (std::string(in->format_name()) != "openexr") throw InputError(path.string(), "", "not an OpenEXR file");
  // OpenImageIO reads the header with OpenEXR's C++ library, which can read it otherwise than the core
  // API did (a header with two dataWindow attributes: the fuzz target's 2162694x4 frame passed the
  // checks above as a small one). The checks hold only for the header they read.
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.x != core.x || spec.y != core.y || spec.width != core.width || spec.height != core.height ||
      spec.nchannels != core.channels)
    throw InputError(path.string(), "",
                     "ambiguous EXR header: it reads as " + std::to_string(core.width) + "x" +
                         std::to_string(core.height) + " pixels, " + std::to_string(core.channels) + " channels and as " +
                         std::to_string(spec.width) + "x" + std::to_string(spec.height) + " pixels, " +
                         std::to_string(spec.nchannels) + " channels");
  return in;
}

const char* const kBase[] = {"R",   "G",   "B",        "A",        "Z",        "N.X",
                             "N.Y", "N.Z", "albedo.R", "albedo.G", "albedo.B", "boneid.id"};

}  // namespace

bool ExrHeader::has(const std::string& c) const {
  return std::find(channels.begin(), channels.end(), c) != channels.end();
}

ExrHeader read_exr_header(const fs::path& path) {
  auto in = open_exr(path);
  const OIIO::ImageSpec& spec = in->spec();
  ExrHeader h;
  h.width = spec.width;
  h.height = spec.height;
  h.channels = spec.channelnames;
  return h;
}

std::string missing_denoise_channel(const ExrHeader& h) {
  for (const char* c : kBase)
    if (!h.has(c)) return c;
  for (const DenoiseLayer& layer : kDenoiseLayers)
    for (const char* c : layer.channels)
      if (!h.has(c)) return c;
  return "";
}

ReadFrame read_exr_frame(const fs::path& path, bool require_denoise_layers, size_t budget_floats) {
  auto in = open_exr(path);
  const OIIO::ImageSpec spec = in->spec();
  ExrHeader header;
  header.width = spec.width;
  header.height = spec.height;
  header.channels = spec.channelnames;
  const std::string missing = missing_denoise_channel(header);
  if (!missing.empty()) {
    const bool base = std::find_if(std::begin(kBase), std::end(kBase), [&](const char* c) { return missing == c; }) !=
                      std::end(kBase);
    if (base || require_denoise_layers)
      throw InputError(path.string(), "layer " + missing.substr(0, missing.find('.')),
                       "missing channel " + missing +
                           (base ? "" : " (render with --denoise-features or output.denoise_features: true)"));
  }
  ReadFrame r;
  render::FrameBuffers& f = r.film;
  f.resize(spec.width, spec.height);
  const size_t n = static_cast<size_t>(spec.width) * spec.height;
  const auto channel_index = [&](const std::string& name) {
    return static_cast<int>(std::find(spec.channelnames.begin(), spec.channelnames.end(), name) -
                            spec.channelnames.begin());
  };
  // Every float layer goes through one pass over the file: strips of scanlines with all channels, each
  // scattered to its buffers. Reading channel by channel made OpenEXR decompress every chunk once per
  // channel (38 times for a frame with the denoiser's layers: 20 s of zlib for one 1920x1080 frame).
  struct Target {
    int channel;
    std::vector<float>* dst;
    int stride, offset;
  };
  std::vector<Target> targets;
  const auto want = [&](const std::string& name, std::vector<float>& dst, int stride, int offset) {
    targets.push_back({channel_index(name), &dst, stride, offset});
  };
  const char* rgba[] = {"R", "G", "B", "A"};
  for (int c = 0; c < 4; ++c) want(rgba[c], f.rgba, 4, c);
  want("Z", f.depth, 1, 0);
  const char* xyz[] = {"X", "Y", "Z"};
  const char* rgb[] = {"R", "G", "B"};
  for (int c = 0; c < 3; ++c) {
    want(std::string("N.") + xyz[c], f.normal, 3, c);
    want(std::string("albedo.") + rgb[c], f.albedo, 3, c);
  }
  if (header.has("variance.R"))
    for (int c = 0; c < 3; ++c) want(std::string("variance.") + rgb[c], f.variance, 3, c);
  if (missing.empty()) {
    f.resize_halves();
    std::vector<float>* dst[] = {&f.color_half[0],  &f.color_half[1],  &f.albedo_half[0],
                                 &f.albedo_half[1], &f.normal_half[0], &f.normal_half[1]};
    for (size_t l = 0; l < kDenoiseLayers.size(); ++l)
      for (int c = 0; c < 3; ++c) want(kDenoiseLayers[l].channels[c], *dst[l], 3, c);
  }
  if (header.has(kMotionChannels[0])) {
    f.motion.assign(4 * n, 0.0f);
    for (int c = 0; c < 4; ++c) want(kMotionChannels[c], f.motion, 4, c);
  }
  if (header.has("noisy.R")) {
    f.noisy.assign(3 * n, 0.0f);
    for (int c = 0; c < 3; ++c) want(std::string("noisy.") + rgb[c], f.noisy, 3, c);
  }
  {
    // Only the channel range the targets span, in strips of at most 64 rows (whole ZIP chunks of 16) and
    // budget_floats (32 MB). A legal header can declare a very wide frame or many channels: when a row of
    // the whole range would pass that, the range is read in groups of channels (each a pass of its own),
    // as few rows at a time as the budget needs, down to one row of one channel.
    int c0 = spec.nchannels, c1 = 0;
    for (const Target& t : targets) c0 = std::min(c0, t.channel), c1 = std::max(c1, t.channel + 1);
    const size_t w = static_cast<size_t>(spec.width), budget = std::max<size_t>(budget_floats, 1);
    const int group = static_cast<int>(std::clamp<size_t>(budget / w, 1, static_cast<size_t>(std::max(c1 - c0, 1))));
    const int strip_rows = static_cast<int>(std::clamp<size_t>(budget / (w * group), 1, 64));
    std::vector<float> strip(static_cast<size_t>(strip_rows) * w * group);
    for (int g0 = c0; g0 < c1; g0 += group) {
      const int g1 = std::min(c1, g0 + group), nch = g1 - g0;
      for (int y0 = 0; y0 < spec.height; y0 += strip_rows) {
        const int y1 = std::min(spec.height, y0 + strip_rows);
        if (!in->read_scanlines(0, 0, spec.y + y0, spec.y + y1, 0, g0, g1, OIIO::TypeDesc::FLOAT, strip.data()))
          throw InputError(path.string(), "scanlines " + std::to_string(y0) + "-" + std::to_string(y1 - 1),
                           "cannot read: " + without_name(in->geterror(), path.string()));
        const size_t first = static_cast<size_t>(y0) * w, count = static_cast<size_t>(y1 - y0) * w;
        for (const Target& t : targets) {
          if (t.channel < g0 || t.channel >= g1) continue;
          float* d = t.dst->data() + first * t.stride + t.offset;
          const float* src = strip.data() + (t.channel - g0);
          for (size_t i = 0; i < count; ++i) d[i * t.stride] = src[i * nch];
        }
      }
    }
  }
  {  // The ids as integers (a float read would normalise them): their own pass.
    const int c = channel_index("boneid.id");
    if (!in->read_image(0, 0, c, c + 1, OIIO::TypeDesc::UINT32, f.bone_id.data()))
      throw InputError(path.string(), "layer boneid", "cannot read: " + without_name(in->geterror(), path.string()));
  }
  FrameMetadata& m = r.meta;
  m.frame = spec.get_int_attribute("gt:frame", 0);
  m.gesture = spec.get_string_attribute("gt:gesture");
  m.decoded_label = spec.get_string_attribute("gt:decoded_label");
  m.spp = spec.get_int_attribute("gt:spp", 0);
  m.denoised = spec.get_int_attribute("gt:denoised", 0) != 0;
  m.adaptive_threshold = spec.get_float_attribute("gt:adaptive_threshold", 0.0f);
  m.mean_spp = spec.get_float_attribute("gt:mean_spp", -1.0f);
  m.seed = static_cast<uint64_t>(std::max(0, spec.get_int_attribute("gt:seed", 0)));
  Imath::M44f w2c, w2n;
  if (spec.getattribute("worldToCamera", OIIO::TypeDesc::TypeMatrix44, &w2c))
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) m.world_to_camera[i][j] = w2c[i][j];
  if (spec.getattribute("worldToNDC", OIIO::TypeDesc::TypeMatrix44, &w2n))
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) m.world_to_ndc[i][j] = w2n[i][j];
  in->close();
  return r;
}

}  // namespace gt::formats
