// make_hand_model: writes the default skeletal hand (models/hand-bones.glb) or the studio backdrop
// (models/backdrop.glb). The node tree is the 25 WebXR joints in rest pose (docs/reference/hand-kinematics.md §1-§2,
// §6-§7), each bone mesh a "<joint>.bone" child (§3 diameters, Buryanov bone lengths); output is
// byte-reproducible. --check-poses reloads the file through gt::formats::skeleton_from_gltf and checks the
// fist, tuck and OK poses of §5 with gt::Skeleton; --preview writes a PNG to look at.
#include "hand_model_bone_mesh.h"
#include "common/math.h"
#include "hand_model_gltf.h"
#include "hand_model_layout.h"
#include "hand_model_preview.h"
#include "hand_model_skin.h"

#include "hand/skeleton.h"
#include "formats/atomic_file.h"
#include "formats/gltf_scene.h"
#include "formats/gltf_skeleton.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <map>

namespace gt::handmodel {
namespace {

using V = Imath::V3d;

// Quaternion (x, y, z, w) of the rotation whose columns are the axes a, b, c (Shepperd's method).
void quat_from_axes(const V& a, const V& b, const V& c, double q[4]) {
  const double m[3][3] = {{a.x, b.x, c.x}, {a.y, b.y, c.y}, {a.z, b.z, c.z}};
  const double tr = m[0][0] + m[1][1] + m[2][2];
  double x, y, z, w;
  if (tr > 0) {
    const double s = 2 * std::sqrt(1 + tr);
    w = s / 4;
    x = (m[2][1] - m[1][2]) / s;
    y = (m[0][2] - m[2][0]) / s;
    z = (m[1][0] - m[0][1]) / s;
  } else if (m[0][0] > m[1][1] && m[0][0] > m[2][2]) {
    const double s = 2 * std::sqrt(1 + m[0][0] - m[1][1] - m[2][2]);
    w = (m[2][1] - m[1][2]) / s;
    x = s / 4;
    y = (m[0][1] + m[1][0]) / s;
    z = (m[0][2] + m[2][0]) / s;
  } else if (m[1][1] > m[2][2]) {
    const double s = 2 * std::sqrt(1 + m[1][1] - m[0][0] - m[2][2]);
    w = (m[0][2] - m[2][0]) / s;
    x = (m[0][1] + m[1][0]) / s;
    y = s / 4;
    z = (m[1][2] + m[2][1]) / s;
  } else {
    const double s = 2 * std::sqrt(1 + m[2][2] - m[0][0] - m[1][1]);
    w = (m[1][0] - m[0][1]) / s;
    x = (m[0][2] + m[2][0]) / s;
    y = (m[1][2] + m[2][1]) / s;
    z = s / 4;
  }
  const double sign = w < 0 ? -1.0 : 1.0, n = std::sqrt(x * x + y * y + z * z + w * w);
  q[0] = sign * x / n;
  q[1] = sign * y / n;
  q[2] = sign * z / n;
  q[3] = sign * w / n;
}

// §3 shaft radii (mm at HB 85) and Buryanov bone lengths (mm), per finger: MC, PP, MP, DP.
struct DigitBones {
  double radius[4];
  double buryanov[4];
};
const DigitBones kDigits[5] = {
    {{4.6, 4.25, 0.0, 3.6}, {46.2, 31.6, 0.0, 21.7}},   {{4.25, 3.9, 3.2, 3.0}, {68.1, 39.8, 22.4, 15.8}},
    {{4.5, 4.0, 3.25, 3.05}, {64.6, 44.6, 26.3, 17.4}}, {{4.1, 3.75, 3.1, 2.9}, {58.0, 41.4, 25.7, 17.3}},
    {{3.75, 3.4, 2.8, 2.6}, {53.7, 32.6, 18.1, 16.0}},
};
// Buryanov's radiographs imply a hand of about 178 mm (middle-ray bones + joints + soft tissue).
constexpr double kBuryanovHandMm = 178.0;
constexpr double kJointGapMm = 1.5;  // visible cartilage gap at each joint

struct BuiltBone {
  int joint;
  MeshData mesh;
  bool carpal = false;
};

// Bone meshes in their joint frames (metres).
std::vector<BuiltBone> build_bones(const HandLayout& L) {
  std::vector<BuiltBone> out;
  const double r_scale = L.sxz() * 1e-3, gap = kJointGapMm * L.sy() * 1e-3;
  const double bury = L.params().hand_length_mm / kBuryanovHandMm * 1e-3;
  for (int f = 0; f < kFingerCount; ++f) {
    const int first = finger_first_joint(f);
    const int nbones = finger_joint_count(f) - 1;  // thumb 3, fingers 4
    double prev_head = 0.0;                        // how far the previous bone's head passes this joint
    for (int b = 0; b < nbones; ++b) {
      const int j = first + b;
      const int slot = (f == 0 && b == 2) ? 3 : b;  // thumb: MC, PP, DP (no middle phalanx)
      const bool distal = b == nbones - 1, metacarpal = b == 0;
      LongBoneSpec s;
      s.shaft_radius = kDigits[f].radius[slot] * r_scale;
      s.start = metacarpal ? gap * 0.5 : prev_head + gap;
      if (metacarpal) {
        s.depth_ratio = 0.92;
        s.palmar_flatten = 0.9;
        s.condyle_notch = 0.12;
        s.dorsal_bow = 0.025;
        s.base_flare = 1.55;
        s.head_flare = 1.5;
        s.base_cap = 0.3;
      } else if (!distal) {
        s.depth_ratio = 0.78;
        s.palmar_flatten = 0.7;
        s.condyle_notch = 0.3;
        s.dorsal_bow = 0.012;
        s.base_flare = 1.5;
        s.head_flare = 1.35;
      } else {
        s.depth_ratio = 0.75;
        s.palmar_flatten = 0.7;
        s.condyle_notch = 0.0;
        s.dorsal_bow = 0.0;
        s.base_flare = 1.45;
        s.head_flare = 1.6;
        s.taper = 0.62;
        s.head_cap = 0.9;
        s.base_cap = 0.3;  // spade tuft
      }
      if (distal) {
        // Tuft ends at the tip joint at most; Buryanov's length where it fits.
        s.end = std::min(s.start + kDigits[f].buryanov[slot] * bury, L.length(j));
      } else {
        // The head's rounded end reaches one head-cap length past the child joint centre, so the head
        // is centred on the joint the next bone turns about.
        const double head = s.head_cap * s.shaft_radius * s.head_flare * s.taper;
        s.end = L.length(j) + head;
        prev_head = head;
      }
      out.push_back({j, make_long_bone(s), false});
    }
  }
  // Carpus (H frame mm at HL 190 / HB 85: x radial, y distal, z palmar): two rows of rounded bones.
  struct Carpal {
    double c[3], s[3], tilt_deg;
  };
  // Proximal row around and below the wrist centre, distal row up to 2 mm short of the metacarpal bases;
  // the trapezium carries the (palmar) thumb CMC.
  const Carpal carpals[] = {
      {{15.0, -1.5, 4.0}, {5.6, 10.0, 6.0}, 45},   // scaphoid
      {{0.0, -7.5, 2.0}, {6.3, 6.3, 7.0}, 0},      // lunate
      {{-13.5, -3.0, 0.0}, {5.5, 5.8, 5.8}, -30},  // triquetrum
      {{-15.0, -2.0, 10.0}, {3.8, 4.3, 3.8}, 0},   // pisiform
      {{16.0, 21.0, 14.5}, {5.6, 6.2, 6.0}, 40},   // trapezium
      {{10.5, 14.5, 0.5}, {3.5, 6.3, 6.0}, 5},     // trapezoid
      {{0.0, 10.5, 1.0}, {6.0, 10.8, 7.0}, 0},     // capitate
      {{-13.8, 12.5, 1.0}, {6.5, 8.8, 7.0}, -8},   // hamate
      {{-12.5, 15.0, 10.0}, {2.4, 4.4, 3.0}, 0},   // hook of hamate
  };
  MeshData carpus;
  int phase = 0;
  for (const Carpal& c : carpals) {
    const double t = c.tilt_deg * kPi / 180.0;
    const Frame& wrist = L.rest()[kWrist];
    carpus.append(make_blob(
        [&](const V& u) {
          const double k = 1.12;  // the table's half-sizes leave the carpus looking sparse; pack it
          const V e(u.x * c.s[0] * k, u.y * c.s[1] * k, u.z * c.s[2] * k);
          const V r(e.x * std::cos(t) + e.y * std::sin(t), -e.x * std::sin(t) + e.y * std::cos(t), e.z);
          return wrist.to_local(L.world_from_hand(V(c.c[0], c.c[1], c.c[2]) + r));
        },
        0.9 * ++phase));
  }
  out.push_back({kWrist, carpus, true});
  return out;
}

const float kBoneColor[4] = {0.80f, 0.74f, 0.62f, 1.0f};
const float kCarpalColor[4] = {0.82f, 0.72f, 0.62f, 1.0f};
const float kBackdropColor[4] = {0.22f, 0.22f, 0.22f, 1.0f};

struct BoneMaterials {
  int bone, carpal;
};
BoneMaterials add_bone_materials(GltfAssembler& g) {
  const int bone = g.add_material("bone", kBoneColor, 0.0, 0.55);
  return {bone, g.add_material("carpal", kCarpalColor, 0.0, 0.6)};
}

// Each bone mesh as a "<joint>.bone" child of its joint's node; returns the triangle count.
size_t attach_bone_meshes(GltfAssembler& g, const std::vector<BuiltBone>& bones,
                          const std::array<int, kJointCount>& node, const BoneMaterials& mat) {
  const double id[4] = {0, 0, 0, 1};
  size_t triangles = 0;
  for (const BuiltBone& b : bones) {
    const std::string name = std::string(kJointNames[b.joint]) + ".bone";
    const int mesh = g.add_mesh(name, b.mesh, b.carpal ? mat.carpal : mat.bone);
    g.add_child(node[b.joint], g.add_node(name, V(0, 0, 0), id, mesh));
    triangles += b.mesh.triangle_count();
  }
  return triangles;
}

// asset.extras of both hands: the parameters they were made with and the joint frame convention.
tinygltf::Value::Object hand_extras(const HandLayout& L) {
  tinygltf::Value::Object extras;
  extras["hand_length_mm"] = tinygltf::Value(L.params().hand_length_mm);
  extras["hand_breadth_mm"] = tinygltf::Value(L.params().hand_breadth_mm);
  extras["handedness"] = tinygltf::Value(std::string(L.params().right ? "right" : "left"));
  extras["joint_frames"] =
      tinygltf::Value(std::string("WebXR: -Z along the bone to the child joint, +Y dorsal, X = Y x Z"));
  return extras;
}

std::string hand_glb(const HandLayout& L, const std::vector<BuiltBone>& bones, size_t* triangles) {
  GltfAssembler g;
  const BoneMaterials mat = add_bone_materials(g);
  const auto& rest = L.rest();
  std::array<int, kJointCount> node{};
  for (int j = 0; j < kJointCount; ++j) {
    double q[4];
    V t;
    if (j == kWrist) {
      t = rest[j].origin;
      quat_from_axes(rest[j].x, rest[j].y, rest[j].z, q);
    } else {
      const Frame& p = rest[joint_parent(j)];
      t = p.to_local(rest[j].origin);
      quat_from_axes(p.dir_to_local(rest[j].x), p.dir_to_local(rest[j].y), p.dir_to_local(rest[j].z), q);
    }
    node[j] = g.add_node(std::string(kJointNames[j]), t, q);
    if (j != kWrist) g.add_child(node[joint_parent(j)], node[j]);
  }
  *triangles = attach_bone_meshes(g, bones, node, mat);
  g.model().asset.extras = tinygltf::Value(hand_extras(L));
  return g.glb({node[kWrist]});
}

// The skin hand (--skin): the 25 WebXR joints flat under one "Armature" node as in the WebXR generic
// hand (world rest transforms as their local TRS), the bone meshes under their joints (a scene shows skin,
// bones or both), and one skinned mesh at the root whose inverse bind matrices undo the joints' rest.
const float kSkinColor[4] = {0.80f, 0.56f, 0.46f, 1.0f};

std::string skin_glb(const HandLayout& L, const std::vector<BuiltBone>& bones, const SkinMesh& skin,
                     size_t* triangles) {
  GltfAssembler g;
  const BoneMaterials mat = add_bone_materials(g);
  const int skin_mat = g.add_material("skin", kSkinColor, 0.0, 0.45);
  const auto& rest = L.rest();
  const double id[4] = {0, 0, 0, 1};
  const int armature = g.add_node("Armature", V(0, 0, 0), id);
  std::array<int, kJointCount> node{};
  std::vector<float> ibm;
  for (int j = 0; j < kJointCount; ++j) {
    double q[4];
    quat_from_axes(rest[j].x, rest[j].y, rest[j].z, q);
    node[j] = g.add_node(std::string(kJointNames[j]), rest[j].origin, q);
    g.add_child(armature, node[j]);
    // Inverse of the joint's world transform (rotation R with columns x, y, z; origin o): R^T, -R^T o;
    // stored column-major for column vectors.
    const Frame& f = rest[j];
    const V ax[3] = {f.x, f.y, f.z};
    // glTF column-major: element (row r, col c) at c*4 + r; inverse rows are the axes.
    float m[16] = {0};
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) m[c * 4 + r] = static_cast<float>(tidy(ax[r][c]));
      m[12 + r] = static_cast<float>(tidy(-ax[r].dot(f.origin)));
    }
    m[15] = 1;
    ibm.insert(ibm.end(), m, m + 16);
  }
  attach_bone_meshes(g, bones, node, mat);
  std::vector<int> joints(node.begin(), node.end());
  const int sk = g.add_skin("hand", joints, ibm);
  const int mesh = g.add_skinned_mesh("hand-skin", skin.mesh, skin.joints, skin.weights, skin_mat);
  const int skin_node = g.add_node("hand-skin", V(0, 0, 0), id, mesh);
  g.model().nodes[skin_node].skin = sk;
  *triangles = skin.mesh.triangle_count();
  tinygltf::Value::Object extras = hand_extras(L);
  extras["hierarchy"] = tinygltf::Value(std::string("joints flat under Armature (as the WebXR generic hand)"));
  g.model().asset.extras = tinygltf::Value(extras);
  return g.glb({armature, skin_node});
}

