// The project's skin hand (models/hand-skin.glb, make_hand_model --skin) through the scene loader
// (issue 13): a closed manifold mesh with consistent normals and normalised weights; skinned at the rest
// pose it equals its bind pose to 1e-6; vertices weighted fully to one joint move rigidly with it; joints
// are the motion model's; the skinned node's own transform is ignored; a skin of no hand joints, joint
// indices out of range, and NaN / negative / all-zero weights are rejected naming the file and field.
#include "common/input_error.h"
#include "formats/gltf_file.h"
#include "formats/gltf_scene.h"
#include "formats/gltf_skeleton.h"
#include "motion/gesture_library.h"
#include "pipeline/skin_pose.h"
#include "render/embree_scene.h"

#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cmath>
#include <ctime>
#include <cstring>
#include <map>

namespace gt::pipeline {
namespace {

const std::string kSkin = GT_SOURCE_DIR "/models/hand-skin.glb";
const std::string kBones = GT_SOURCE_DIR "/models/hand-bones.glb";

struct Loaded {
  tinygltf::Model model;
  formats::HandSkeletonGltf hand;
  render::SceneGeometry geo;
  std::vector<SkinBinding> bindings;
};

Loaded load(tinygltf::Model m, const std::string& path = kSkin) {
  Loaded l;
  l.model = std::move(m);
  l.hand = formats::skeleton_from_gltf(l.model, path);
  l.geo = formats::load_gltf_geometry(l.model, path, Imath::M44d(), &l.hand.node_joint);
  l.bindings = bind_skins(l.model, path, l.hand, l.geo);
  return l;
}

TEST(SkinHand, ClosedSmoothManifoldWithNormalisedWeights) {
  const Loaded l = load(formats::load_gltf_model(kSkin));
  ASSERT_EQ(l.geo.skinned.size(), 1u);
  const render::Mesh& m = l.geo.meshes[l.geo.skinned[0].mesh];
  const size_t tris = m.indices.size() / 3;
  std::printf("skin hand: %zu vertices, %zu triangles\n", m.positions.size(), tris);
  EXPECT_GE(tris, 20000u);
  std::map<std::pair<uint32_t, uint32_t>, int> edges;     // undirected edge -> triangles using it
  std::map<std::pair<uint32_t, uint32_t>, int> directed;  // as wound
  std::vector<Imath::V3f> acc(m.positions.size(), Imath::V3f(0));
  double volume = 0;
  for (size_t t = 0; t < m.indices.size(); t += 3) {
    const uint32_t a = m.indices[t], b = m.indices[t + 1], c = m.indices[t + 2];
    for (auto [x, y] : {std::pair{a, b}, {b, c}, {c, a}}) {
      ++edges[{std::min(x, y), std::max(x, y)}];
      ++directed[{x, y}];
    }
    const Imath::V3f fn = (m.positions[b] - m.positions[a]).cross(m.positions[c] - m.positions[a]);
    acc[a] += fn, acc[b] += fn, acc[c] += fn;
    volume += m.positions[a].dot(m.positions[b].cross(m.positions[c])) / 6.0;
  }
  size_t open = 0, same_way = 0;
  for (const auto& [e, n] : edges) open += n != 2;
  for (const auto& [e, n] : directed) same_way += n != 1;
  std::printf("edges: %zu, not shared by exactly two triangles: %zu, wound the same way twice: %zu; volume %.1f cm3\n",
              edges.size(), open, same_way, volume * 1e6);
  // Closed: a subsurface walk must not leave through a hole. The generator's grid once clipped the thumb's
  // tip and the wrist stub (148 open edges): walks escaped there and the thumb tip rendered dark.
  EXPECT_EQ(open, 0u) << "every edge shared by exactly two triangles";
  EXPECT_EQ(same_way, 0u) << "the two triangles of an edge wound oppositely (orientable, consistent)";
  EXPECT_GT(volume, 150e-6) << "outward winding encloses the hand (a right hand is 300-450 cm3)";
  EXPECT_LT(volume, 600e-6);
  size_t flipped = 0;
  for (size_t v = 0; v < m.positions.size(); ++v) flipped += acc[v].dot(m.normals[v]) < 0;
  EXPECT_EQ(flipped, 0u) << "vertex normals agree with the winding";
  for (size_t v = 0; v < m.skin.vertex_count(); ++v) {
    double s = 0;
    for (int k = 0; k < m.skin.per_vertex; ++k) s += m.skin.weight[v * m.skin.per_vertex + k];
    ASSERT_NEAR(s, 1.0, 1e-6) << v;
  }
}

TEST(SkinHand, RestPoseIsTheBindPoseAndFullWeightsMoveRigidly) {
  Loaded l = load(formats::load_gltf_model(kSkin));
  const render::Mesh& m = l.geo.meshes[l.geo.skinned[0].mesh];
  std::vector<Imath::V3f> p, n;
  const BonePose rest = l.hand.skeleton.rest_pose();
  pose_skinned_instance(l.geo, l.bindings, 0, rest, render::SkinningMethod::Linear, p, n);
  double worst = 0;
  for (size_t v = 0; v < p.size(); ++v) worst = std::max(worst, double((p[v] - m.positions[v]).length()));
  EXPECT_LT(worst, 1e-6) << "rest pose vs bind pose, m";
  const auto lib = motion::load_gesture_library(GT_SOURCE_DIR "/models/gestures.json");
  for (const char* g : {"fist", "OK", "two"}) {
    const BonePose pose = l.hand.skeleton.solve(lib.at(g).pose);
    for (render::SkinningMethod method : {render::SkinningMethod::Linear, render::SkinningMethod::DualQuaternion}) {
      pose_skinned_instance(l.geo, l.bindings, 0, pose, method, p, n);
      size_t rigid = 0;
      double err = 0;
      for (size_t v = 0; v < p.size(); ++v) {
        const int k0 = 0;
        if (m.skin.weight[v * m.skin.per_vertex + k0] < 1.0f) continue;
        const int j = l.bindings[0].follow[m.skin.joint[v * m.skin.per_vertex + k0]];
        // Rigid with joint j: its coordinates in j's frame are those of the rest pose.
        Imath::V3d a, b;
        rest.world[j].inverse().multVecMatrix(Imath::V3d(m.positions[v].x, m.positions[v].y, m.positions[v].z), a);
        pose.world[j].inverse().multVecMatrix(Imath::V3d(p[v].x, p[v].y, p[v].z), b);
        err = std::max(err, (a - b).length());
        ++rigid;
      }
      EXPECT_GT(rigid, 1000u) << g;
      EXPECT_LT(err, 1e-6) << g << ": a vertex weighted 100% to one joint moves rigidly with it";
    }
  }
}

TEST(SkinHand, SkinnedNodeTransformIsIgnored) {
  tinygltf::Model m = formats::load_gltf_model(kSkin);
  const Loaded a = load(m);
  for (auto& nd : m.nodes)
    if (nd.skin >= 0) nd.translation = {1.0, 2.0, 3.0}, nd.scale = {2, 2, 2};
  const Loaded b = load(m);
  std::vector<Imath::V3f> pa, pb, n;
  const BonePose rest = a.hand.skeleton.rest_pose();
  pose_skinned_instance(a.geo, a.bindings, 0, rest, render::SkinningMethod::Linear, pa, n);
  pose_skinned_instance(b.geo, b.bindings, 0, rest, render::SkinningMethod::Linear, pb, n);
  EXPECT_EQ(pa, pb);
}

std::string error_of(const tinygltf::Model& m) {
  try {
    load(m, "bad.glb");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// Overwrite one float / byte of an accessor's element in the GLB buffer.
unsigned char* element(tinygltf::Model& m, int accessor, size_t i, size_t elem_bytes) {
  const auto& a = m.accessors[accessor];
  const auto& v = m.bufferViews[a.bufferView];
  const size_t stride = v.byteStride ? v.byteStride : elem_bytes;
  return m.buffers[v.buffer].data.data() + v.byteOffset + a.byteOffset + i * stride;
}

TEST(SkinHand, BadSkinsAreRejectedNamingFileAndField) {
  const tinygltf::Model good = formats::load_gltf_model(kSkin);
  int prim_mesh = -1;
  for (size_t i = 0; i < good.nodes.size(); ++i)
    if (good.nodes[i].skin >= 0) prim_mesh = good.nodes[i].mesh;
  ASSERT_GE(prim_mesh, 0);
  const auto& attrs = good.meshes[prim_mesh].primitives[0].attributes;
  const int joints = attrs.at("JOINTS_0"), weights = attrs.at("WEIGHTS_0");
  {
    tinygltf::Model m = good;
    element(m, joints, 7, 4)[0] = 200;  // the skin has 25 joints
    const std::string e = error_of(m);
    EXPECT_NE(e.find("bad.glb"), std::string::npos) << e;
    EXPECT_NE(e.find("names joint 200 but skin 0 has 25"), std::string::npos) << e;
  }
  for (float bad : {NAN, -0.5f}) {
    tinygltf::Model m = good;
    std::memcpy(element(m, weights, 11, 16), &bad, 4);
    const std::string e = error_of(m);
    EXPECT_NE(e.find("bad.glb: /accessors/" + std::to_string(weights)), std::string::npos) << e;
    EXPECT_NE(e.find("element 11"), std::string::npos) << e;
  }
  {
    tinygltf::Model m = good;
    std::memset(element(m, weights, 5, 16), 0, 16);
    const std::string e = error_of(m);
    EXPECT_NE(e.find("WEIGHTS_0"), std::string::npos) << e;
    EXPECT_NE(e.find("vertex 5 has weights that sum to zero"), std::string::npos) << e;
  }
  {  // a skin over nodes that are no hand joints
    tinygltf::Model m = good;
    tinygltf::Node helper;
    helper.name = "Bone.999";
    m.nodes.push_back(helper);
    m.scenes[0].nodes.push_back(static_cast<int>(m.nodes.size()) - 1);
    m.skins[0].joints.assign(m.skins[0].joints.size(), static_cast<int>(m.nodes.size()) - 1);
    const std::string e = error_of(m);
    EXPECT_NE(e.find("bad.glb: /skins/0"), std::string::npos) << e;
    EXPECT_NE(e.find("is a hand joint"), std::string::npos) << e;
  }
}

TEST(SkinHand, SameSkeletonAsTheBoneHand) {
  // The skin hand's joints are hand-bones.glb's, flat under an Armature: the same poses exactly.
  const Loaded s = load(formats::load_gltf_model(kSkin));
  const tinygltf::Model bm = formats::load_gltf_model(kBones);
  const formats::HandSkeletonGltf b = formats::skeleton_from_gltf(bm, kBones);
  const auto lib = motion::load_gesture_library(GT_SOURCE_DIR "/models/gestures.json");
  for (const auto& g : lib.gestures()) {
    const BonePose ps = s.hand.skeleton.solve(g.pose), pb = b.skeleton.solve(g.pose);
    for (int j = 0; j < kJointCount; ++j)
      EXPECT_NEAR((ps.position[j] - pb.position[j]).length(), 0.0, 1e-8) << g.name << " " << kJointNames[j];
  }
}

}  // namespace
}  // namespace gt::pipeline

namespace gt::pipeline {
namespace {

// Not a pass/fail test: the per-frame cost of a skinned hand (skinning at 2 motion steps + Embree vertex
// update and top-level rebuild), CPU time of this process (all threads) per frame, printed for the README.
TEST(SkinHand, MeasurePerFrameUpdate) {
  Loaded l = load(formats::load_gltf_model(kSkin));
  render::SceneGeometry geo = l.geo;
  geo.instances.clear();  // hand_parts "skin": the skin alone
  for (const auto& s : geo.skinned) {
    render::MeshInstance inst;
    inst.mesh = s.mesh;
    inst.deforms = true;
    geo.instances.push_back(inst);
  }
  const size_t inst = geo.instances.size() - 1;
  render::EmbreeDevice device;
  render::TracingScene scene(device, geo);
  std::vector<std::vector<Imath::M44d>> xf(geo.instances.size());
  for (size_t i = 0; i < geo.instances.size(); ++i) xf[i] = {Imath::M44d()};
  const auto lib = motion::load_gesture_library(GT_SOURCE_DIR "/models/gestures.json");
  const int frames = 20;
  std::vector<std::vector<Imath::V3f>> p(2), n(2);
  for (render::SkinningMethod method : {render::SkinningMethod::Linear, render::SkinningMethod::DualQuaternion}) {
    double skin_s = 0, embree_s = 0;
    for (int f = 0; f < frames; ++f) {
      const HandPose a = lib.gestures()[f % lib.size()].pose, b = lib.gestures()[(f + 1) % lib.size()].pose;
      const std::clock_t c0 = std::clock();
      for (int s = 0; s < 2; ++s)
        pose_skinned_instance(geo, l.bindings, 0, l.hand.skeleton.solve(s == 0 ? a : b), method, p[s], n[s]);
      const std::clock_t c1 = std::clock();
      scene.set_deformed_vertices(static_cast<int>(inst), p, n);
      scene.set_instance_transforms(xf);
      const std::clock_t c2 = std::clock();
      skin_s += double(c1 - c0) / CLOCKS_PER_SEC;
      embree_s += double(c2 - c1) / CLOCKS_PER_SEC;
    }
    std::printf("per frame (%zu triangles, 2 motion steps, %s): skinning %.2f ms, Embree update + commit %.2f ms CPU\n",
                geo.meshes[geo.skinned[0].mesh].indices.size() / 3,
                method == render::SkinningMethod::Linear ? "LBS" : "DQS", 1e3 * skin_s / frames,
                1e3 * embree_s / frames);
  }
}

}  // namespace
}  // namespace gt::pipeline
