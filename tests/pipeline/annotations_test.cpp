// Per-frame ground truth (pipeline/annotations.h, issue 15) on the project's bone hand: every visible
// keypoint's camera ray (Camera::generate_ray through its 2-D position) passes within 1 mm of the 3-D joint
// and first meets a bone touching that joint; K and [R | t] reproject the 3-D keypoints onto the 2-D ones
// within 0.01 px, for the scene camera (non-square image), a glTF camera and a thin lens; fingertips of a
// fist seen from the back of the hand are occluded, a wrist outside a narrow view is outside; the
// handedness flips under a mirror; a crop moves K with the pixels.
#include "pipeline/annotations.h"

#include "decode/landmark_csv.h"
#include "formats/annotation_sidecar.h"
#include "pipeline/frame_pose.h"
#include "pipeline/scene_file.h"
#include "pipeline/scene_frames.h"
#include "render/renderer.h"
#include "support/temp_dir.h"

#include <gtest/gtest.h>

#include <Imath/ImathQuat.h>

#include <fstream>
#include <memory>
#include <sstream>

namespace gt::pipeline {
namespace {

using formats::KeypointVisibility;
using testing::TempDir;

const std::string kModels = std::string(GT_SOURCE_DIR) + "/models/";

// A scene of the bone hand, sequence fist -> five -> one (frame 1 is the held fist).
std::string write_scene(const TempDir& dir, const std::string& camera, const std::string& resolution = "[64, 48]",
                        const std::string& props = "") {
  std::ofstream(dir.file("scene.json")) << R"({"hand": ")" << kModels << R"(hand-bones.glb", "gestures": ")" << kModels
                                        << R"(gestures.json",
    "decoding": ")" << kModels << R"(decoding.json",
    "sequence": {"gestures": ["fist", "five", "one"], "minor_frames": 6, "hold_frames": 2}, )"
                                        << props << R"("camera": )" << camera << R"(, "render": {"resolution": )"
                                        << resolution << R"(, "spp": 1, "shutter": 0}})";
  return dir.file("scene.json");
}

struct Posed {
  std::unique_ptr<Scene> scene;
  render::SceneGeometry geometry;
  std::unique_ptr<render::Renderer> renderer;
  std::vector<FrameLabel> labels;

  explicit Posed(const std::string& path) : scene(load_scene(path)) {
    geometry = scene_geometry(*scene);
    renderer = std::make_unique<render::Renderer>(geometry, scene->render);
    labels = decode_sequence(*scene, scene->sequence.frame_count());
  }
  formats::AnnotationRow annotate(int frame) {
    renderer->set_instance_transforms(instance_transforms(*scene, geometry, scene->render.settings, frame));
    render::FrameBuffers fb;
    renderer->render(frame, fb);
    return annotate_frame(*scene, *renderer, frame, "f.png", labels[frame], fb);
  }
};

// Distance from point p to the ray o + t d (d unit, t >= 0).
double ray_distance(const Imath::V3d& o, const Imath::V3d& d, const Imath::V3d& p) {
  const double t = std::max(0.0, (p - o).dot(d));
  return (o + d * t - p).length();
}

int g_on_bone = 0;  // visible keypoints whose ray met the joint's own bone first (the rest: exposed)

// The checks every camera must pass; returns the number of visible keypoints checked.
int check_projection(Posed& posed, int frame) {
  const formats::AnnotationRow row = posed.annotate(frame);
  const render::Camera& cam = posed.renderer->camera();
  int visible = 0;
  for (int j = 0; j < kJointCount; ++j) {
    const formats::Keypoint& k = row.joints[j];
    // K and [R | t] reproject the world keypoint onto the 2-D one and give the camera-space keypoint.
    Imath::V3d c;
    for (int i = 0; i < 3; ++i)
      c[i] = row.world_to_camera[i][0] * k.world.x + row.world_to_camera[i][1] * k.world.y +
             row.world_to_camera[i][2] * k.world.z + row.world_to_camera[i][3];
    EXPECT_NEAR((c - k.camera).length(), 0.0, 1e-9) << "joint " << j;
    if (c.z > 0) {
      EXPECT_NEAR(row.fx * c.x / c.z + row.cx, k.u, 0.01) << "joint " << j;
      EXPECT_NEAR(row.fy * c.y / c.z + row.cy, k.v, 0.01) << "joint " << j;
    }
    if (k.visibility != KeypointVisibility::kVisible) continue;
    ++visible;
    // The renderer's own camera ray through the 2-D keypoint (lens centre) reaches the 3-D joint ...
    Imath::V3f o, d;
    cam.generate_ray(static_cast<float>(k.u), static_cast<float>(k.v), Imath::V2f(0.5f, 0.5f), o, d);
    EXPECT_LT(ray_distance(Imath::V3d(o), Imath::V3d(d), k.world), 1e-3) << "joint " << j;
    // ... and the first surface it meets is a bone of that joint near it, or lies beyond the joint (a
    // joint centre on or just outside its mesh, e.g. a fingertip or a metacarpal base, is exposed).
    const auto hit = posed.renderer->first_hit(o, d, 10.0f);
    const double dist = (k.world - Imath::V3d(o)).length();
    if (hit && hit->t < dist) {
      ++g_on_bone;
      EXPECT_TRUE(touches_joint(j, hit->joint)) << "joint " << j << " hit joint " << hit->joint;
      EXPECT_LT((Imath::V3d(o) + Imath::V3d(d) * double(hit->t) - k.world).length(), kJointSurfaceRadiusM + 1e-6);
    }
  }
  return visible;
}