std::string backdrop_glb(const BackdropSpec& b, size_t* triangles) {
  GltfAssembler g;
  const int mat = g.add_material("backdrop", kBackdropColor, 0.0, 0.9);
  const MeshData m = make_cyclorama(b);
  *triangles = m.triangle_count();
  const double id[4] = {0, 0, 0, 1};
  const int n = g.add_node("backdrop", V(0, 0, 0), id, g.add_mesh("backdrop", m, mat));
  tinygltf::Value::Object extras;
  extras["floor_y_m"] = tinygltf::Value(b.floor_y);
  extras["wall_z_m"] = tinygltf::Value(b.wall_z);
  extras["cove_radius_m"] = tinygltf::Value(b.cove);
  g.model().asset.extras = tinygltf::Value(extras);
  return g.glb({n});
}

// §5 poses in degrees (thumb, index, middle, ring, pinky).
PoseDeg named_pose(const std::string& name) {
  PoseDeg p{};
  auto curl = [&](int f) {
    p[f].flex[0] = 85;
    p[f].flex[1] = 100;
    p[f].flex[2] = 67;
  };
  if (name == "rest") return p;
  if (name == "fist") {
    for (int f = 1; f < 5; ++f) curl(f);
    p[0] = {{20, 50, 40}, -25};
  } else if (name == "ok") {
    p[0] = {{25, 30, 30}, 10};
    p[1] = {{40, 55, 37}, 0};
    p[3].spread = -8;
    p[4].spread = -15;
  } else if (name == "L") {
    for (int f = 2; f < 5; ++f) curl(f);
    p[0].spread = 45;
  } else if (name == "five") {
    p[0].spread = 20;
    p[1].spread = 12;
    p[3].spread = -10;
    p[4].spread = -20;
  } else {
    throw CLI::ValidationError("--preview-pose", "expected rest, fist, ok, L or five");
  }
  return p;
}

