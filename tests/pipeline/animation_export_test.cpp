// Tests of the animated glTF export (issue 5): the exported GLB, read back with tinygltf and evaluated at
// every key (node world transforms rebuilt from the keys), puts every joint where Skeleton::solve puts it
// for the same frame, also for a hand file with helper nodes, scale and matrix-form joints.
#include "formats/gltf_builder.h"
#include "pipeline/animation_export.h"

#include "formats/gltf_skeleton.h"
#include "pipeline/scene_file.h"

#include "support/temp_dir.h"

#include <gtest/gtest.h>
#include <Imath/ImathMatrixAlgo.h>
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <unistd.h>

namespace gt::pipeline {
namespace {

namespace fs = std::filesystem;

const std::string kHand = std::string(GT_SOURCE_DIR) + "/models/hand-bones.glb";
const std::string kGestures = std::string(GT_SOURCE_DIR) + "/models/gestures.json";

using testing::TempDir;

std::string write_scene(const TempDir& dir, const std::string& hand) {
  const std::string path = dir.file("scene.json");
  std::ofstream(path) << R"({"hand": ")" << hand << R"(", "gestures": ")" << kGestures << R"(",
    "sequence": {"gestures": ["fist", "one", {"gesture": "two", "minor_frames": 5}, "five"],
                 "minor_frames": 4, "hold_frames": 2, "timing": "minimum-jerk"}})";
  return path;
}

std::vector<float> read_floats(const tinygltf::Model& m, int accessor) {
  const auto& a = m.accessors.at(accessor);
  EXPECT_EQ(a.componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);
  const auto& v = m.bufferViews.at(a.bufferView);
  const int comps = tinygltf::GetNumComponentsInType(a.type);
  const size_t stride = v.byteStride ? v.byteStride : comps * sizeof(float);
  std::vector<float> out(a.count * comps);
  const unsigned char* base = m.buffers.at(v.buffer).data.data() + v.byteOffset + a.byteOffset;
  for (size_t i = 0; i < a.count; ++i) std::memcpy(&out[i * comps], base + i * stride, comps * sizeof(float));
  return out;
}

Imath::M44d trs(const std::vector<double>& t, const std::vector<double>& r, const std::vector<double>& s) {
  Imath::M44d S, R, T;
  if (s.size() == 3) S.setScale(Imath::V3d(s[0], s[1], s[2]));
  if (r.size() == 4) R = Imath::Quatd(r[3], r[0], r[1], r[2]).toMatrix44();
  if (t.size() == 3) T.setTranslation(Imath::V3d(t[0], t[1], t[2]));
  return S * R * T;
}

struct Exported {
  tinygltf::Model model;
  std::unique_ptr<Scene> scene;
};

Exported export_and_reload(const TempDir& dir, const std::string& hand) {
  Exported e;
  e.scene = load_scene(write_scene(dir, hand));
  render::RenderParts parts;
  parts.lights.use_studio_rig = false;
  render::PunctualLight light;
  light.name = "test-point";
  light.position = {0.1f, 0.3f, 0.2f};
  light.intensity = 2.0f;
  parts.lights.punctual.push_back(light);
  const std::string glb = dir.file("out.glb");
  e.scene->render = parts;
  formats::write_glb(build_animation_gltf(*e.scene, AnimationExportOptions{}), glb);
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  EXPECT_TRUE(loader.LoadBinaryFromFile(&e.model, &err, &warn, glb)) << err;
  return e;
}