TEST(Annotations, SceneCameraNonSquareImageProjectsOntoTheJointsBones) {
  const TempDir dir("annotations-test");
  Posed posed(write_scene(dir, R"({"position": [0.05, 0.15, 0.4], "look_at": [0, 0.09, 0], "fov_deg": 40})"));
  int visible = 0;
  g_on_bone = 0;
  for (int f : {1, 5, 9, 14}) visible += check_projection(posed, f);
  EXPECT_GT(visible, 40);                        // most of 4 x 25 joints face this camera
  EXPECT_GT(g_on_bone, visible / 2) << visible;  // most visible joints are seen on their own bone's surface
  const formats::AnnotationRow row = posed.annotate(1);
  EXPECT_DOUBLE_EQ(row.cx, 32.0);
  EXPECT_DOUBLE_EQ(row.cy, 24.0);
  EXPECT_DOUBLE_EQ(row.fx, row.fy);  // the renderer's pixels are square
  EXPECT_NEAR(row.fy, 24.0 / std::tan(20.0 * M_PI / 180.0), 1e-9);
}

TEST(Annotations, ThinLensCentreRay) {
  const TempDir dir("annotations-test");
  Posed posed(write_scene(dir, R"({"position": [0, 0.12, 0.45], "look_at": [0, 0.09, 0], "fov_deg": 35,
                                    "f_stop": 2.8})",
                          "[40, 56]"));
  EXPECT_GT(check_projection(posed, 9), 10);
}

TEST(Annotations, GltfCamera) {
  const TempDir dir("annotations-test");
  const Imath::Quatd q = Imath::Quatd().setAxisAngle({0, 1, 0}, 0.4) * Imath::Quatd().setAxisAngle({1, 0, 0}, -0.1);
  {
    std::ofstream gltf(dir.file("camera.gltf"));
    gltf.precision(17);
    gltf << R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
      "nodes": [{"name": "camera-node", "camera": 0, "translation": [0.17, 0.13, 0.38], "rotation": [)"
         << q.v.x << ", " << q.v.y << ", " << q.v.z << ", " << q.r << R"(]}],
      "cameras": [{"name": "cam", "type": "perspective", "perspective": {"yfov": 0.6, "znear": 0.01}}]})";
  }
  Posed posed(write_scene(dir, R"({"gltf_camera": "cam"})", "[48, 48]", R"("props": [{"gltf": "camera.gltf"}], )"));
  const formats::AnnotationRow row = posed.annotate(9);
  EXPECT_NEAR(row.fy, 24.0 / std::tan(0.3), 1e-4);  // the glTF camera keeps yfov as a float
  // The camera centre is -R^T t: the glTF node's translation.
  Imath::V3d centre(0, 0, 0);
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) centre[i] -= row.world_to_camera[k][i] * row.world_to_camera[k][3];
  EXPECT_NEAR(centre.x, 0.17, 1e-6);
  EXPECT_NEAR(centre.y, 0.13, 1e-6);
  EXPECT_NEAR(centre.z, 0.38, 1e-6);
  int visible = 0;
  for (int f : {1, 9, 14}) visible += check_projection(posed, f);
  EXPECT_GT(visible, 20);
}

