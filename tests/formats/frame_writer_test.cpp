// Frame output: EXR round trip (names, per-channel types, exact ids, finite depth, metadata),
// byte identity of deterministic writes, read back by formats::read_exr_frame in any strip shape, PNG view-transform values at 0, 0.18, 1 and 4.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <unistd.h>

#include <OpenImageIO/imageio.h>

#include "formats/frame_reader.h"
#include "formats/frame_writer.h"

namespace fs = std::filesystem;
using namespace gt::formats;
using gt::render::FrameBuffers;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(GT_BINARY_DIR) / "test-tmp" / ("writer-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A film with distinct values per pixel: left half background, right half "hand".
FrameBuffers test_film(int w = 40, int h = 24) {
  FrameBuffers f;
  f.resize(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      const bool hit = x >= w / 2;
      for (int c = 0; c < 3; ++c) f.rgba[4 * i + c] = 0.01f * (x + 2 * y + 7 * c);
      f.rgba[4 * i + 3] = hit ? 1.0f : 0.25f;
      if (hit) {
        f.depth[i] = 0.3f + 0.001f * x;
        f.normal[3 * i + 0] = 0.6f;
        f.normal[3 * i + 2] = 0.8f;
        for (int c = 0; c < 3; ++c) f.albedo[3 * i + c] = 0.2f * (c + 1);
        f.bone_id[i] = 1 + static_cast<uint32_t>((x + y) % 26);  // 1..26, as 1 + WebXR index
      }
      for (int c = 0; c < 3; ++c) f.variance[3 * i + c] = 1e-7f * static_cast<float>(1 + x + 40 * y + c);
      f.samples[i] = 16 + static_cast<uint32_t>((3 * x + y) % 49);
    }
  f.bone_id[0] = 7;
  return f;
}

FrameMetadata test_meta() {
  FrameMetadata m;
  m.frame = 17;
  m.gesture = "one -> two";
  m.decoded_label = "one";
  m.world_to_camera = Imath::M44d().setTranslation(Imath::V3d(0, -0.12, -0.45));
  m.world_to_ndc = Imath::M44d(1, 0, 0, 0, 0, 2, 0, 0, 0, 0, 3, 1, 0.5, 0, 0, 1);
  m.spp = 64;
  m.seed = 1;
  m.render_seconds = 3.25;
  m.software = "gesturetrace 0.1.0";
  return m;
}

}  // namespace