// Every joint of every key against Skeleton::solve; returns the largest error (metres).
double max_joint_error(const Exported& e) {
  const tinygltf::Model& m = e.model;
  EXPECT_EQ(m.animations.size(), 1u);
  const auto& anim = m.animations.at(0);
  EXPECT_GE(anim.channels.size(), static_cast<size_t>(kJointCount));
  std::map<int, std::vector<float>> keys;   // node -> xyzw per key
  std::map<int, std::vector<float>> moves;  // node -> xyz per key (joints flat under an armature)
  std::vector<float> times;
  for (const auto& ch : anim.channels) {
    EXPECT_TRUE(ch.target_path == "rotation" || ch.target_path == "translation") << ch.target_path;
    const auto& smp = anim.samplers.at(ch.sampler);
    EXPECT_EQ(smp.interpolation, "LINEAR");
    times = read_floats(m, smp.input);
    (ch.target_path == "rotation" ? keys : moves)[ch.target_node] = read_floats(m, smp.output);
  }
  EXPECT_EQ(keys.size(), static_cast<size_t>(kJointCount));
  const int frames = e.scene->sequence.frame_count();
  EXPECT_EQ(times.size(), static_cast<size_t>(frames));
  std::vector<int> parent(m.nodes.size(), -1);
  for (size_t i = 0; i < m.nodes.size(); ++i)
    for (int c : m.nodes[i].children) parent[c] = static_cast<int>(i);
  std::map<std::string, int> node_of;
  for (size_t i = 0; i < m.nodes.size(); ++i) node_of[m.nodes[i].name] = static_cast<int>(i);

  double worst = 0;
  for (int k = 0; k < frames; ++k) {
    EXPECT_NEAR(times[k], (k + 1) / 24.0, 1e-6);
    std::vector<Imath::M44d> local(m.nodes.size());
    for (size_t i = 0; i < m.nodes.size(); ++i) {
      const auto& n = m.nodes[i];
      if (auto it = keys.find(static_cast<int>(i)); it != keys.end()) {
        EXPECT_TRUE(n.matrix.empty()) << "animated node " << n.name << " uses a matrix";
        const float* q = &it->second[4 * k];
        const double len =
            std::sqrt(double(q[0]) * q[0] + double(q[1]) * q[1] + double(q[2]) * q[2] + double(q[3]) * q[3]);
        EXPECT_NEAR(len, 1.0, 1e-6) << "key " << k << " of " << n.name;
        std::vector<double> t = n.translation;
        if (auto mv = moves.find(static_cast<int>(i)); mv != moves.end())
          t = {mv->second[3 * k], mv->second[3 * k + 1], mv->second[3 * k + 2]};
        local[i] = trs(t, {q[0], q[1], q[2], q[3]}, n.scale);
      } else if (n.matrix.size() == 16) {
        const auto& a = n.matrix;
        local[i] = Imath::M44d(a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8], a[9], a[10], a[11], a[12], a[13],
                               a[14], a[15]);
      } else {
        local[i] = trs(n.translation, n.rotation, n.scale);
      }
    }
    auto world = [&](int i) {
      Imath::M44d w = local[i];
      for (int p = parent[i]; p >= 0; p = parent[p]) w = w * local[p];
      return w;
    };
    const BonePose bones = e.scene->hand.skeleton.solve(e.scene->sequence.pose(k + 1));
    for (int j = 0; j < kJointCount; ++j) {
      const auto it = node_of.find(std::string(kJointNames[j]));
      EXPECT_NE(it, node_of.end()) << kJointNames[j];
      const Imath::M44d w = world(it->second);
      const double err = (Imath::V3d(w[3][0], w[3][1], w[3][2]) - bones.position[j]).length();
      worst = std::max(worst, err);
    }
  }
  return worst;
}

TEST(GltfAnimationExport, JointWorldPositionsMatchSkeletonAtEveryKey) {
  if (!fs::exists(kHand)) GTEST_SKIP() << kHand << " does not exist yet (tools/make_hand_model writes it)";
  TempDir dir("export-test");
  const Exported e = export_and_reload(dir, kHand);
  EXPECT_LT(max_joint_error(e), 1e-5);
  // The poses really move: frame 1 (fist) and the last frame (five) differ by centimetres at the tips.
  const BonePose a = e.scene->hand.skeleton.solve(e.scene->sequence.pose(1));
  const BonePose b = e.scene->hand.skeleton.solve(e.scene->sequence.pose(e.scene->sequence.frame_count()));
  EXPECT_GT((a.position[9] - b.position[9]).length(), 0.02);
}

TEST(GltfAnimationExport, SkinHandFlatUnderArmatureMatchesSkeletonAtEveryKey) {
  // hand-skin.glb: joints flat under an Armature, so joints move by translation channels too; its skin
  // and joints are kept.
  TempDir dir("export-test");
  const Exported e = export_and_reload(dir, std::string(GT_SOURCE_DIR) + "/models/hand-skin.glb");
  EXPECT_LT(max_joint_error(e), 1e-5);
  EXPECT_EQ(e.model.skins.size(), 1u);
  EXPECT_EQ(e.model.skins.at(0).joints.size(), static_cast<size_t>(kJointCount));
}

