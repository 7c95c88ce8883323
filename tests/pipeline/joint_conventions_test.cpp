// Joints by name, not by nesting (issue 13 deliverable 1): the same hand posed alike whether its joints
// nest, sit flat under an armature, carry OpenXR-style or mapped names, or use +Y-along-bone local axes;
// a mirrored (left) hand posed as the mirror image by the same library; errors naming node and problem.
#include "common/input_error.h"
#include "decode/decoding_library.h"
#include "decode/stream_decoder.h"
#include "formats/gltf_file.h"
#include "formats/gltf_skeleton.h"
#include "hand/joint_frames.h"
#include "motion/gesture_library.h"

#include <Imath/ImathMatrixAlgo.h>
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cmath>

namespace gt::formats {
namespace {

const std::string kModel = GT_SOURCE_DIR "/models/hand-bones.glb";
const std::string kGestures = GT_SOURCE_DIR "/models/gestures.json";

Imath::V3d pos_of(const Imath::M44d& m) { return {m[3][0], m[3][1], m[3][2]}; }

// The shipped model with every joint node moved directly under one "Armature" node (scaled by
// `armature_scale`), keeping each joint's world transform; bone meshes stay under their joints.
tinygltf::Model flattened(double armature_scale = 1.0) {
  tinygltf::Model m = load_gltf_model(kModel);
  const HandSkeletonGltf h = skeleton_from_gltf(m, kModel);
  std::vector<bool> is_joint(m.nodes.size(), false);
  for (int n : h.node) is_joint[n] = true;
  for (auto& n : m.nodes) std::erase_if(n.children, [&](int c) { return is_joint[c]; });
  tinygltf::Node arm;
  arm.name = "Armature";
  arm.scale = {armature_scale, armature_scale, armature_scale};
  Imath::M44d inv_arm;
  inv_arm.setScale(Imath::V3d(1 / armature_scale, 1 / armature_scale, 1 / armature_scale));
  for (int j = 0; j < kJointCount; ++j) {
    tinygltf::Node& n = m.nodes[h.node[j]];
    const Imath::M44d local = h.rest_world[j] * inv_arm;
    n.translation.clear();
    n.rotation.clear();
    n.scale.clear();
    n.matrix.assign(&local[0][0], &local[0][0] + 16);
    arm.children.push_back(h.node[j]);
  }
  m.nodes.push_back(arm);
  m.scenes[0].nodes = {static_cast<int>(m.nodes.size()) - 1};
  return m;
}

// A bare joint model (no meshes): joints flat under an armature, world positions `p`, world rotations `r`.
tinygltf::Model bare_hand(const std::array<Imath::V3d, kJointCount>& p, const std::array<Imath::M44d, kJointCount>& r,
                          const std::array<std::string, kJointCount>& names) {
  tinygltf::Model m;
  tinygltf::Node arm;
  arm.name = "Armature";
  for (int j = 0; j < kJointCount; ++j) {
    tinygltf::Node n;
    n.name = names[j];
    Imath::M44d w = r[j];
    w[3][0] = p[j].x, w[3][1] = p[j].y, w[3][2] = p[j].z;
    n.matrix.assign(&w[0][0], &w[0][0] + 16);
    arm.children.push_back(static_cast<int>(m.nodes.size()));
    m.nodes.push_back(n);
  }
  m.nodes.push_back(arm);
  tinygltf::Scene s;
  s.nodes = {kJointCount};
  m.scenes.push_back(s);
  return m;
}

std::array<std::string, kJointCount> webxr_names() {
  std::array<std::string, kJointCount> n;
  for (int j = 0; j < kJointCount; ++j) n[j] = kJointNames[j];
  return n;
}

// Local +Y along each bone, local X the flexion axis's opposite... any roll: the Blender convention.
std::array<Imath::M44d, kJointCount> y_along_bone(const std::array<Imath::M44d, kJointCount>& webxr) {
  std::array<Imath::M44d, kJointCount> out;
  for (int j = 0; j < kJointCount; ++j) {
    const Imath::M44d& f = webxr[j];
    const Imath::V3d x(f[0][0], f[0][1], f[0][2]), y(f[1][0], f[1][1], f[1][2]), z(f[2][0], f[2][1], f[2][2]);
    const Imath::V3d ny = -z;            // along the bone
    const double roll = 0.37 * j + 0.2;  // arbitrary roll about the bone
    const Imath::V3d nx = x * std::cos(roll) + y * std::sin(roll);
    const Imath::V3d nz = nx.cross(ny);
    out[j] = Imath::M44d(nx.x, nx.y, nx.z, 0, ny.x, ny.y, ny.z, 0, nz.x, nz.y, nz.z, 0, 0, 0, 0, 1);
  }
  return out;
}

std::array<Imath::V3d, kJointCount> shipped_positions() {
  const tinygltf::Model m = load_gltf_model(kModel);
  const HandSkeletonGltf h = skeleton_from_gltf(m, kModel);
  std::array<Imath::V3d, kJointCount> p;
  for (int j = 0; j < kJointCount; ++j) p[j] = pos_of(h.rest_world[j]);
  return p;
}

void expect_same_poses(const Skeleton& a, const Skeleton& b, const std::string& what, double tol = 1e-9) {
  const auto lib = motion::load_gesture_library(kGestures);
  for (const auto& g : lib.gestures()) {
    const BonePose pa = a.solve(g.pose), pb = b.solve(g.pose);
    for (int j = 0; j < kJointCount; ++j)
      EXPECT_NEAR((pa.position[j] - pb.position[j]).length(), 0.0, tol)
          << what << ": " << g.name << " " << kJointNames[j];
  }
}

decode::Landmarks landmarks(const BonePose& p) {
  decode::Landmarks l;
  for (int i = 0; i < decode::kLandmarks; ++i) l[i] = p.position[landmark_joint(i)];
  return l;
}

TEST(JointConventions, ShippedModelKeepsItsOwnFrames) {
  const tinygltf::Model m = load_gltf_model(kModel);
  const HandSkeletonGltf h = skeleton_from_gltf(m, kModel);
  EXPECT_TRUE(h.file_frames) << "hand-bones.glb follows WebXR: its frames are used as they are";
  // Its extras say "right", but with the palm toward +Z and fingers +Y its thumb is on -X: radial x
  // distal points dorsal, the chirality of a left hand (a right hand palm down, fingers away, has its
  // thumb on the left: radial x distal = palmar). Poses do not depend on it (spread follows the thumb).
  EXPECT_EQ(h.side, HandSide::Left);
}

TEST(JointConventions, FlatUnderArmatureAndScaledHelperPoseExactlyAsNested) {
  const tinygltf::Model nested_m = load_gltf_model(kModel);
  const HandSkeletonGltf nested = skeleton_from_gltf(nested_m, kModel);
  for (double s : {1.0, 0.01}) {
    const tinygltf::Model flat_m = flattened(s);
    const HandSkeletonGltf flat = skeleton_from_gltf(flat_m, "flat.glb");
    EXPECT_TRUE(flat.file_frames);
    expect_same_poses(nested.skeleton, flat.skeleton, "flat, armature scale " + std::to_string(s), 1e-12);
  }
}

TEST(JointConventions, OpenXrNamesAnyCaseAndSideSuffixes) {
  const char* openxr[kJointCount] = {"Wrist_R",
                                     "thumb_metacarpal_r",
                                     "THUMB_PROXIMAL.R",
                                     "Thumb_Distal_R",
                                     "thumb_tip.r",
                                     "index_metacarpal_R",
                                     "index_proximal_R",
                                     "index_intermediate_R",
                                     "index_distal_R",
                                     "index_tip_R",
                                     "middle_metacarpal_R",
                                     "middle_proximal_R",
                                     "middle_intermediate_R",
                                     "middle_distal_R",
                                     "middle_tip_R",
                                     "ring_metacarpal_R",
                                     "ring_proximal_R",
                                     "ring_intermediate_R",
                                     "ring_distal_R",
                                     "ring_tip_R",
                                     "little_metacarpal_R",
                                     "little_proximal_R",
                                     "little_intermediate_R",
                                     "little_distal_R",
                                     "little_tip_R"};
  tinygltf::Model m = flattened();
  const HandSkeletonGltf ref = skeleton_from_gltf(m, "ref.glb");
  for (int j = 0; j < kJointCount; ++j) m.nodes[ref.node[j]].name = openxr[j];
  tinygltf::Node palm;  // an OpenXR palm joint is allowed and ignored
  palm.name = "Palm_R";
  m.nodes.push_back(palm);
  m.nodes[m.scenes[0].nodes[0]].children.push_back(static_cast<int>(m.nodes.size()) - 1);
  const HandSkeletonGltf h = skeleton_from_gltf(m, "openxr.glb");
  for (int j = 0; j < kJointCount; ++j) EXPECT_EQ(h.node[j], ref.node[j]) << openxr[j];
  expect_same_poses(ref.skeleton, h.skeleton, "OpenXR names", 0.0);
  EXPECT_EQ(parse_joint_name("pinky_tip.L")->joint, 24);
  EXPECT_EQ(parse_joint_name("pinky_tip.L")->side, HandSide::Left);
  EXPECT_EQ(parse_joint_name("Index-Finger-Phalanx-Distal")->joint, 8);
  EXPECT_FALSE(parse_joint_name("Bone.012"));
  EXPECT_FALSE(parse_joint_name("index_finger"));
}

TEST(JointConventions, YAlongBoneHandPosesAndDecodesLikeAWebXrHand) {
  const auto p = shipped_positions();
  const JointFrames f = derive_joint_frames(p);
  const tinygltf::Model webxr_m = bare_hand(p, f.rotation, webxr_names());
  const tinygltf::Model blender_m = bare_hand(p, y_along_bone(f.rotation), webxr_names());
  const HandSkeletonGltf webxr = skeleton_from_gltf(webxr_m, "webxr.glb");
  const HandSkeletonGltf blender = skeleton_from_gltf(blender_m, "blender.glb");
  EXPECT_TRUE(webxr.file_frames);
  EXPECT_FALSE(blender.file_frames) << "+Y-along-bone frames are not WebXR: axes come from the positions";
  expect_same_poses(webxr.skeleton, blender.skeleton, "+Y along bone", 1e-9);
  // The node frames differ; the rest pose maps back to each file's own node rotation.
  for (int j = 0; j < kJointCount; ++j) {
    const Imath::M44d node_rot = blender.node_from_joint[j] * blender.skeleton.rest_pose().world[j];
    Imath::M44d want = blender.rest_world[j];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(node_rot[r][c], want[r][c], 1e-9) << kJointNames[j];
  }
  // Same joint angles in, same decoded label out, for every gesture of the library.
  const auto lib = motion::load_gesture_library(kGestures);
  const auto dec = decode::load_decoding_library(GT_SOURCE_DIR "/models/decoding.json");
  for (const auto& g : lib.gestures()) {
    const std::string a = decode::decode_snapshot(dec, landmarks(webxr.skeleton.solve(g.pose))).label;
    const std::string b = decode::decode_snapshot(dec, landmarks(blender.skeleton.solve(g.pose))).label;
    EXPECT_EQ(a, b) << g.name;
  }
}

TEST(JointConventions, LeftHandIsTheMirrorImageUnderTheSameLibrary) {
  const auto p = shipped_positions();
  std::array<Imath::V3d, kJointCount> q;
  for (int j = 0; j < kJointCount; ++j) q[j] = Imath::V3d(-p[j].x, p[j].y, p[j].z);
  const JointFrames fr = derive_joint_frames(p), fl = derive_joint_frames(q);
  EXPECT_EQ(fr.side, HandSide::Left);  // see ShippedModelKeepsItsOwnFrames
  EXPECT_EQ(fl.side, HandSide::Right);
  auto names_l = webxr_names();
  for (auto& n : names_l) n += "_L";
  const tinygltf::Model rm = bare_hand(p, y_along_bone(fr.rotation), webxr_names());
  const tinygltf::Model lm = bare_hand(q, y_along_bone(fl.rotation), names_l);
  const HandSkeletonGltf right = skeleton_from_gltf(rm, "right.glb"), left = skeleton_from_gltf(lm, "left.glb");
  EXPECT_EQ(left.side, HandSide::Right);  // by geometry, whatever the "_L" suffix says
  const auto lib = motion::load_gesture_library(kGestures);
  const auto dec = decode::load_decoding_library(GT_SOURCE_DIR "/models/decoding.json");
  for (const auto& g : lib.gestures()) {
    const BonePose a = right.skeleton.solve(g.pose), b = left.skeleton.solve(g.pose);
    for (int j = 0; j < kJointCount; ++j) {
      const Imath::V3d mirrored(-a.position[j].x, a.position[j].y, a.position[j].z);
      EXPECT_NEAR((mirrored - b.position[j]).length(), 0.0, 1e-9) << g.name << " " << kJointNames[j];
    }
    EXPECT_EQ(decode::decode_snapshot(dec, landmarks(a)).label, decode::decode_snapshot(dec, landmarks(b)).label)
        << g.name;
  }
}

TEST(JointConventions, JointMapNamesAnyNodes) {
  tinygltf::Model m = flattened();
  const HandSkeletonGltf ref = skeleton_from_gltf(m, "ref.glb");
  std::vector<JointMapEntry> map;
  for (int j = 0; j < kJointCount; ++j) {
    m.nodes[ref.node[j]].name = "Bone." + std::to_string(100 + j);
    map.push_back({"Bone." + std::to_string(100 + j), j, "scene.json", "/joint_map/Bone." + std::to_string(100 + j)});
  }
  const HandSkeletonGltf h = skeleton_from_gltf(m, "mapped.glb", map);
  expect_same_poses(ref.skeleton, h.skeleton, "joint_map", 0.0);
}

std::string error_of(const tinygltf::Model& m, const std::vector<JointMapEntry>& map = {}) {
  try {
    skeleton_from_gltf(m, "bad.glb", map);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(JointConventions, ErrorsNameNodeAndProblem) {
  tinygltf::Model m = flattened();
  const HandSkeletonGltf ref = skeleton_from_gltf(m, "ref.glb");
  {  // a joint twice: "wrist" and "Wrist_L"
    tinygltf::Model t = m;
    tinygltf::Node extra;
    extra.name = "Wrist_L";
    t.nodes.push_back(extra);
    t.nodes[t.scenes[0].nodes[0]].children.push_back(static_cast<int>(t.nodes.size()) - 1);
    const std::string e = error_of(t);
    EXPECT_NE(e.find("bad.glb"), std::string::npos) << e;
    EXPECT_NE(e.find("joint 'wrist' appears twice"), std::string::npos) << e;
    EXPECT_NE(e.find("'Wrist_L'"), std::string::npos) << e;
  }
  {  // a map naming no node
    const std::string e = error_of(m, {{"Bone.404", 3, "scene.json", "/joint_map/Bone.404"}});
    EXPECT_NE(e.find("scene.json: /joint_map/Bone.404"), std::string::npos) << e;
    EXPECT_NE(e.find("no node named 'Bone.404'"), std::string::npos) << e;
  }
  {  // a map giving a second node the wrist
    tinygltf::Model t = m;
    t.nodes[t.nodes.size() - 1].name = "Armature";
    const std::string e = error_of(t, {{"Armature", 0, "scene.json", "/joint_map/Armature"}});
    EXPECT_NE(e.find("scene.json: /joint_map/Armature"), std::string::npos) << e;
    EXPECT_NE(e.find("appears twice"), std::string::npos) << e;
  }
  {  // a joint missing
    tinygltf::Model t = m;
    t.nodes[ref.node[17]].name = "ring_knuckle";
    const std::string e = error_of(t);
    EXPECT_NE(e.find("missing joint node 'ring-finger-phalanx-intermediate'"), std::string::npos) << e;
  }
}

}  // namespace
}  // namespace gt::formats
