// Safe to render other people's scenes (issue 18, docs/farm-safety.md): under a confined policy a scene
// or glTF naming a file outside the allowed roots (through "..", an absolute path or a symlink) is
// refused with an error naming the file, the field and the path, and the same file inside a root loads;
// each resource limit passes just under and fails just over, naming the limit, before allocating.
#include "common/input_error.h"
#include "common/input_policy.h"
#include "formats/frame_reader.h"
#include "formats/gltf_file.h"
#include "pipeline/render_job.h"
#include "pipeline/scene_file.h"
#include "render/environment.h"
#include "support/temp_dir.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <filesystem>
#include <fstream>

namespace gt::pipeline {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

const fs::path kSource = GT_SOURCE_DIR;
const std::string kHand = (kSource / "tests/fuzz/corpus/gltf/hand-one-triangle.gltf").string();

// A one-triangle prop: tri.gltf + tri.bin (buffer by file URI), optionally with an image URI.
void write_triangle_gltf(const fs::path& folder, const std::string& buffer_uri = "tri.bin",
                         const std::string& image_uri = "") {
  fs::create_directories(folder);
  const float pos[9] = {0, 0, 0, 0.1f, 0, 0, 0, 0.1f, 0};
  std::ofstream(folder / "tri.bin", std::ios::binary).write(reinterpret_cast<const char*>(pos), sizeof pos);
  std::ofstream g(folder / "tri.gltf");
  g << R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                   "min": [0, 0, 0], "max": [0.1, 0.1, 0]}],
    "bufferViews": [{"buffer": 0, "byteLength": 36}],
    "buffers": [{"uri": ")"
    << buffer_uri << R"(", "byteLength": 36}])";
  if (!image_uri.empty()) g << R"(, "images": [{"uri": ")" << image_uri << R"("}])";
  g << "}\n";
}

class FarmSafety : public ::testing::Test {
 protected:
  TempDir dir{"farm-safety"};
  fs::path root = dir.path() / "root", outside = dir.path() / "outside";

  void SetUp() override {
    write_triangle_gltf(root / "props");
    write_triangle_gltf(outside);
    std::ofstream(outside / "secret.bin") << std::string(1234, 's');
    confine({});
  }
  void TearDown() override { set_policy(InputPolicy{}); }

  void confine(const std::vector<fs::path>& extra, InputLimits limits = {}) {
    InputPolicy p;
    p.confined = true;
    p.limits = limits;
    for (const fs::path& d : {root, kSource / "models", kSource / "tests/fuzz/corpus/gltf"})
      p.roots.push_back(*canonical_root(d));
    for (const fs::path& d : extra) p.roots.push_back(*canonical_root(d));
    set_policy(p);
  }

