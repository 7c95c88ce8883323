// Data-set scenes (pipeline/dataset.h, issue 15): frames are drawn from (seed, frame) alone, so a frame is
// the same whichever frames are drawn with it; draws stay inside their ranges and cover them; gestures
// come from the list, held or along a transition; the camera sits at its drawn distance from the target
// with the drawn roll; the hand transform scales and turns about the wrist; bad sections (reversed
// ranges, zero or negative counts, unknown keys and gestures) are InputErrors naming the field.
#include "pipeline/dataset.h"

#include "common/input_error.h"
#include "common/math.h"
#include "pipeline/frame_pose.h"
#include "pipeline/scene_frames.h"
#include "support/temp_dir.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <set>

namespace gt::pipeline {
namespace {

const std::string kModels = std::string(GT_SOURCE_DIR) + "/models/";

motion::GestureLibrary library() { return motion::load_gesture_library(kModels + "gestures.json"); }

DatasetSpec dataset(const std::string& text, const motion::GestureLibrary& lib) {
  const nlohmann::json j = nlohmann::json::parse(text);
  return parse_dataset(json::root(j, "scene.json"), lib);
}
Randomize randomize(const std::string& text) {
  const nlohmann::json j = nlohmann::json::parse(text);
  return parse_randomize(json::root(j, "scene.json"));
}
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Dataset, FramesDependOnSeedAndFrameOnly) {
  const auto lib = library();
  const DatasetSpec a = dataset(R"({"frames": 500, "seed": 4, "gestures": ["one", "two", "five"],
                                    "moving_fraction": 0.5})",
                                lib);
  std::set<int> seen;
  int moving = 0;
  for (int f = 1; f <= a.frames; ++f) {
    const DatasetFrame d = dataset_frame(a, f);
    seen.insert(d.to);
    EXPECT_TRUE(d.to == lib.index_of("one") || d.to == lib.index_of("two") || d.to == lib.index_of("five"));
    if (!d.held) {
      ++moving;
      EXPECT_NE(d.from, d.to);
      EXPECT_GT(d.progress, 0);
      EXPECT_LT(d.progress, 1);
    } else {
      EXPECT_EQ(d.progress, 1);
    }
    const DatasetFrame again = dataset_frame(a, f);
    EXPECT_EQ(again.from, d.from);
    EXPECT_EQ(again.progress, d.progress);
  }
  EXPECT_EQ(seen.size(), 3u);
  EXPECT_NEAR(moving / 500.0, 0.5, 0.07);
  DatasetSpec b = a;
  b.seed = 5;
  int same = 0;
  for (int f = 1; f <= 100; ++f) same += dataset_frame(a, f).to == dataset_frame(b, f).to;
  EXPECT_LT(same, 60);  // another seed, another data set (1/3 agree by chance)
}

TEST(Dataset, CameraDrawsStayInTheirRanges) {
  const Randomize r = randomize(R"({"seed": 9, "camera": {"target": [0, 0.1, 0], "distance_m": [0.3, 0.5],
      "azimuth_deg": [-60, 60], "elevation_deg": [-10, 40], "roll_deg": [-20, 20], "fov_deg": [30, 40]}})");
  render::CameraDesc base;
  double dmin = 1, dmax = 0, rmin = 90, rmax = -90;
  for (int f = 1; f <= 400; ++f) {
    const render::CameraDesc c = randomized_camera(r, base, f);
    const Imath::V3d to = c.position - Imath::V3d(0, 0.1, 0);
    const double d = to.length();
    dmin = std::min(dmin, d);
    dmax = std::max(dmax, d);
    EXPECT_EQ(c.look_at, Imath::V3d(0, 0.1, 0));
    const double el = std::asin(to.y / d) / kDegToRad, az = std::atan2(to.x, to.z) / kDegToRad;
    EXPECT_GE(el, -10 - 1e-9);
    EXPECT_LE(el, 40 + 1e-9);
    EXPECT_GE(az, -60 - 1e-9);
    EXPECT_LE(az, 60 + 1e-9);
    EXPECT_GE(c.fov_deg, 30);
    EXPECT_LE(c.fov_deg, 40);
    // Roll: the angle between up and world +Y projected off the view axis.
    const Imath::V3d fwd = -to / d, right = fwd.cross(Imath::V3d(0, 1, 0)).normalized();
    const Imath::V3d up0 = right.cross(fwd);
    const double roll = std::atan2(-c.up.dot(right), c.up.dot(up0)) / kDegToRad;
    EXPECT_NEAR(c.up.dot(fwd), 0, 1e-12);
    rmin = std::min(rmin, roll);
    rmax = std::max(rmax, roll);
  }
  EXPECT_GE(dmin, 0.3 - 1e-12);
  EXPECT_LE(dmax, 0.5 + 1e-12);
  EXPECT_LT(dmin, 0.31);  // the draws cover the range
  EXPECT_GT(dmax, 0.49);
  EXPECT_GE(rmin, -20 - 1e-9);
  EXPECT_LE(rmax, 20 + 1e-9);
  EXPECT_LT(rmin, -18);
  EXPECT_GT(rmax, 18);
}