// The skin benchmark preset (scenes/bench-skin.json, "hand_parts": "skin" and a "skin" material): the export
// carries the hand as the renderer draws it, for Cycles (tools/cycles_render.py): the bone meshes dropped, the
// skinned mesh on a copy of its material with the scene's albedo, roughness and extras.subsurface.
TEST(GltfAnimationExport, SkinSceneExportsTheSkinAloneWithItsSubsurfaceMaterial) {
  const auto scene = load_scene(std::string(GT_SOURCE_DIR) + "/scenes/bench-skin.json");
  const tinygltf::Model m = build_animation_gltf(*scene, AnimationExportOptions{});
  int skinned = 0, rigid_hand_meshes = 0;
  for (const tinygltf::Node& n : m.nodes) {
    if (n.mesh < 0) continue;
    if (n.skin >= 0) {
      ++skinned;
      for (const tinygltf::Primitive& prim : m.meshes.at(n.mesh).primitives) {
        const tinygltf::Material& mat = m.materials.at(prim.material);
        ASSERT_TRUE(mat.extras.Has("subsurface")) << mat.name;
        const tinygltf::Value& sss = mat.extras.Get("subsurface");
        EXPECT_NEAR(sss.Get("radius_mm").Get(0).GetNumberAsDouble(), 3.67, 1e-5);
        EXPECT_NEAR(sss.Get("radius_mm").Get(1).GetNumberAsDouble(), 1.37, 1e-5);
        EXPECT_NEAR(sss.Get("radius_mm").Get(2).GetNumberAsDouble(), 0.68, 1e-5);
        EXPECT_NEAR(sss.Get("ior").GetNumberAsDouble(), 1.4, 1e-6);
        EXPECT_NEAR(mat.pbrMetallicRoughness.baseColorFactor.at(1), 0.56, 1e-6);
        EXPECT_NEAR(mat.pbrMetallicRoughness.roughnessFactor, 0.45, 1e-6);
      }
    } else {
      for (const tinygltf::Primitive& prim : m.meshes.at(n.mesh).primitives)
        if (prim.material >= 0 && (m.materials[prim.material].name == "bone" || m.materials[prim.material].name == "carpal"))
          ++rigid_hand_meshes;
    }
  }
  EXPECT_EQ(skinned, 1);
  EXPECT_EQ(rigid_hand_meshes, 0);
  // The scene's own copy of the hand file keeps its bone meshes.
  int bones_in_file = 0;
  for (const tinygltf::Node& n : scene->hand_model.nodes) bones_in_file += n.mesh >= 0 && n.skin < 0;
  EXPECT_GT(bones_in_file, 10);
}

TEST(GltfAnimationExport, HelperNodesScaleAndMatrixJointsStillMatch) {
  if (!fs::exists(kHand)) GTEST_SKIP() << kHand << " does not exist yet (tools/make_hand_model writes it)";
  TempDir dir("export-test");
  tinygltf::TinyGLTF io;
  tinygltf::Model hand;
  std::string err, warn;
  ASSERT_TRUE(io.LoadBinaryFromFile(&hand, &err, &warn, kHand)) << err;
  std::map<std::string, int> node_of;
  for (size_t i = 0; i < hand.nodes.size(); ++i) node_of[hand.nodes[i].name] = static_cast<int>(i);
  // A scaled, rotated root above the wrist.
  tinygltf::Node root;
  root.name = "rig-root";
  root.scale = {0.5, 0.5, 0.5};
  root.rotation = {0.0, 0.3826834, 0.0, 0.9238795};  // 45 deg about Y
  root.translation = {0.1, -0.2, 0.05};
  root.children = hand.scenes[0].nodes;
  hand.nodes.push_back(root);
  hand.scenes[0].nodes = {static_cast<int>(hand.nodes.size()) - 1};
  // A helper with rotation and uniform scale between the wrist and the index metacarpal.
  const int wrist = node_of.at("wrist"), meta = node_of.at("index-finger-metacarpal");
  tinygltf::Node helper;
  helper.name = "index-helper";
  helper.rotation = {0.2588190, 0.0, 0.0, 0.9659258};  // 30 deg about X
  helper.scale = {1.5, 1.5, 1.5};
  helper.translation = {0.002, 0.001, -0.003};
  helper.children = {meta};
  hand.nodes.push_back(helper);
  auto& wc = hand.nodes[wrist].children;
  std::replace(wc.begin(), wc.end(), meta, static_cast<int>(hand.nodes.size()) - 1);
  // A joint given as a matrix (the exporter must write it as TRS to animate it).
  auto& pip = hand.nodes[node_of.at("middle-finger-phalanx-intermediate")];
  Imath::M44d mm = trs(pip.translation, pip.rotation, pip.scale);
  pip.translation.clear();
  pip.rotation.clear();
  pip.scale.clear();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) pip.matrix.push_back(mm[r][c]);
  const std::string modified = dir.file("hand-with-helpers.glb");
  ASSERT_TRUE(io.WriteGltfSceneToFile(&hand, modified, true, true, false, true));

  const Exported e = export_and_reload(dir, modified);
  EXPECT_LT(max_joint_error(e), 1e-5);
  // Scale survives: the index finger is 1.5 x 0.5 = 0.75 times the original, the thumb 0.5 times.
  const auto orig = load_scene(write_scene(dir, kHand));
  EXPECT_NEAR(e.scene->hand.skeleton.bone_length(7) / orig->hand.skeleton.bone_length(7), 0.75, 1e-9);
  EXPECT_NEAR(e.scene->hand.skeleton.bone_length(3) / orig->hand.skeleton.bone_length(3), 0.5, 1e-9);
}