  std::string scene(const std::string& prop, const std::string& extra = "") {
    const fs::path s = root / "scene.json";
    std::ofstream(s) << R"({"hand": ")" << kHand << R"(", "gestures": ")" << kSource.string()
                     << R"(/models/gestures.json", "sequence": {"gestures": ["fist", "one"], "minor_frames": 3},
      "render": {"resolution": [16, 12], "spp": 1}, "props": [{"gltf": ")"
                     << prop << R"("}])" << extra << "}\n";
    return s.string();
  }

  // props/tri.gltf rendered as one 16x12 EXR frame with the denoiser's feature layers; its path ("" and a
  // test failure if the render fails).
  fs::path feature_frame() {
    const auto sc = load_scene(scene("props/tri.gltf"));
    RenderRequest r;
    r.output_folder = dir.file("frames");
    r.frames = "1";
    r.reproducible = true;
    r.format = formats::ImageFormat::kExr;
    r.denoise_features = true;
    RenderObserver quiet;
    if (run_render_job(*sc, r, quiet).frames_failed != 0) {
      ADD_FAILURE() << "feature frame failed to render";
      return {};
    }
    return dir.file("frames/frame.0001.exr");
  }

  // The message of the InputError loading `scene_path` throws ("" if none).
  static std::string error_of(const std::string& scene_path) {
    try {
      (void)load_scene(scene_path);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(FarmSafety, PropInsideTheRootsLoads) {
  EXPECT_EQ(error_of(scene("props/tri.gltf")), "");
  EXPECT_EQ(load_scene(scene("props/tri.gltf"))->props.size(), 1u);
}

TEST_F(FarmSafety, PropOutsideByDotDotAbsoluteOrSymlinkIsRefused) {
  const std::string up = error_of(scene("../outside/tri.gltf"));
  EXPECT_NE(up.find("scene.json: /props/0/gltf: path \"../outside/tri.gltf\" resolves to"), std::string::npos) << up;
  EXPECT_NE(up.find("outside the allowed roots"), std::string::npos) << up;
  const std::string abs = error_of(scene((outside / "tri.gltf").string()));
  EXPECT_NE(abs.find("/props/0/gltf"), std::string::npos) << abs;
  EXPECT_NE(abs.find("outside the allowed roots"), std::string::npos) << abs;
  fs::create_symlink(outside / "tri.gltf", root / "link.gltf");
  const std::string link = error_of(scene("link.gltf"));
  EXPECT_NE(link.find("/props/0/gltf"), std::string::npos) << link;
  EXPECT_NE(link.find((fs::canonical(outside) / "tri.gltf").string()), std::string::npos) << link;
  fs::create_directory_symlink(outside, root / "linkdir");
  EXPECT_NE(error_of(scene("linkdir/tri.gltf")).find("outside the allowed roots"), std::string::npos);
  // --allow-path admits the same files (the glTF's buffer resolves beside the path it was named by).
  confine({outside});
  EXPECT_EQ(error_of(scene("../outside/tri.gltf")), "");
  EXPECT_EQ(error_of(scene((outside / "tri.gltf").string())), "");
  EXPECT_EQ(error_of(scene("linkdir/tri.gltf")), "");
}

TEST_F(FarmSafety, GltfBufferNamingEtcShadowIsRefusedUnread) {
  write_triangle_gltf(root / "evil", "../../../../../../../../../../etc/shadow");
  const std::string m = error_of(scene("evil/tri.gltf"));
  EXPECT_NE(m.find("evil/tri.gltf: /buffers/0/uri: path \"../../../../../../../../../../etc/shadow\" resolves to "
                   "\"/etc/shadow\""),
            std::string::npos)
      << m;
  EXPECT_EQ(m.find("bytes"), std::string::npos) << "the message must not reveal the file's size: " << m;
  // Percent-encoding is decoded as tinygltf decodes it, then checked.
  write_triangle_gltf(root / "evil2", "..%2F..%2F..%2F..%2F..%2F..%2F..%2F..%2Fetc%2Fpasswd");
  EXPECT_NE(error_of(scene("evil2/tri.gltf")).find("/buffers/0/uri"), std::string::npos);
  // A buffer through a symlink that leaves the roots; then an absolute URI.
  fs::create_symlink(outside / "secret.bin", root / "props/secret.bin");
  write_triangle_gltf(root / "props", "secret.bin");
  EXPECT_NE(error_of(scene("props/tri.gltf")).find("tri.gltf: /buffers/0/uri"), std::string::npos);
  write_triangle_gltf(root / "props", (outside / "secret.bin").string());
  EXPECT_NE(error_of(scene("props/tri.gltf")).find("absolute path"), std::string::npos);
  // The glTF's own folder still works, and a data: URI needs no file at all.
  write_triangle_gltf(root / "props",
                      "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAzczMPQAAAAAAAAAAAAAAAM3MzD0AAAAA");
  EXPECT_EQ(error_of(scene("props/tri.gltf")), "");
}

TEST_F(FarmSafety, SceneOutputFolderAndEnvironmentMapAreConfined) {
  // The scene's output folder is only a default: refused when used, never when -o replaces it.
  const fs::path elsewhere = dir.path() / "elsewhere";
  const auto sc = load_scene(scene("props/tri.gltf", R"(, "output": {"folder": ")" + elsewhere.string() + "\"}"));
  RenderRequest r;
  r.frames = "1";
  RenderObserver quiet;
  try {
    (void)run_render_job(*sc, r, quiet);
    ADD_FAILURE() << "output folder outside the roots accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scene.json: /output/folder: path \"" + elsewhere.string() + "\" resolves to"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(elsewhere));
  r.output_folder = (root / "frames").string();
  EXPECT_EQ(run_render_job(*sc, r, quiet).frames_failed, 0);
  const std::string env = error_of(scene("props/tri.gltf", R"(, "environment": {"map": "../outside/secret.bin"})"));
  EXPECT_NE(env.find("/environment/map: path \"../outside/secret.bin\""), std::string::npos) << env;
  EXPECT_EQ(error_of(scene("props/tri.gltf",
                           R"(, "environment": {"map": ")" + (kSource / "models/sky-sun.exr").string() + "\"}")),
            "");
}