TEST(Dataset, HandTransformTurnsAndScalesAboutTheWrist) {
  const Randomize r = randomize(R"({"seed": 2, "hand_scale": [0.8, 1.2], "wrist_deg": [-30, 30]})");
  const Imath::V3d wrist(0.01, 0.02, 0.03), tip(0.01, 0.21, 0.03);
  for (int f = 1; f <= 50; ++f) {
    const Imath::M44d m = randomized_hand(r, wrist, f);
    EXPECT_NEAR(((wrist * m) - wrist).length(), 0, 1e-12);
    const double len = ((tip * m) - (wrist * m)).length();
    EXPECT_GE(len, 0.19 * 0.8 - 1e-12);
    EXPECT_LE(len, 0.19 * 1.2 + 1e-12);
  }
  EXPECT_EQ(randomized_hand(randomize(R"({"seed": 2})"), wrist, 3), Imath::M44d());
}

TEST(Dataset, BadSections) {
  const auto lib = library();
  EXPECT_NE(error_of([&] { dataset(R"({"frames": -3})", lib); }).find("/frames"), std::string::npos);
  EXPECT_NE(error_of([&] { dataset(R"({"frames": 0})", lib); }).find("/frames"), std::string::npos);
  EXPECT_NE(error_of([&] { dataset(R"({"frames": 5, "gestures": ["nope"]})", lib); }).find("/gestures/0"),
            std::string::npos);
  EXPECT_NE(error_of([&] { dataset(R"({"frames": 5, "gestures": []})", lib); }).find("/gestures"), std::string::npos);
  EXPECT_NE(error_of([&] { dataset(R"({"frames": 5, "framez": 3})", lib); }).find("framez"), std::string::npos);
  EXPECT_NE(error_of([&] { dataset(R"({"frames": 5, "moving_fraction": 1.5})", lib); }).find("/moving_fraction"),
            std::string::npos);
  const std::string reversed = error_of([] { randomize(R"({"camera": {"distance_m": [0.6, 0.3]}})"); });
  EXPECT_NE(reversed.find("/camera/distance_m"), std::string::npos) << reversed;
  EXPECT_NE(reversed.find("reversed"), std::string::npos) << reversed;
  EXPECT_NE(error_of([] { randomize(R"({"camera": {"distance_m": [-1, 0.3]}})"); }).find("/camera/distance_m/0"),
            std::string::npos);
  EXPECT_NE(error_of([] { randomize(R"({"camera": {"distance": [0.3, 0.6]}})"); }).find("distance"), std::string::npos);
  EXPECT_NE(error_of([] { randomize(R"({"hand_scale": [1.1]})"); }).find("/hand_scale"), std::string::npos);
  EXPECT_NE(error_of([] { randomize(R"({"per": "pixel"})"); }).find("/per"), std::string::npos);
  EXPECT_NE(error_of([] { randomize(R"({"albedo": [0.2, 0.8]})"); }).find("albedo"), std::string::npos);
}

