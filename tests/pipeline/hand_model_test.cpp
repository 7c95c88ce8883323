// The shipped hand model as the motion model sees it: 25 WebXR joints from the glTF node tree, rigid
// bones, the library's gestures doing what their names say by forward kinematics (OK's thumb and index
// tips within 15 mm), and a bad model rejected naming the node.
#include "common/input_error.h"
#include "formats/gltf_scene.h"
#include "formats/gltf_skeleton.h"
#include "motion/gesture_library.h"

#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <filesystem>

namespace gt::formats {
namespace {

const std::string kModel = GT_SOURCE_DIR "/models/hand-bones.glb";

TEST(HandModel, ShippedModelGivesA25JointSkeleton) {
  const tinygltf::Model m = load_gltf_model(kModel);
  const HandSkeletonGltf h = skeleton_from_gltf(m, kModel);
  const BonePose rest = h.skeleton.rest_pose();
  for (int j = 0; j < kJointCount; ++j) {
    const Imath::V3d p(h.rest_world[j][3][0], h.rest_world[j][3][1], h.rest_world[j][3][2]);
    EXPECT_NEAR((p - rest.position[j]).length(), 0.0, 1e-9) << kJointNames[j];
  }
  // A hand about 190 mm long: wrist to middle fingertip 170-200 mm.
  const double len = (rest.position[14] - rest.position[0]).length();
  EXPECT_GT(len, 0.16);
  EXPECT_LT(len, 0.20);
}

TEST(HandModel, OkPinchesAndFistCurlsIntoThePalm) {
  const tinygltf::Model m = load_gltf_model(kModel);
  const HandSkeletonGltf h = skeleton_from_gltf(m, kModel);
  const auto lib = motion::load_gesture_library(GT_SOURCE_DIR "/models/gestures.json");
  const BonePose ok = h.skeleton.solve(lib.at("OK").pose);
  const double pinch = (ok.position[4] - ok.position[9]).length();
  EXPECT_LT(pinch, 0.015) << "thumb-index tip distance in OK: " << pinch * 1000 << " mm";
  const BonePose rest = h.skeleton.rest_pose();
  const BonePose fist = h.skeleton.solve(lib.at("fist").pose);
  // Curled fingertips end far closer to the wrist than extended ones, and on the palm side.
  const Imath::V3d palm_normal = [&] {
    Imath::M44d w = rest.world[11];
    return -Imath::V3d(w[1][0], w[1][1], w[1][2]);  // -Y of the middle MCP frame: palmar
  }();
  for (int tip : {9, 14, 19, 24}) {
    EXPECT_LT((fist.position[tip] - fist.position[0]).length(), 0.6 * (rest.position[tip] - rest.position[0]).length());
    EXPECT_GT((fist.position[tip] - rest.position[tip - 3]).dot(palm_normal), 0.0) << kJointNames[tip];
  }
}

TEST(HandModel, ScaledModelKeepsAnglesAndScalesLengths) {
  tinygltf::Model m = load_gltf_model(kModel);
  const HandSkeletonGltf base = skeleton_from_gltf(m, kModel);
  // Wrap the scene's roots in a scaled node: bone lengths scale, gestures keep their angles.
  tinygltf::Node root;
  root.name = "scaled-root";
  root.scale = {0.7, 0.7, 0.7};
  root.children = m.scenes[m.defaultScene < 0 ? 0 : m.defaultScene].nodes;
  m.nodes.push_back(root);
  m.scenes[m.defaultScene < 0 ? 0 : m.defaultScene].nodes = {static_cast<int>(m.nodes.size() - 1)};
  const HandSkeletonGltf small = skeleton_from_gltf(m, "scaled.glb");
  const auto lib = motion::load_gesture_library(GT_SOURCE_DIR "/models/gestures.json");
  for (const auto& g : lib.gestures()) {
    const BonePose a = base.skeleton.solve(g.pose), b = small.skeleton.solve(g.pose);
    for (int j = 1; j < kJointCount; ++j) {
      const Imath::V3d da = a.position[j] - a.position[0], db = b.position[j] - b.position[0];
      EXPECT_NEAR((db - da * 0.7).length(), 0.0, 1e-9) << g.name << " " << kJointNames[j];
    }
  }
}

TEST(HandModel, MissingJointIsRejectedNamingIt) {
  tinygltf::Model m = load_gltf_model(kModel);
  for (auto& n : m.nodes)
    if (n.name == "ring-finger-phalanx-distal") n.name = "ring-knuckle";  // ("ring-distal" is the OpenXR name)
  try {
    skeleton_from_gltf(m, "broken.glb");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ring-finger-phalanx-distal"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("broken.glb"), std::string::npos);
  }
}

TEST(HandModel, ZeroLengthJointIsRejectedNamingIt) {
  tinygltf::Model m = load_gltf_model(kModel);
  for (auto& n : m.nodes)
    if (n.name == "middle-finger-phalanx-intermediate") {
      n.translation = {0, 0, 0};
      n.matrix.clear();
    }
  try {
    skeleton_from_gltf(m, "zero.glb");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("middle-finger-phalanx-intermediate"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("zero length"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gt::formats