// An image whose PNG header declares 100000 x 100000 pixels (40 GB decoded as RGBA) is refused from its
// header: the process never comes near the memory it would need.
TEST_F(FarmSafety, FortyGigabyteTextureIsRefusedFromItsHeader) {
  unsigned char png[33] = {0x89, 'P',  'N',  'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R', 0,
                           1,    0x86, 0xA0, 0,   1,    0x86, 0xA0, 8,    6, 0, 0, 0,  0,   0,   0,   0};
  std::ofstream(root / "props/huge.png", std::ios::binary).write(reinterpret_cast<const char*>(png), sizeof png);
  write_triangle_gltf(root / "props", "tri.bin", "huge.png");
  const std::string m = error_of(scene("props/tri.gltf"));
  EXPECT_NE(m.find("tri.gltf: /images/0: image of 100000x100000 pixels exceeds the limit image_mpixels=64"),
            std::string::npos)
      << m;
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  EXPECT_LT(u.ru_maxrss, 1024L * 1024) << "max RSS in KiB";
}

TEST_F(FarmSafety, ImageAndTextureLimitsJustUnderPassJustOverFail) {
  {
    auto out = OIIO::ImageOutput::create((root / "props/tex.png").string());
    ASSERT_TRUE(out);
    const unsigned char px[4 * 3 * 4] = {};
    ASSERT_TRUE(out->open((root / "props/tex.png").string(), OIIO::ImageSpec(4, 3, 4, OIIO::TypeDesc::UINT8)));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, px));
    out->close();
  }
  write_triangle_gltf(root / "props", "tri.bin", "tex.png");
  InputLimits l;
  l.image_pixels = 12;
  confine({}, l);
  EXPECT_EQ(error_of(scene("props/tri.gltf")), "");
  l.image_pixels = 11;
  confine({}, l);
  EXPECT_NE(error_of(scene("props/tri.gltf")).find("exceeds the limit image_mpixels"), std::string::npos);
  l = InputLimits{};
  l.texture_bytes = 4 * 3 * 4;  // RGBA8
  confine({}, l);
  EXPECT_EQ(error_of(scene("props/tri.gltf")), "");
  l.texture_bytes -= 1;
  confine({}, l);
  EXPECT_NE(error_of(scene("props/tri.gltf")).find("exceeds the limit texture_mb"), std::string::npos);
}

TEST_F(FarmSafety, TriangleLimitsPerMeshAndInTotal) {
  const std::string tri = (root / "props/tri.gltf").string();
  InputLimits l;
  l.mesh_triangles = 1;
  l.total_triangles = 2;
  confine({}, l);
  formats::GltfBudget budget;
  EXPECT_NO_THROW(formats::load_gltf_model(tri, &budget));
  EXPECT_NO_THROW(formats::load_gltf_model(tri, &budget));
  EXPECT_EQ(budget.triangles, 2);
  try {
    formats::load_gltf_model(tri, &budget);
    ADD_FAILURE() << "third triangle accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("3 triangles exceeds the limit total_triangles=2"), std::string::npos)
        << e.what();
  }
  l.mesh_triangles = 0;
  confine({}, l);
  try {
    formats::load_gltf_model(tri);
    ADD_FAILURE() << "mesh accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/meshes/0: mesh of 1 triangles exceeds the limit mesh_triangles"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(FarmSafety, FramesLimit) {
  const std::string s = scene("props/tri.gltf");
  const int n = load_scene(s)->sequence.frame_count();
  InputLimits l;
  l.frames = n;
  confine({}, l);
  EXPECT_EQ(error_of(s), "");
  l.frames = n - 1;
  confine({}, l);
  EXPECT_NE(error_of(s).find("/sequence: a sequence of " + std::to_string(n) + " frames exceeds the limit frames="),
            std::string::npos)
      << error_of(s);
}

TEST_F(FarmSafety, EnvironmentMapLimitIsCheckedFromTheHeader) {
  render::EnvironmentDesc d;
  d.type = render::EnvironmentDesc::Type::Map;
  d.map_path = (kSource / "models/sky-sun.exr").string();  // 1024 x 512
  InputLimits l;
  l.environment_pixels = 1024 * 512;
  confine({}, l);
  EXPECT_NO_THROW(render::Environment{d});
  l.environment_pixels -= 1;
  confine({}, l);
  try {
    render::Environment e(d);
    ADD_FAILURE() << "map accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("environment map of 1024x512 pixels exceeds the limit environment_mpixels"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(FarmSafety, SamplesPerFrameLimitBeforeAnyFilm) {
  const auto sc = load_scene(scene("props/tri.gltf"));
  RenderRequest r;
  r.output_folder = dir.file("frames");
  r.frames = "1";
  r.reproducible = true;
  RenderObserver quiet;
  InputLimits l;
  l.samples_per_frame = 16 * 12 * 1;
  confine({}, l);
  EXPECT_EQ(run_render_job(*sc, r, quiet).frames_failed, 0);
  l.samples_per_frame -= 1;
  confine({}, l);
  fs::remove_all(dir.file("frames"));
  try {
    (void)run_render_job(*sc, r, quiet);
    ADD_FAILURE() << "render accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("16x12 pixels at 1 spp exceeds the limit samples_per_frame"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir.file("frames/frame.0001.exr")));
}

// OpenImageIO's message names the file it could not read; the error's file part already does, so the
// path appears once (it used to appear twice).
TEST_F(FarmSafety, EnvironmentMapErrorNamesTheFileOnce) {
  const fs::path map = root / "broken-sky.exr";
  std::ofstream(map, std::ios::binary) << "v/1\x01 not an EXR at all";
  render::EnvironmentDesc d;
  d.type = render::EnvironmentDesc::Type::Map;
  d.map_path = map.string();
  try {
    render::Environment e(d);
    ADD_FAILURE() << "a broken map loaded";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind(map.string() + ": cannot read environment map: ", 0), 0u) << m;
    EXPECT_EQ(m.find(map.string(), 1), std::string::npos) << "the path twice: " << m;
    EXPECT_EQ(m.find("/proc/self/fd"), std::string::npos) << m;
  }
}

// The EXR frames `denoise` reads: the header's size against frame_mpixels before any buffer exists
// (just under passes, just over fails), and a frame cut short fails when its header is checked.
TEST_F(FarmSafety, DenoiseFrameLimitAndTruncatedFrame) {
  const fs::path frame = feature_frame();
  ASSERT_FALSE(frame.empty());
  InputLimits l;
  l.frame_pixels = 16 * 12;
  confine({}, l);
  EXPECT_TRUE(formats::missing_denoise_channel(formats::read_exr_header(frame)).empty());
  EXPECT_EQ(formats::read_exr_frame(frame, true).film.width, 16);
  l.frame_pixels -= 1;
  confine({}, l);
  try {
    (void)formats::read_exr_frame(frame, true);
    ADD_FAILURE() << "frame accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frame of 16x12 pixels exceeds the limit frame_mpixels"), std::string::npos)
        << e.what();
  }
  confine({});
  const fs::path cut = dir.file("frames/cut.0001.exr");
  const auto size = fs::file_size(frame);
  fs::copy_file(frame, cut);
  fs::resize_file(cut, size * 2 / 3);
  try {
    (void)formats::read_exr_header(cut);
    ADD_FAILURE() << "truncated frame accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated EXR"), std::string::npos) << e.what();
  }
}