TEST(Dataset, SceneFramesAreTheDrawnGestures) {
  const testing::TempDir dir("dataset-test");
  std::ofstream(dir.file("scene.json")) << R"({"hand": ")" << kModels << R"(hand-bones.glb", "gestures": ")" << kModels
                                        << R"(gestures.json", "decoding": ")" << kModels << R"(decoding.json",
    "dataset": {"frames": 40, "seed": 3, "gestures": ["one", "five", "fist"], "moving_fraction": 0.4},
    "randomize": {"seed": 1, "camera": {"distance_m": [0.3, 0.4]}},
    "render": {"resolution": [16, 16], "spp": 1}})";
  const auto scene = load_scene(dir.file("scene.json"));
  ASSERT_EQ(scene->sequence.frame_count(), 40);
  ASSERT_TRUE(camera_varies(*scene));
  const auto& g = scene->library.gestures();
  for (int f = 1; f <= 40; ++f) {
    const FrameGesture fg = scene_gesture(*scene, f);
    const DatasetFrame d = dataset_frame(*scene->dataset, f);
    EXPECT_EQ(fg.to, d.to);
    if (fg.held) {  // the held end pose is the gesture's own pose
      const BonePose want = scene->hand.skeleton.solve(g[fg.to].pose);
      const BonePose got = scene_bones(*scene, f);
      for (int j = 0; j < kJointCount; ++j) EXPECT_NEAR((want.position[j] - got.position[j]).length(), 0, 1e-12);
    }
  }
  // "sequence" and "dataset" together are an error.
  std::ofstream(dir.file("both.json")) << R"({"hand": ")" << kModels << R"(hand-bones.glb", "gestures": ")" << kModels
                                       << R"(gestures.json", "sequence": {"gestures": ["one"]},
    "dataset": {"frames": 4}})";
  EXPECT_NE(error_of([&] { load_scene(dir.file("both.json")); }).find("/sequence"), std::string::npos);
}

// A data-set scene of the bone hand with `randomize` (and optional extra top-level keys), written to dir.
std::string write_dataset_scene(const testing::TempDir& dir, const std::string& randomize_section,
                                const std::string& extra = "") {
  std::ofstream(dir.file("scene.json")) << R"({"hand": ")" << kModels << R"(hand-bones.glb", "gestures": ")" << kModels
                                        << R"(gestures.json", "decoding": ")" << kModels << R"(decoding.json",
    "dataset": {"frames": 30, "seed": 3, "moving_fraction": 0.3}, )"
                                        << extra << R"("randomize": )" << randomize_section << R"(,
    "render": {"resolution": [16, 16], "spp": 1}})";
  return dir.file("scene.json");
}

TEST(Dataset, ProportionsScaleSegmentsAndTheBonesThatSpanThem) {
  const testing::TempDir dir("dataset-test");
  const auto scene = load_scene(write_dataset_scene(
      dir, R"({"seed": 9, "proportions": {"palm": [0.9, 1.1], "fingers": [0.85, 1.15], "segments": [0.95, 1.05]},
               "hand_scale": [0.9, 1.1], "wrist_deg": [-20, 20]})"));
  const auto& rest = scene->hand.skeleton.rest();
  double lo = 10, hi = 0;
  for (int f = 1; f <= 30; ++f) {
    const auto factors = segment_factors(*scene->randomize, f);
    const BonePose b = scene_bones(*scene, f);
    // The drawn hand scale: the wrist -> middle metacarpal base offset is never proportioned.
    const int mid = finger_first_joint(2);
    const double k = (b.position[mid] - b.position[kWrist]).length() / rest[mid].translation.length();
    for (int j = 1; j < kJointCount; ++j) {
      const int p = joint_parent(j);
      const double want = rest[j].translation.length() * factors[j] * k;
      EXPECT_NEAR((b.position[j] - b.position[p]).length(), want, 1e-12) << "frame " << f << " joint " << j;
      // The parent's bone mesh, posed by its (scaled) joint frame, reaches exactly the moved child joint:
      // the child's rest offset in the parent frame lands on the child's posed position.
      if (p != kWrist) {
        const Imath::V3d tip = rest[j].translation * b.world[p];
        EXPECT_NEAR((tip - b.position[j]).length(), 0, 1e-12) << "frame " << f << " joint " << j;
      }
      if (j == finger_first_joint(j < 5 ? 0 : (j - 5) / 5 + 1)) {
        EXPECT_EQ(factors[j], 1.0);  // a ray's base on the palm does not move
      } else {
        lo = std::min(lo, factors[j]);
        hi = std::max(hi, factors[j]);
        EXPECT_GE(factors[j], 0.85 * 0.95 - 1e-12);
        EXPECT_LE(factors[j], 1.15 * 1.05 + 1e-12);
      }
    }
  }
  EXPECT_LT(lo, 0.9);  // the draws cover their ranges
  EXPECT_GT(hi, 1.1);
  EXPECT_NE(segment_factors(*scene->randomize, 4), segment_factors(*scene->randomize, 5));
  EXPECT_EQ(segment_factors(*scene->randomize, 4), segment_factors(*scene->randomize, 4));
}