TEST(FrameWriter, ExrRoundTripChannelsTypesIdsDepthMetadata) {
  const fs::path d = fresh_dir("exr");
  const FrameBuffers f = test_film();
  const fs::path p = d / "t.0017.exr";
  ExrOptions opt;
  opt.noise_aovs = true;
  write_exr(f, test_meta(), opt, p);

  auto in = OIIO::ImageInput::open(p.string());
  ASSERT_TRUE(in) << OIIO::geterror();
  const OIIO::ImageSpec& s = in->spec();
  ASSERT_EQ(s.nchannels, 16);
  const std::map<std::string, OIIO::TypeDesc> expected = {
      {"R", OIIO::TypeDesc::HALF},           {"G", OIIO::TypeDesc::HALF},
      {"B", OIIO::TypeDesc::HALF},           {"A", OIIO::TypeDesc::HALF},
      {"Z", OIIO::TypeDesc::FLOAT},          {"N.X", OIIO::TypeDesc::HALF},
      {"N.Y", OIIO::TypeDesc::HALF},         {"N.Z", OIIO::TypeDesc::HALF},
      {"albedo.R", OIIO::TypeDesc::HALF},    {"albedo.G", OIIO::TypeDesc::HALF},
      {"albedo.B", OIIO::TypeDesc::HALF},    {"boneid.id", OIIO::TypeDesc::UINT},
      {"variance.R", OIIO::TypeDesc::FLOAT}, {"variance.G", OIIO::TypeDesc::FLOAT},
      {"variance.B", OIIO::TypeDesc::FLOAT}, {"samples.count", OIIO::TypeDesc::UINT}};
  for (const auto& [name, type] : expected) {
    const int c = s.channelindex(name);
    ASSERT_GE(c, 0) << name;
    EXPECT_EQ(s.channelformat(c), type) << name;
  }
  EXPECT_EQ(s.alpha_channel, s.channelindex("A"));
  EXPECT_EQ(s.z_channel, s.channelindex("Z"));
  EXPECT_EQ(s.get_string_attribute("compression"), "zip");

  const size_t n = static_cast<size_t>(f.width) * f.height;
  const auto read_channel = [&](const std::string& name, OIIO::TypeDesc type, void* out) {
    const int c = s.channelindex(name);
    ASSERT_TRUE(in->read_image(0, 0, c, c + 1, type, out)) << in->geterror();
  };
  std::vector<uint32_t> ids(n);
  read_channel("boneid.id", OIIO::TypeDesc::UINT, ids.data());
  EXPECT_EQ(ids, f.bone_id) << "ids must be exact (not normalised)";
  std::vector<uint32_t> counts(n);
  read_channel("samples.count", OIIO::TypeDesc::UINT, counts.data());
  EXPECT_EQ(counts, f.samples) << "sample counts must be exact";
  for (int c = 0; c < 3; ++c) {
    std::vector<float> var(n);
    read_channel(std::string("variance.") + "RGB"[c], OIIO::TypeDesc::FLOAT, var.data());
    for (size_t i = 0; i < n; ++i) ASSERT_EQ(var[i], f.variance[3 * i + c]) << "variance is full float";
  }

  std::vector<float> z(n), r(n), a(n), nz(n);
  read_channel("Z", OIIO::TypeDesc::FLOAT, z.data());
  read_channel("R", OIIO::TypeDesc::FLOAT, r.data());
  read_channel("A", OIIO::TypeDesc::FLOAT, a.data());
  read_channel("N.Z", OIIO::TypeDesc::FLOAT, nz.data());
  for (size_t i = 0; i < n; ++i) {
    EXPECT_TRUE(std::isfinite(z[i]));
    EXPECT_EQ(z[i], f.depth[i]) << "depth is float: exact";
    EXPECT_NEAR(r[i], f.rgba[4 * i], 1e-3 * std::max(1.0f, f.rgba[4 * i])) << "half precision";
    EXPECT_EQ(a[i], f.rgba[4 * i + 3]);
    EXPECT_NEAR(nz[i], f.normal[3 * i + 2], 1e-3);
  }

  EXPECT_EQ(s.get_int_attribute("gt:frame"), 17);
  EXPECT_EQ(s.get_string_attribute("gt:gesture"), "one -> two");
  EXPECT_EQ(s.get_string_attribute("gt:decoded_label"), "one");
  EXPECT_EQ(s.get_int_attribute("gt:spp"), 64);
  EXPECT_EQ(s.get_float_attribute("gt:adaptive_threshold", -1.0f), 0.0f);
  EXPECT_EQ(s.get_float_attribute("gt:mean_spp", -1.0f), -1.0f) << "unknown mean spp is not written";
  EXPECT_EQ(s.get_int_attribute("gt:seed"), 1);
  EXPECT_EQ(s.get_string_attribute("Software"), "gesturetrace 0.1.0");
  EXPECT_NEAR(s.get_float_attribute("gt:render_seconds"), 3.25f, 1e-6);
  EXPECT_FALSE(s.get_string_attribute("DateTime").empty());
  const OIIO::ParamValue* w2c = s.find_attribute("worldToCamera", OIIO::TypeDesc::TypeMatrix44);
  const OIIO::ParamValue* w2n = s.find_attribute("worldToNDC", OIIO::TypeDesc::TypeMatrix44);
  ASSERT_TRUE(w2c && w2n);
  const float* m = static_cast<const float*>(w2c->data());
  EXPECT_FLOAT_EQ(m[13], -0.12f);  // row-major [3][1]: translation y
  EXPECT_FLOAT_EQ(m[14], -0.45f);
  EXPECT_FLOAT_EQ(static_cast<const float*>(w2n->data())[11], 1.0f);
  EXPECT_FALSE(fs::exists(d / (".t.0017.exr.tmp." + std::to_string(::getpid()))));
}

