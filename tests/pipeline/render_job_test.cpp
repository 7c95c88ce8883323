// The render job writes the camera rays really came from into the EXR (worldToCamera / worldToNDC):
// with a glTF camera (the bug this guards: the matrices were rebuilt from the scene's own camera section
// and ignored gltf_camera) and with the scene camera; frames land where the request says.
#include "pipeline/render_job.h"

#include "pipeline/scene_file.h"

#include <Imath/ImathQuat.h>
#include <OpenImageIO/imageio.h>
#include "support/temp_dir.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <mutex>
#include <string>
#include <vector>
#include <unistd.h>

namespace gt::pipeline {
namespace {

namespace fs = std::filesystem;

using testing::TempDir;

const std::string kHand = std::string(GT_SOURCE_DIR) + "/tests/fuzz/corpus/gltf/hand-one-triangle.gltf";
const std::string kGestures = std::string(GT_SOURCE_DIR) + "/models/gestures.json";

Imath::M44f exr_matrix(const std::string& path, const char* name) {
  auto in = OIIO::ImageInput::open(path);
  EXPECT_TRUE(in) << path;
  Imath::M44f m;
  EXPECT_TRUE(in && in->spec().getattribute(name, OIIO::TypeDesc::TypeMatrix44, &m)) << name;
  return m;
}

void expect_near(const Imath::M44f& a, const Imath::M44d& b, double tol) {
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(a[r][c], b[r][c], tol) << r << "," << c;
}

RenderOutcome render_one(const std::string& scene_path, const std::string& folder) {
  const auto scene = load_scene(scene_path);
  RenderRequest request;
  request.output_folder = folder;
  request.reproducible = true;
  RenderObserver quiet;
  return run_render_job(*scene, request, quiet);
}

TEST(RenderJob, ExrCameraMatricesAreTheGltfCameras) {
  const TempDir dir("render-job-test");
  // A prop holding only a camera: at (0.3, 0.2, 0.5), turned 30 degrees about +Y and tilted 10 degrees down.
  const Imath::Quatd q = Imath::Quatd().setAxisAngle({0, 1, 0}, 0.5235987755982988) *
                         Imath::Quatd().setAxisAngle({1, 0, 0}, -0.17453292519943295);
  {
    std::ofstream gltf(dir.file("camera.gltf"));
    gltf.precision(17);
    gltf << R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
      "nodes": [{"name": "camera-node", "camera": 0, "translation": [0.3, 0.2, 0.5],
                 "rotation": [)"
         << q.v.x << ", " << q.v.y << ", " << q.v.z << ", " << q.r << R"(]}],
      "cameras": [{"name": "cam", "type": "perspective", "perspective": {"yfov": 0.7, "znear": 0.01}}]})";
  }
  std::ofstream(dir.file("scene.json")) << R"({"hand": ")" << kHand << R"(", "gestures": ")" << kGestures << R"(",
    "sequence": {"gestures": ["fist"]}, "props": [{"gltf": "camera.gltf"}],
    "camera": {"gltf_camera": "cam"}, "render": {"resolution": [8, 6], "spp": 1},
    "output": {"name": "f.####", "format": "exr"}})";
  const RenderOutcome out = render_one(dir.file("scene.json"), dir.file("frames"));
  ASSERT_EQ(out.frames_failed, 0);
  const std::string exr = dir.file("frames/f.0001.exr");
  ASSERT_TRUE(fs::exists(exr));

  Imath::M44d T;
  T.setTranslation(Imath::V3d(0.3, 0.2, 0.5));
  const Imath::M44d camera_to_world = q.toMatrix44() * T;  // row vectors: rotate, then translate
  expect_near(exr_matrix(exr, "worldToCamera"), camera_to_world.inverse(), 2e-6);

  // worldToNDC: a point on the camera's view axis (-Z) lands at the centre, one at the top edge of the
  // vertical field of view at NDC y = 1.
  const Imath::M44f ndc = exr_matrix(exr, "worldToNDC");
  const auto project = [&](const Imath::V3d& cam_space) {
    Imath::V3f p;
    ndc.multVecMatrix(Imath::V3f(cam_space * camera_to_world), p);  // divides by w
    return p;
  };
  const Imath::V3f centre = project({0, 0, -1});
  EXPECT_NEAR(centre.x, 0, 1e-5);
  EXPECT_NEAR(centre.y, 0, 1e-5);
  EXPECT_NEAR(project({0, std::tan(0.35), -1}).y, 1.0, 1e-4);
  EXPECT_NEAR(project({std::tan(0.35) * 8.0 / 6.0, 0, -1}).x, 1.0, 1e-4);
}