TEST(Dataset, BlackBodyColours) {
  const Imath::V3f d65 = blackbody_rgb(6504);  // near the sRGB white point
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(d65[c], 1.0, 0.06) << c;
  const Imath::V3f warm = blackbody_rgb(2700), cool = blackbody_rgb(12000);
  EXPECT_GT(warm.x, 1.5f * warm.z);
  EXPECT_GT(cool.z, 1.2f * cool.x);
  for (const Imath::V3f& c : {warm, cool, d65, blackbody_rgb(1667), blackbody_rgb(25000)})
    EXPECT_NEAR(0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z, 1.0, 1e-5);
}

TEST(Dataset, LookDrawsStayInTheirRangesAndAreReproducible) {
  const testing::TempDir dir("dataset-test");
  std::filesystem::create_directories(dir.file("env"));
  std::filesystem::copy_file(kModels + "sky-sun.exr", dir.file("env/b.exr"));
  std::filesystem::copy_file(kModels + "sky-sun.exr", dir.file("env/a.exr"));
  std::ofstream(dir.file("env/notes.txt")) << "not a map";
  const auto scene = load_scene(write_dataset_scene(
      dir, R"({"seed": 4, "materials": {"albedo": [[0.9, 0.7, 0.6], [0.3, 0.2, 0.1]], "roughness": [0.3, 0.6]},
               "backdrop": {"albedo": [[0.1, 0.2, 0.3], [0.5, 0.6, 0.9]]},
               "lights": {"key_azimuth_deg": [-60, -20], "key_elevation_deg": [10, 50], "temperature_k": [2500, 7500],
                          "intensity": [0.5, 1.5]},
               "environment": {"folder": "env", "rotation_deg": [0, 360], "strength": [0.2, 0.4]}})",
      R"("props": [{"gltf": ")" + kModels + R"(backdrop.glb"}], )"));
  ASSERT_TRUE(look_varies(*scene->randomize));
  ASSERT_EQ(scene->randomize->environment->maps.size(), 2u);  // .exr only, sorted
  EXPECT_EQ(std::filesystem::path(scene->randomize->environment->maps[0]).filename(), "a.exr");
  render::SceneGeometry base = scene_geometry(*scene);
  render::RenderParts base_parts = scene->render;
  make_studio_rig_explicit(base, base_parts);
  ASSERT_FALSE(base_parts.lights.use_studio_rig);
  ASSERT_EQ(base_parts.lights.areas.size(), 3u);
  std::set<std::string> maps;
  double az_lo = 1e9, az_hi = -1e9;
  for (int f = 1; f <= 40; ++f) {
    render::SceneGeometry g = base;
    render::RenderParts p = base_parts;
    randomized_look(*scene->randomize, f, g, p);
    int hand = 0, backdrop = 0;
    for (const render::MeshInstance& inst : g.instances) {
      const render::Material& m = g.materials[g.meshes[inst.mesh].material];
      const Imath::V3f c(m.base_color_factor.x, m.base_color_factor.y, m.base_color_factor.z);
      if (inst.joint >= 0) {
        ++hand;
        // On the tone line from the first colour to the second.
        const float t = (c.x - 0.9f) / (0.3f - 0.9f);
        EXPECT_GE(t, -1e-6f);
        EXPECT_LE(t, 1 + 1e-6f);
        EXPECT_NEAR(c.y, 0.7f + t * (0.2f - 0.7f), 1e-5);
        EXPECT_NEAR(c.z, 0.6f + t * (0.1f - 0.6f), 1e-5);
        EXPECT_GE(m.roughness_factor, 0.3f);
        EXPECT_LE(m.roughness_factor, 0.6f);
      } else if (!m.is_emissive()) {
        ++backdrop;
        EXPECT_GE(c.x, 0.1f - 1e-6f);
        EXPECT_LE(c.x, 0.5f + 1e-6f);
        EXPECT_GE(c.z, 0.3f - 1e-6f);
        EXPECT_LE(c.z, 0.9f + 1e-6f);
      }
    }
    EXPECT_GT(hand, 10);
    EXPECT_GT(backdrop, 0);
    const render::AreaLightDesc& key = p.lights.areas[0];
    ASSERT_EQ(key.name, "studio-key");
    const Imath::V3f rel = key.position - key.look_at;
    const Imath::V3f rel0 = base_parts.lights.areas[0].position - key.look_at;
    EXPECT_NEAR(rel.length(), rel0.length(), 1e-5);  // the key keeps its distance
    const double az = std::atan2(rel.x, rel.z) / kDegToRad, el = std::asin(rel.y / rel.length()) / kDegToRad;
    EXPECT_GE(az, -60 - 1e-3);
    EXPECT_LE(az, -20 + 1e-3);
    EXPECT_GE(el, 10 - 1e-3);
    EXPECT_LE(el, 50 + 1e-3);
    az_lo = std::min(az_lo, az);
    az_hi = std::max(az_hi, az);
    EXPECT_NEAR(0.2126 * key.color.x + 0.7152 * key.color.y + 0.0722 * key.color.z, 1.0, 1e-5);
    const float k = key.intensity / base_parts.lights.areas[0].intensity;
    EXPECT_GE(k, 0.5f - 1e-6f);
    EXPECT_LE(k, 1.5f + 1e-6f);
    EXPECT_NEAR(p.lights.areas[1].intensity / base_parts.lights.areas[1].intensity, k, 1e-5);  // the whole rig
    EXPECT_EQ(p.environment.type, render::EnvironmentDesc::Type::Map);
    maps.insert(p.environment.map_path);
    EXPECT_GE(p.environment.strength, 0.2f);
    EXPECT_LE(p.environment.strength, 0.4f);
    // The same frame draws the same look.
    render::SceneGeometry g2 = base;
    render::RenderParts p2 = base_parts;
    randomized_look(*scene->randomize, f, g2, p2);
    EXPECT_EQ(p2.lights.areas[0].position, key.position);
    EXPECT_EQ(p2.environment.rotation_deg, p.environment.rotation_deg);
    EXPECT_EQ(g2.materials[g2.meshes[g2.instances[0].mesh].material].base_color_factor,
              g.materials[g.meshes[g.instances[0].mesh].material].base_color_factor);
  }
  EXPECT_EQ(maps.size(), 2u);  // both maps are drawn
  EXPECT_LT(az_lo, -50);
  EXPECT_GT(az_hi, -30);
}