// formats::read_exr_frame reads the float layers in strips of rows; a budget too small for one row of
// all channels splits them into groups of channels, down to one row of one channel (hostile wide
// headers). Every shape gives the buffers the one-pass read gives.
TEST(FrameWriter, ExrReadBackIsTheSameInEveryStripShape) {
  const fs::path d = fresh_dir("strips");
  const int w = 40, h = 24;
  ExrOptions opt;
  opt.noise_aovs = true;
  write_exr(test_film(w, h), test_meta(), opt, d / "f.exr");
  const FrameBuffers whole = read_exr_frame(d / "f.exr", false).film;
  ASSERT_EQ(whole.width, w);
  EXPECT_GT(whole.variance[3 * 100 + 1], 0.0f);  // the variance layer was read
  // 2 channels a row, 1 row; 3 channels x 5 rows; one channel x 1 row; all channels x 7 rows.
  for (const size_t budget : {size_t{2} * w, size_t{3} * w * 5, size_t{1}, size_t{11} * w * 7}) {
    const FrameBuffers f = read_exr_frame(d / "f.exr", false, budget).film;
    EXPECT_EQ(f.rgba, whole.rgba) << budget;
    EXPECT_EQ(f.depth, whole.depth) << budget;
    EXPECT_EQ(f.normal, whole.normal) << budget;
    EXPECT_EQ(f.albedo, whole.albedo) << budget;
    EXPECT_EQ(f.variance, whole.variance) << budget;
    EXPECT_EQ(f.bone_id, whole.bone_id) << budget;
  }
}

TEST(FrameWriter, NoiseAovsAreOptIn) {
  const fs::path d = fresh_dir("noise");
  write_exr(test_film(), test_meta(), ExrOptions{}, d / "plain.exr");
  auto in = OIIO::ImageInput::open((d / "plain.exr").string());
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().nchannels, 12);
  EXPECT_LT(in->spec().channelindex("variance.R"), 0);
  EXPECT_LT(in->spec().channelindex("samples.count"), 0);
  EXPECT_GE(in->spec().channelindex("boneid.id"), 0);
}

TEST(FrameWriter, DeterministicExrIsByteIdenticalAndOmitsWallClock) {
  const fs::path d = fresh_dir("bytes");
  const FrameBuffers f = test_film();
  ExrOptions o;
  o.deterministic_metadata = true;
  for (const std::string c : {"zip", "dwaa:45"}) {
    o.compression = c;
    write_exr(f, test_meta(), o, d / "a.exr");
    write_exr(f, test_meta(), o, d / "b.exr");
    EXPECT_EQ(read_all(d / "a.exr"), read_all(d / "b.exr")) << c;
    auto in = OIIO::ImageInput::open((d / "a.exr").string());
    ASSERT_TRUE(in);
    EXPECT_EQ(in->spec().get_string_attribute("DateTime"), "") << c;
    EXPECT_EQ(in->spec().find_attribute("gt:render_seconds"), nullptr) << c;
    EXPECT_EQ(in->spec().get_string_attribute("compression"), c.substr(0, 4));
    if (c == "dwaa:45") {
      EXPECT_NEAR(in->spec().get_float_attribute("openexr:dwaCompressionLevel"), 45.0f, 1e-3);
    }
  }
}

TEST(FrameWriter, ExrHalfChannelsStayFinite) {
  const fs::path d = fresh_dir("finite");
  FrameBuffers f = test_film(4, 1);
  f.rgba[0] = 1.0e6f;
  f.rgba[1] = std::numeric_limits<float>::infinity();
  f.rgba[2] = std::numeric_limits<float>::quiet_NaN();
  f.depth[1] = std::numeric_limits<float>::infinity();
  write_exr(f, test_meta(), ExrOptions{}, d / "f.exr");
  auto in = OIIO::ImageInput::open((d / "f.exr").string());
  ASSERT_TRUE(in);
  std::vector<float> px(4 * 12);
  ASSERT_TRUE(in->read_image(0, 0, 0, 12, OIIO::TypeDesc::FLOAT, px.data()));
  const auto& s = in->spec();
  EXPECT_EQ(px[s.channelindex("R")], 65504.0f);
  EXPECT_EQ(px[s.channelindex("G")], 65504.0f);
  EXPECT_EQ(px[s.channelindex("B")], 0.0f);
  EXPECT_EQ(px[12 + s.channelindex("Z")], FrameBuffers::kBackgroundDepth);
}