TEST(Annotations, FistFromTheBackHidesTheFingertips) {
  const TempDir dir("annotations-test");
  // The palm faces +Z: a camera at -Z sees the back of the hand; the fist curls the tips into the palm.
  Posed posed(write_scene(dir, R"({"position": [0, 0.08, -0.4], "look_at": [0, 0.08, 0], "fov_deg": 35})"));
  const formats::AnnotationRow row = posed.annotate(1);
  ASSERT_EQ(row.from, "fist");
  ASSERT_TRUE(row.held);
  for (int finger = 1; finger <= 4; ++finger) {
    const int tip = finger_first_joint(finger) + 4;
    EXPECT_EQ(row.joints[tip].visibility, KeypointVisibility::kOccluded) << kJointNames[tip];
  }
  // The knuckles face this camera.
  EXPECT_EQ(row.joints[finger_first_joint(2) + 1].visibility, KeypointVisibility::kVisible);
  // Seen from the palm side, the open hand ("five", held at the end of its transition) shows its tips.
  const TempDir dir2("annotations-test-2");
  Posed front(write_scene(dir2, R"({"position": [0, 0.09, 0.4], "look_at": [0, 0.09, 0], "fov_deg": 40})"));
  int five = 1;
  while (five <= front.scene->sequence.frame_count() &&
         !(front.annotate(five).held && front.annotate(five).to == "five"))
    ++five;
  const formats::AnnotationRow open = front.annotate(five);
  ASSERT_EQ(open.to, "five");
  for (int finger = 0; finger <= 4; ++finger) {
    const int tip = finger_first_joint(finger) + finger_joint_count(finger) - 1;
    EXPECT_EQ(open.joints[tip].visibility, KeypointVisibility::kVisible) << kJointNames[tip];
  }
}

TEST(Annotations, WristOutsideANarrowView) {
  const TempDir dir("annotations-test");
  Posed posed(write_scene(dir, R"({"position": [0, 0.17, 0.3], "look_at": [0, 0.17, 0], "fov_deg": 8})"));
  const formats::AnnotationRow row = posed.annotate(9);
  EXPECT_EQ(row.joints[kWrist].visibility, KeypointVisibility::kOutside);
  EXPECT_GT(row.joints[kWrist].v, row.height);  // below the image
  // A joint behind the camera is outside too.
  const TempDir dir2("annotations-test-2");
  Posed inside(write_scene(dir2, R"({"position": [0, 0.02, 0.03], "look_at": [0, 0.02, 1], "fov_deg": 60})"));
  const formats::AnnotationRow r2 = inside.annotate(9);
  EXPECT_EQ(r2.joints[landmark_joint(12)].visibility, KeypointVisibility::kOutside);
  EXPECT_LT(r2.joints[landmark_joint(12)].camera.z, 0);
}

TEST(Annotations, BoxesGestureAndHandedness) {
  const TempDir dir("annotations-test");
  Posed posed(write_scene(dir, R"({"position": [0, 0.1, 0.45], "look_at": [0, 0.09, 0], "fov_deg": 40})"));
  const formats::AnnotationRow row = posed.annotate(5);
  ASSERT_TRUE(row.mask_box && row.keypoint_box);
  EXPECT_GT(row.mask_pixels, 50);
  EXPECT_FALSE(row.held);
  EXPECT_EQ(row.from, "fist");
  EXPECT_EQ(row.to, "five");
  EXPECT_GT(row.progress, 0);
  EXPECT_LT(row.progress, 1);
  // Visible keypoints lie on the hand, inside the mask's box (1 px slack for silhouette pixels).
  for (const auto& k : row.joints)
    if (k.visibility == KeypointVisibility::kVisible) {
      EXPECT_GE(k.u, row.mask_box->x - 1);
      EXPECT_LE(k.u, row.mask_box->x + row.mask_box->w + 1);
      EXPECT_GE(k.v, row.mask_box->y - 1);
      EXPECT_LE(k.v, row.mask_box->y + row.mask_box->h + 1);
    }
  // models/hand-bones.glb: thumb on -X with the palm toward +Z is a left hand (tools/hand_model_layout.h).
  EXPECT_EQ(row.handedness, "left");
  // Mirrored (world x negated), the same pose is a right hand.
  BonePose pose = posed.scene->hand.skeleton.solve(posed.scene->sequence.pose(5));
  EXPECT_EQ(handedness(pose), "left");
  Imath::M44d mirror;
  mirror[0][0] = -1;
  for (int j = 0; j < kJointCount; ++j) {
    pose.position[j].x = -pose.position[j].x;
    pose.world[j] = pose.world[j] * mirror;
  }
  EXPECT_EQ(handedness(pose), "right");
}