TEST(Dataset, BadLookAndProportionSections) {
  const auto err = [](const std::string& text) { return error_of([&] { randomize(text); }); };
  EXPECT_NE(err(R"({"proportions": {"palm": [1.3, 1.4]}})").find("/proportions/palm/0"), std::string::npos);
  EXPECT_NE(err(R"({"proportions": {"fingers": [1.1, 0.9]}})").find("reversed"), std::string::npos);
  EXPECT_NE(err(R"({"proportions": {"thumb": [0.9, 1.1]}})").find("thumb"), std::string::npos);
  EXPECT_NE(err(R"({"materials": {"albedo": [[0.9, 0.7, 1.6], [0.3, 0.2, 0.1]]}})").find("/materials/albedo/0"),
            std::string::npos);
  EXPECT_NE(err(R"({"materials": {"albedo": [[0.9, 0.7, 0.6]]}})").find("/materials/albedo"), std::string::npos);
  EXPECT_NE(err(R"({"materials": {"roughness": [0.8, 0.2]}})").find("reversed"), std::string::npos);
  EXPECT_NE(err(R"({"backdrop": {"colour": [[0, 0, 0], [1, 1, 1]]}})").find("colour"), std::string::npos);
  EXPECT_NE(err(R"({"lights": {"temperature_k": [9000, 3000]}})").find("/lights/temperature_k"), std::string::npos);
  EXPECT_NE(err(R"({"lights": {"intensity": [-1, 2]}})").find("/lights/intensity/0"), std::string::npos);
  EXPECT_NE(err(R"({"lights": {"key_size": [1, 2]}})").find("key_size"), std::string::npos);
  EXPECT_NE(err(R"({"environment": {"rotation_deg": [0, 90]}})").find("folder"), std::string::npos);

  const testing::TempDir dir("dataset-test");
  std::filesystem::create_directories(dir.file("empty"));
  std::ofstream(dir.file("empty/readme.txt")) << "no maps here";
  const std::string empty =
      error_of([&] { load_scene(write_dataset_scene(dir, R"({"environment": {"folder": "empty"}})")); });
  EXPECT_NE(empty.find("/randomize/environment/folder"), std::string::npos) << empty;
  EXPECT_NE(empty.find("no .exr or .hdr"), std::string::npos) << empty;
  EXPECT_NE(error_of([&] {
              load_scene(write_dataset_scene(dir, R"({"environment": {"folder": "missing"}})"));
            }).find("/randomize/environment/folder"),
            std::string::npos);
  const std::string lights = error_of([&] {
    load_scene(write_dataset_scene(dir, R"({"lights": {"intensity": [0.5, 1]}})",
                                   R"("lights": [{"type": "point", "position": [0, 1, 1], "intensity": 2}], )"));
  });
  EXPECT_NE(lights.find("/randomize/lights"), std::string::npos) << lights;
}

}  // namespace
}  // namespace gt::pipeline