TEST(FrameWriter, RejectsBadCompressionAndMismatchedBuffers) {
  const fs::path d = fresh_dir("bad");
  ExrOptions o;
  o.compression = "lzma";
  EXPECT_ANY_THROW(write_exr(test_film(), test_meta(), o, d / "x.exr"));
  FrameBuffers f = test_film();
  f.depth.pop_back();
  EXPECT_THROW(write_exr(f, test_meta(), ExrOptions{}, d / "x.exr"), std::runtime_error);
  EXPECT_FALSE(fs::exists(d / "x.exr"));
}

namespace {

// Reference curves written out independently of view_transform.cpp.
double srgb_ref(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1 / 2.4) - 0.055;
}
double aces_grey_ref(double x) {  // Hill's fit; both matrices map grey to grey (rows sum to 1)
  return std::clamp((x * (x + 0.0245786) - 0.000090537) / (x * (0.983729 * x + 0.4329510) + 0.238081), 0.0, 1.0);
}

// A 4x1 opaque grey film with values 0, 0.18, 1, 4.
FrameBuffers grey_film() {
  FrameBuffers f;
  f.resize(4, 1);
  const float v[4] = {0.0f, 0.18f, 1.0f, 4.0f};
  for (int i = 0; i < 4; ++i) {
    for (int c = 0; c < 3; ++c) f.rgba[4 * i + c] = v[i];
    f.rgba[4 * i + 3] = 1.0f;
  }
  return f;
}

std::vector<int> read_png(const fs::path& p, int bits, int* nchannels = nullptr) {
  // Read the stored (straight) values: by default OIIO would premultiply PNG colour by alpha on read.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(p.string(), &config);
  EXPECT_TRUE(in) << OIIO::geterror();
  if (!in) return {};
  const auto& s = in->spec();
  EXPECT_EQ(s.format, bits == 8 ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::UINT16);
  if (nchannels) *nchannels = s.nchannels;
  std::vector<uint16_t> v(static_cast<size_t>(s.width) * s.height * s.nchannels);
  in->read_image(0, 0, 0, s.nchannels, OIIO::TypeDesc::UINT16, v.data());
  std::vector<int> out(v.begin(), v.end());
  if (bits == 8)
    for (int& x : out) x /= 257;  // OIIO widens 8-bit by *257
  return out;
}

}  // namespace

TEST(FrameWriter, PngViewTransformsAtKnownInputs) {
  const fs::path d = fresh_dir("png");
  const double in[4] = {0.0, 0.18, 1.0, 4.0};
  for (ViewTransform vt : {ViewTransform::kSrgb, ViewTransform::kFilmic}) {
    for (int bits : {8, 16}) {
      PngOptions o;
      o.view = vt;
      o.bits = bits;
      o.dither = Dither::kNone;
      o.burn_label = false;
      const fs::path p = d / ("v.png");
      write_png(grey_film(), test_meta(), o, p);
      int nch = 0;
      const auto px = read_png(p, bits, &nch);
      ASSERT_EQ(nch, 4);
      const double maxcode = bits == 8 ? 255.0 : 65535.0;
      for (int i = 0; i < 4; ++i) {
        const double lin = vt == ViewTransform::kSrgb ? in[i] : aces_grey_ref(in[i]);
        const double expect = srgb_ref(lin) * maxcode;
        for (int c = 0; c < 3; ++c)
          EXPECT_NEAR(px[4 * i + c], expect, bits == 8 ? 0.51 : 2.0)
              << view_transform_name(vt) << " " << bits << " bit, input " << in[i];
        EXPECT_EQ(px[4 * i + 3], static_cast<int>(maxcode)) << "opaque";
      }
    }
  }
  // Spot values: sRGB 0.18 -> 118/255; filmic compresses: 1.0 -> about 0.81, 4.0 < 255 (no clip yet).
  PngOptions o;
  o.dither = Dither::kNone;
  o.burn_label = false;
  write_png(grey_film(), test_meta(), o, d / "s.png");
  EXPECT_EQ(read_png(d / "s.png", 8)[4], 118);
  o.view = ViewTransform::kFilmic;
  write_png(grey_film(), test_meta(), o, d / "f.png");
  const auto f = read_png(d / "f.png", 8);
  EXPECT_NEAR(f[8], 207, 1);
  EXPECT_LT(f[12], 250);
  EXPECT_GT(f[12], f[8]);
}