TEST(RenderJob, ExrCameraMatricesAreTheSceneCameras) {
  const TempDir dir("render-job-test");
  std::ofstream(dir.file("scene.json")) << R"({"hand": ")" << kHand << R"(", "gestures": ")" << kGestures << R"(",
    "sequence": {"gestures": ["fist"]}, "camera": {"position": [0, 0, 2], "look_at": [0, 0, 0], "fov_deg": 40},
    "render": {"resolution": [8, 8], "spp": 1}, "output": {"name": "f.####", "format": "exr"}})";
  ASSERT_EQ(render_one(dir.file("scene.json"), dir.file("frames")).frames_failed, 0);
  Imath::M44d w2c;
  w2c.setTranslation(Imath::V3d(0, 0, -2));  // camera at +2 looking down -Z: a pure translation
  expect_near(exr_matrix(dir.file("frames/f.0001.exr"), "worldToCamera"), w2c, 1e-6);
}

// Progress events in the order they arrived (the writer thread reports frame_done; RenderObserver).
class Recorder : public RenderObserver {
 public:
  void frame_done(int frame, double seconds) override {
    std::lock_guard<std::mutex> lock(m_);
    events_.push_back("done " + std::to_string(frame));
    seconds_ += seconds;
  }
  void message(const std::string& line) override {
    std::lock_guard<std::mutex> lock(m_);
    events_.push_back(line);
  }
  std::vector<std::string> events_;
  double seconds_ = 0;

 private:
  std::mutex m_;
};

// A frame's file is written beside the next frame's render (render_job.cpp): a write that fails there still
// fails that frame alone, with one message, no label row and no file, and the frames around it complete.
TEST(RenderJob, AFrameWhoseWriteFailsFailsAloneAndTheOthersComplete) {
  const TempDir dir("render-job-test");
  std::ofstream(dir.file("scene.json")) << R"({"hand": ")" << kHand << R"(", "gestures": ")" << kGestures << R"(",
    "sequence": {"gestures": ["fist", "one"], "minor_frames": 4},
    "camera": {"position": [0, 0, 2], "look_at": [0, 0, 0], "fov_deg": 40},
    "render": {"resolution": [8, 8], "spp": 1}, "output": {"name": "f.####", "format": "exr"}})";
  // Frame 2's name is taken by a folder that is not empty: the rename onto it fails.
  fs::create_directories(dir.file("frames/f.0002.exr"));
  std::ofstream(dir.file("frames/f.0002.exr/keep")) << "x";
  const auto scene = load_scene(dir.file("scene.json"));
  RenderRequest request;
  request.output_folder = dir.file("frames");
  request.frames = "1-4";
  request.reproducible = true;
  Recorder rec;
  const RenderOutcome out = run_render_job(*scene, request, rec);
  EXPECT_EQ(out.frames_failed, 1);
  EXPECT_FALSE(out.interrupted);
  for (int f : {1, 3, 4}) {
    const std::string name = "frames/f.000" + std::to_string(f) + ".exr";
    EXPECT_TRUE(fs::is_regular_file(dir.file(name))) << name;
    EXPECT_TRUE(fs::exists(dir.file("frames/.labels/0000000" + std::to_string(f) + ".json"))) << f;
  }
  EXPECT_TRUE(fs::is_directory(dir.file("frames/f.0002.exr")));
  EXPECT_FALSE(fs::exists(dir.file("frames/.labels/00000002.json")));
  ASSERT_EQ(rec.events_.size(), 4u);
  EXPECT_EQ(rec.events_[0], "done 1");
  EXPECT_EQ(rec.events_[1].rfind("frame 2 failed: ", 0), 0u) << rec.events_[1];
  EXPECT_EQ(rec.events_[2], "done 3");
  EXPECT_EQ(rec.events_[3], "done 4");
  // Each done frame's seconds run from the previous one done: their sum is within the loop's wall time.
  EXPECT_GT(rec.seconds_, 0.0);
  EXPECT_LE(rec.seconds_, out.frame_seconds + 1e-9);
  // No temporary file is left behind.
  for (const auto& e : fs::directory_iterator(dir.file("frames")))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

}  // namespace
}  // namespace gt::pipeline