// OpenImageIO decodes a whole chunk of scanlines, every channel as float: frame_chunk_mb bounds it before
// OpenImageIO sees the file (just at the limit passes, one byte under fails).
TEST_F(FarmSafety, DenoiseFrameChunkLimit) {
  const fs::path frame = feature_frame();
  ASSERT_FALSE(frame.empty());
  const int64_t channels = static_cast<int64_t>(formats::read_exr_header(frame).channels.size());
  // 16x12 pixels in ZIP chunks of 16 scanlines: one chunk of all 12 rows.
  InputLimits l;
  l.frame_chunk_bytes = 12 * 16 * channels * 4;
  confine({}, l);
  EXPECT_EQ(formats::read_exr_frame(frame, true).film.width, 16);
  l.frame_chunk_bytes -= 1;
  confine({}, l);
  try {
    (void)formats::read_exr_header(frame);
    ADD_FAILURE() << "frame accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("a chunk of 12 scanlines x 16 pixels x " + std::to_string(channels) +
                                         " channels exceeds the limit frame_chunk_mb"),
              std::string::npos)
        << e.what();
  }
  confine({});
}

// Headers that OpenEXR's two readers read differently (the denoise_frame fuzz target's out-of-memory
// inputs, kept as regression inputs): the core API's checks would hold for another header than the one
// OpenImageIO then reads (a 2162694x4 frame; a 1.9 GB string attribute). Refused while the header is walked.
TEST_F(FarmSafety, DenoiseFrameHeadersThatReadTwoWays) {
  const std::string dir_in = std::string(GT_SOURCE_DIR) + "/tests/fuzz/regressions/denoise_frame/";
  const std::pair<const char*, const char*> cases[] = {
      {"oom-de75977d676e9d92398de9cc54b9883721c9ce1c", "header attribute 'gt:frame' appears twice"},
      {"oom-0f6d5be1405f5ea91d58a472a7298fc83bb27774",
       "header attribute 'channels': its channel list does not end at its declared 864 bytes"},
      {"oom-ed3f2b22fc16a2bb0b6ac05fee317a39350d254a", "header attribute 'gt:frame' appears twice"},
      {"oom-50004a0cae88daa3499f3dd96b86eac6c1b29ef2", "header attribute 'channels' appears twice"}};
  for (const auto& [file, message] : cases) {
    try {
      (void)formats::read_exr_header(dir_in + file);
      ADD_FAILURE() << file << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace gt::pipeline