TEST(FrameWriter, ExposureIsStops) {
  const fs::path d = fresh_dir("exposure");
  PngOptions o;
  o.dither = Dither::kNone;
  o.burn_label = false;
  o.bits = 16;
  FrameBuffers half = grey_film();
  for (float& v : half.rgba) v *= 0.5f;
  for (int i = 0; i < 4; ++i) half.rgba[4 * i + 3] = 1.0f;
  write_png(grey_film(), test_meta(), o, d / "a.png");
  o.exposure_stops = 1.0f;
  write_png(half, test_meta(), o, d / "b.png");
  EXPECT_EQ(read_png(d / "a.png", 16), read_png(d / "b.png", 16));
}

TEST(FrameWriter, PngAlphaStraightOrOverBackground) {
  const fs::path d = fresh_dir("alpha");
  FrameBuffers f;
  f.resize(1, 1);
  f.rgba = {0.09f, 0.09f, 0.09f, 0.5f};  // premultiplied: surface colour 0.18 at half coverage
  PngOptions o;
  o.dither = Dither::kNone;
  o.burn_label = false;
  write_png(f, test_meta(), o, d / "straight.png");
  auto s = read_png(d / "straight.png", 8);
  EXPECT_EQ(s[0], 118) << "straight alpha: colour is the un-premultiplied surface colour";
  EXPECT_EQ(s[3], 128);
  o.alpha = PngAlpha::kOverBackground;
  o.background = {0.18f, 0.18f, 0.18f};
  int nch = 0;
  write_png(f, test_meta(), o, d / "over.png");
  s = read_png(d / "over.png", 8, &nch);
  EXPECT_EQ(nch, 3);
  EXPECT_EQ(s[0], 118) << "0.09 + 0.5 * 0.18 = 0.18";
}

TEST(FrameWriter, HashDitherIsDeterministicAndUnbiased) {
  const fs::path d = fresh_dir("dither");
  FrameBuffers f;
  f.resize(64, 64);
  for (size_t i = 0; i < 64 * 64; ++i) {
    for (int c = 0; c < 3; ++c) f.rgba[4 * i + c] = 0.2f;
    f.rgba[4 * i + 3] = 1.0f;
  }
  PngOptions o;
  o.burn_label = false;
  o.deterministic_metadata = true;  // else the tIME chunk differs when the two writes straddle a second
  write_png(f, test_meta(), o, d / "a.png");
  write_png(f, test_meta(), o, d / "b.png");
  EXPECT_EQ(read_all(d / "a.png"), read_all(d / "b.png"));
  const auto px = read_png(d / "a.png", 8);
  const double exact = srgb_ref(0.2) * 255.0;  // 124.5...: not representable
  double sum = 0;
  int distinct_low = 0, distinct_high = 0;
  for (size_t i = 0; i < 64 * 64; ++i) {
    sum += px[4 * i];
    EXPECT_LE(std::abs(px[4 * i] - exact), 1.5);
    distinct_low += px[4 * i] < exact;
    distinct_high += px[4 * i] > exact;
  }
  EXPECT_NEAR(sum / (64 * 64), exact, 0.05) << "dither preserves the mean";
  EXPECT_GT(distinct_low, 500);
  EXPECT_GT(distinct_high, 500);
}

TEST(FrameWriter, FolderNamingAndExists) {
  const fs::path d = fresh_dir("folder") / "out" / "counting";
  OutputOptions o;
  o.exr.deterministic_metadata = true;
  FrameWriter w(d, "counting.####", o);
  EXPECT_TRUE(fs::is_directory(d));
  EXPECT_EQ(w.path_for(17), d / "counting.0017.exr");
  EXPECT_FALSE(w.exists(17));
  EXPECT_EQ(w.write(test_film(), test_meta()), d / "counting.0017.exr");
  EXPECT_TRUE(w.exists(17));
  int entries = 0;
  for (const auto& e : fs::directory_iterator(d)) (void)e, ++entries;
  EXPECT_EQ(entries, 1) << "no probe or temp file left";
}