HandPose to_hand_pose(const PoseDeg& d) {
  HandPose p;
  for (int f = 0; f < kFingerCount; ++f) {
    for (int k = 0; k < 3; ++k) p.fingers[f].flex_rad[k] = d[f].flex[k] * kPi / 180.0;
    p.fingers[f].spread_rad = d[f].spread * kPi / 180.0;
  }
  return p;
}

V pos(const BonePose& b, int j) { return b.position[j]; }

// Reload the GLB through the project's own loader and check §5 poses with gt::Skeleton.
bool check_poses(const std::string& glb, const HandLayout& L) {
  tinygltf::TinyGLTF io;
  tinygltf::Model model;
  std::string err, warn;
  if (!io.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(glb.data()),
                               static_cast<unsigned>(glb.size())))
    throw std::runtime_error("reloading the GLB failed: " + err);
  const auto sk = formats::skeleton_from_gltf(model, "hand-bones.glb");
  bool ok = true;
  auto report = [&](bool pass, const char* what) {
    std::printf("  [%s] %s\n", pass ? "ok" : "FAIL", what);
    ok = ok && pass;
  };
  // Own FK and the project's FK must agree (same convention).
  double fk_diff = 0;
  for (const char* n : {"fist", "ok", "L"}) {
    const auto mine = solve_pose(L, named_pose(n));
    const BonePose theirs = sk.skeleton.solve(to_hand_pose(named_pose(n)));
    for (int j = 0; j < kJointCount; ++j) fk_diff = std::max(fk_diff, (mine[j].origin - theirs.position[j]).length());
  }
  std::printf("radial_sign %+.0f; max |own FK - gt::Skeleton| %.2e m\n", sk.skeleton.radial_sign(), fk_diff);
  report(fk_diff < 1e-9, "own forward kinematics matches gt::Skeleton");

  const BonePose okp = sk.skeleton.solve(to_hand_pose(named_pose("ok")));
  const double ok_mm = (pos(okp, 4) - pos(okp, 9)).length() * 1e3;
  std::printf("OK pose (thumb 25/30/30 +10, index 40/55/37): thumb-index tip distance %.1f mm\n", ok_mm);
  report(ok_mm <= 15.0, "OK pose closes the pinch within 15 mm");

  const BonePose fist = sk.skeleton.solve(to_hand_pose(named_pose("fist")));
  std::printf("fist (85/100/67; thumb tuck 20/50/40 -25), world mm (palm faces +Z):\n");
  for (int f = 1; f < 5; ++f) {
    const int mcp = flex_joint(f, 0), tip = finger_first_joint(f) + 4;
    const V t = pos(fist, tip), m = pos(fist, mcp);
    std::printf("  %-6s tip (%6.1f %6.1f %6.1f)  tip-MCP: %5.1f distal %5.1f palmar\n",
                std::string(kFingerNames[f]).c_str(), t.x * 1e3, t.y * 1e3, t.z * 1e3, (t.y - m.y) * 1e3,
                (t.z - m.z) * 1e3);
    // In front of the palm (palmar of its knuckle), proximal of the knuckle, not past the carpus.
    const bool pass = t.z - m.z > 0.005 && t.y < m.y && t.y > 0.02;
    report(pass, ("fist: " + std::string(kFingerNames[f]) + " tip curls into the palm, not through the back").c_str());
  }
  const V tt = pos(fist, 4);
  const double front = tt.z - std::max(pos(fist, 7).z, pos(fist, 12).z);
  std::printf("  thumb  tip (%6.1f %6.1f %6.1f)  %.1f mm in front of the index/middle PIPs\n", tt.x * 1e3, tt.y * 1e3,
              tt.z * 1e3, front * 1e3);
  const double radial = L.params().right ? -1.0 : 1.0;  // world X sign of the thumb side
  report(front > 0.004 && (tt.x * radial) < 0.01, "tuck: thumb tip lies over the curled fingers, in front of them");
  const BonePose lp = sk.skeleton.solve(to_hand_pose(named_pose("L")));
  auto angle = [](const V& a, const V& b) {
    return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180 / kPi;
  };
  const BonePose rp = sk.skeleton.rest_pose();
  std::printf("thumb proximal phalanx vs index proximal phalanx: rest %.1f deg, L pose (+45) %.1f deg\n",
              angle(pos(rp, 3) - pos(rp, 2), pos(rp, 7) - pos(rp, 6)),
              angle(pos(lp, 3) - pos(lp, 2), pos(lp, 7) - pos(lp, 6)));
  // The renderer's loader must attach every "<joint>.bone" mesh to that joint.
  const render::SceneGeometry geo = formats::load_gltf_geometry(model, "hand-bones.glb");
  int attached = 0;
  for (const auto& inst : geo.instances)
    if (inst.joint >= 0 && inst.node_name == std::string(kJointNames[inst.joint]) + ".bone") ++attached;
  std::printf(
      "gt::formats::load_gltf_geometry: %zu meshes, %zu instances, %d attached to their joints, %zu materials\n",
      geo.meshes.size(), geo.instances.size(), attached, geo.materials.size());
  report(attached == 20 && geo.instances.size() == 20, "every bone mesh instance hangs on its own joint");
  return ok;
}