TEST(Annotations, CsvIsWhatTheDecoderReads) {
  const TempDir dir("annotations-test");
  Posed posed(write_scene(dir, R"({"position": [0, 0.1, 0.45], "look_at": [0, 0.09, 0], "fov_deg": 40})"));
  const formats::AnnotationRow r =
      formats::parse_annotation_row(formats::annotation_row_json(posed.annotate(9)), "row.json");
  std::istringstream in(formats::keypoint_csv({r}));
  decode::LandmarkCsvReader reader(in, "keypoints.csv");
  decode::LandmarkRow row;
  ASSERT_TRUE(reader.next(row));
  EXPECT_FALSE(reader.planar_layout());
  ASSERT_EQ(reader.passthrough_names().size(), 4u);
  EXPECT_EQ(row.passthrough[0], "9");
  for (int i = 0; i < kLandmarkCount; ++i) {
    const formats::Keypoint& k = r.joints[landmark_joint(i)];
    EXPECT_NEAR(row.points[i].x, k.u / r.width, 1e-8);
    EXPECT_NEAR(row.points[i].y, k.v / r.height, 1e-8);
    // z: depth behind the wrist at the scale of x (a lateral offset dX at the wrist's depth is dX fx / (z W)).
    const double zw = r.joints[kWrist].camera.z;
    EXPECT_NEAR(row.points[i].z, (k.camera.z - zw) * r.fx / (zw * r.width), 1e-8);
  }
  EXPECT_FALSE(reader.next(row));
}

TEST(Annotations, CropMovesKWithThePixels) {
  render::Intrinsics k{300, 300, 160, 120};
  render::Crop crop{100, 50, 128, 256};
  const render::Intrinsics c = render::cropped(k, crop);
  // A camera-space point projects to frame pixel (u, v) and to crop pixel ((u - x0) s, (v - y0) s).
  const Imath::V3d x(0.01, -0.02, 0.4);
  const double u = k.fx * x.x / x.z + k.cx, v = k.fy * x.y / x.z + k.cy;
  EXPECT_NEAR(c.fx * x.x / x.z + c.cx, (u - 100) * 2, 1e-9);
  EXPECT_NEAR(c.fy * x.y / x.z + c.cy, (v - 50) * 2, 1e-9);
}

// output.crop as the render job does it: a 40 x 40 film showing the square window around the hand of a
// 160 x 120 frame. The renderer's rays through the crop's 2-D keypoints reach the joints' bones, K and
// [R | t] reproject within 0.01 px, every joint lies inside the crop (the margin), and K is the full
// frame's K cropped.
TEST(Annotations, CropWindowProjectsOntoTheJointsBones) {
  const TempDir dir("annotations-test");
  const std::string path =
      write_scene(dir, R"({"position": [0.12, 0.2, 0.35], "look_at": [0, 0.09, 0], "fov_deg": 50})", "[160, 120]");
  Posed posed(path);
  Scene& scene = *posed.scene;
  scene.output.crop.size = 40;
  scene.output.crop.margin = 0.15;
  render::RenderParts parts = scene.render;
  parts.settings.width = parts.settings.height = 40;
  posed.renderer = std::make_unique<render::Renderer>(posed.geometry, parts);
  int visible = 0;
  g_on_bone = 0;
  for (int f : {1, 5, 9, 14}) {
    render::CameraDesc desc = scene.render.camera;
    desc.window = crop_window(scene, f, desc, 160, 120);
    ASSERT_GT(desc.window.size, 10);
    ASSERT_LT(desc.window.size, 120);  // a real crop, smaller than the frame
    posed.renderer->set_camera(desc);
    visible += check_projection(posed, f);
    const formats::AnnotationRow row = posed.annotate(f);
    EXPECT_EQ(row.width, 40);
    for (int j = 0; j < kJointCount; ++j) {
      EXPECT_NE(row.joints[j].visibility, KeypointVisibility::kOutside) << "frame " << f << " joint " << j;
      EXPECT_GE(row.joints[j].u, 40 * 0.15 / 1.3 - 1e-6);  // the margin on each side of the joints' box
      EXPECT_LE(row.joints[j].u, 40 - 40 * 0.15 / 1.3 + 1e-6);
    }
    const render::Camera full(scene.render.camera, 160, 120);
    const render::Intrinsics k =
        render::cropped(render::intrinsics(full, 160, 120), {desc.window.x0, desc.window.y0, desc.window.size, 40});
    EXPECT_NEAR(row.fx, k.fx, 1e-9);
    EXPECT_NEAR(row.cx, k.cx, 1e-9);
    EXPECT_NEAR(row.cy, k.cy, 1e-9);
    // The EXR's world-to-NDC of the crop agrees with K: NDC x = 2 u / width - 1, y = 1 - 2 v / height.
    const Imath::M44d ndc = posed.renderer->camera().world_to_ndc();
    const Imath::V3d& w = row.joints[9].world;
    const Imath::V4d c = Imath::V4d(w.x, w.y, w.z, 1) * ndc;
    EXPECT_NEAR((c.x / c.w + 1) * 20, row.joints[9].u, 1e-6);
    EXPECT_NEAR((1 - c.y / c.w) * 20, row.joints[9].v, 1e-6);
  }
  EXPECT_GT(visible, 40);
  EXPECT_GT(g_on_bone, visible / 2) << visible;
}

}  // namespace
}  // namespace gt::pipeline