TEST(GltfAnimationExport, MarkersNameEveryArrivalAndDeparture) {
  if (!fs::exists(kHand)) GTEST_SKIP() << kHand << " does not exist yet (tools/make_hand_model writes it)";
  TempDir dir("export-test");
  const Exported e = export_and_reload(dir, kHand);
  const auto& markers = e.model.animations.at(0).extras.Get("markers");
  ASSERT_TRUE(markers.IsArray());
  int arrivals = 0, departures = 0;
  // Layout: fist arrives 1, holds to 3; one arrives 3+4=7, holds to 9; two arrives 14, holds to 16; five 20.
  const std::vector<std::pair<int, std::string>> expect = {{1, "arrive"},  {3, "depart"},  {7, "arrive"}, {9, "depart"},
                                                           {14, "arrive"}, {16, "depart"}, {20, "arrive"}};
  ASSERT_EQ(markers.ArrayLen(), expect.size());
  for (size_t i = 0; i < markers.ArrayLen(); ++i) {
    const auto& mk = markers.Get(static_cast<int>(i));
    const std::string ev = mk.Get("event").Get<std::string>();
    arrivals += ev == "arrive";
    departures += ev == "depart";
    EXPECT_EQ(mk.Get("frame").GetNumberAsInt(), expect[i].first) << i;
    EXPECT_EQ(ev, expect[i].second) << i;
    EXPECT_NEAR(mk.Get("time").GetNumberAsDouble(), expect[i].first / 24.0, 1e-12);
  }
  EXPECT_EQ(arrivals, static_cast<int>(e.scene->sequence.steps().size()));
  EXPECT_EQ(departures, arrivals - 1);
  EXPECT_EQ(e.scene->sequence.frame_count(), 22);
  EXPECT_EQ(markers.Get(6).Get("gesture").Get<std::string>(), "five");
  // An arrival frame shows that gesture exactly and the frame before does not; a departure frame still
  // shows it and the next frame does not.
  auto shows = [&](int frame, const std::string& name) {
    const HandPose want = e.scene->library.gestures()[e.scene->library.index_of(name)].pose;
    const HandPose got = e.scene->sequence.pose(frame);
    double d = 0;
    for (int f = 0; f < kFingerCount; ++f)
      for (int k = 0; k < kFlexJointsPerFinger; ++k)
        d = std::max(d, std::abs(want.fingers[f].flex_rad[k] - got.fingers[f].flex_rad[k]));
    return d < 1e-12;
  };
  for (size_t i = 0; i < markers.ArrayLen(); ++i) {
    const auto& mk = markers.Get(static_cast<int>(i));
    const int f = mk.Get("frame").GetNumberAsInt();
    const std::string g = mk.Get("gesture").Get<std::string>();
    EXPECT_TRUE(shows(f, g)) << g << " at " << f;
    if (mk.Get("event").Get<std::string>() == "arrive" && f > 1) {
      EXPECT_FALSE(shows(f - 1, g)) << g << " before " << f;
    }
    if (mk.Get("event").Get<std::string>() == "depart") {
      EXPECT_FALSE(shows(f + 1, g)) << g << " after " << f;
    }
  }
  const auto& scene_extras = e.model.scenes.at(0).extras.Get("gesturetrace");
  EXPECT_EQ(scene_extras.Get("frame_end").GetNumberAsInt(), 22);
  EXPECT_EQ(scene_extras.Get("fps").GetNumberAsDouble(), 24.0);
  // The point light is a KHR_lights_punctual light on a node.
  ASSERT_EQ(e.model.lights.size(), 1u);
  EXPECT_EQ(e.model.lights[0].type, "point");
  EXPECT_DOUBLE_EQ(e.model.lights[0].intensity, 2.0);
}

}  // namespace
}  // namespace gt::pipeline