// The --preview-view cameras other than "front" (the scene camera): eye, target, vertical fov.
PreviewCamera preview_camera(const std::string& view, bool right) {
  PreviewCamera cam;
  if (view == "close") cam = {{0, 0.09, 0.40}, {0, 0.085, 0}, 30};
  if (view == "finger") cam = {{0.0, 0.16, 0.12}, {0, 0.16, 0}, 30};
  if (view == "side") cam = {{0.40, 0.10, 0.05}, {0, 0.08, 0.02}, 24};
  if (view == "thumb") cam = {{right ? -0.30 : 0.30, 0.14, 0.30}, {0, 0.08, 0.02}, 24};
  return cam;
}

}  // namespace
}  // namespace gt::handmodel

int main(int argc, char** argv) {
  using namespace gt::handmodel;
  CLI::App app{"Write the procedural skeletal hand (WebXR joints + bone meshes) or the studio backdrop as GLB"};
  HandModelParams params;
  std::string handedness = "right", out, preview, preview_pose = "rest", preview_view = "front";
  bool backdrop = false, check = false, skin = false;
  SkinSpec skin_spec;
  app.add_option("--hand-length-mm", params.hand_length_mm, "wrist crease to middle fingertip")
      ->check(CLI::Range(120.0, 260.0));
  app.add_option("--hand-breadth-mm", params.hand_breadth_mm, "breadth across the knuckles")
      ->check(CLI::Range(55.0, 120.0));
  app.add_option("--handedness", handedness, "right or left")->check(CLI::IsMember({"right", "left"}));
  app.add_option("-o,--output", out, "output .glb")->required();
  app.add_flag("--backdrop", backdrop, "write the cyclorama prop instead of the hand");
  app.add_flag("--skin", skin,
               "write the skin hand (skinned mesh over the skeleton, joints flat under an Armature, bones too)");
  double skin_cell_mm = 1.5;
  app.add_option("--skin-cell-mm", skin_cell_mm, "skin surface grid spacing, mm")->check(CLI::Range(0.5, 5.0));
  app.add_flag("--check-poses", check, "reload the hand and check fist / tuck / OK poses; exit 1 on failure");
  app.add_option("--preview", preview, "also write a PNG preview of the hand (and backdrop)");
  app.add_option("--preview-pose", preview_pose, "rest, fist, ok, L or five");
  app.add_option("--preview-view", preview_view, "front (scene camera), close, finger, side or thumb")
      ->check(CLI::IsMember({"front", "close", "finger", "side", "thumb"}));
  CLI11_PARSE(app, argc, argv);
  params.right = handedness == "right";
  try {
    size_t tris = 0;
    if (backdrop) {
      gt::formats::write_text_atomically(out, backdrop_glb(BackdropSpec{}, &tris));
      std::printf("wrote %s: backdrop, %zu triangles\n", out.c_str(), tris);
      return 0;
    }
    const HandLayout layout(params);
    const auto bones = build_bones(layout);
    if (skin) {
      skin_spec.cell_m = skin_cell_mm * 1e-3;
      const SkinMesh sm = make_skin(layout, skin_spec);
      const std::string glb = skin_glb(layout, bones, sm, &tris);
      gt::formats::write_text_atomically(out, glb);
      std::printf(
          "wrote %s: %s skin hand, HL %.1f mm, HB %.1f mm, %zu skin vertices, %zu skin triangles, %zu bone meshes, %zu "
          "bytes\n",
          out.c_str(), handedness.c_str(), params.hand_length_mm, params.hand_breadth_mm, sm.mesh.positions.size(),
          tris, bones.size(), glb.size());
      return 0;
    }
    const std::string glb = hand_glb(layout, bones, &tris);
    gt::formats::write_text_atomically(out, glb);
    std::printf("wrote %s: %s hand, HL %.1f mm, HB %.1f mm, %zu bone meshes, %zu triangles, %zu bytes\n", out.c_str(),
                handedness.c_str(), params.hand_length_mm, params.hand_breadth_mm, bones.size(), tris, glb.size());
    bool ok = true;
    if (check) ok = check_poses(glb, layout);
    if (!preview.empty()) {
      const auto posed = solve_pose(layout, named_pose(preview_pose));
      const MeshData back = make_cyclorama(BackdropSpec{});
      std::vector<PreviewItem> items;
      PreviewCamera cam;
      if (preview_view == "front") items.push_back({&back, Frame{}, {0.35f, 0.35f, 0.35f}});
      if (preview_view != "front") cam = preview_camera(preview_view, params.right);
      for (const auto& b : bones)
        items.push_back(
            {&b.mesh, posed[b.joint], b.carpal ? Imath::V3f(0.82f, 0.70f, 0.6f) : Imath::V3f(0.8f, 0.74f, 0.62f)});
      write_preview_png(preview, items, cam);
      std::printf("wrote preview %s (%s pose, %s view)\n", preview.c_str(), preview_pose.c_str(), preview_view.c_str());
    }
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_hand_model: %s\n", e.what());
    return 2;
  }
}
