// Render sections of the scene file: values land in RenderParts, and every kind of bad input is an
// InputError naming the scene file and the JSON pointer of the offending field.
#include "common/input_error.h"
#include "pipeline/render_sections.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace gt::pipeline {
namespace {

using nlohmann::json;
const std::string kScene = "/tmp/scenes/test.scene.json";

// Parses and returns the InputError's "where", or "" if it parsed.
std::string error_at(const json& j) {
  try {
    parse_render_parts(j, kScene);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), kScene);
    return e.where();
  }
  return "";
}

TEST(RenderSceneJson, DefaultsWithoutSections) {
  const render::RenderParts p = parse_render_parts(json::object(), kScene);
  EXPECT_TRUE(p.lights.use_studio_rig);
  EXPECT_FALSE(p.environment_given);
  EXPECT_EQ(p.settings.width, 960);
  EXPECT_EQ(p.camera.fov_deg, 35.0);
}

TEST(RenderSceneJson, ParsesAllSections) {
  const json j = json::parse(R"({
    "camera": {"position": [0, 0.12, 0.45], "look_at": [0, 0.09, 0], "fov_deg": 30, "f_stop": 2.8, "focus_m": 0.4},
    "lights": [
      {"type": "point", "position": [1, 2, 3], "intensity": 10, "color": [1, 0.5, 0.25], "range": 5},
      {"type": "spot", "position": [0, 1, 0], "look_at": [0, 0, 0], "intensity": 3, "inner_cone_deg": 10,
       "outer_cone_deg": 30},
      {"type": "directional", "direction": [0, -2, 0], "intensity": 2},
      {"type": "area", "position": [0, 1, 1], "look_at": [0, 0, 0], "size": [0.5, 0.25], "intensity": 4,
       "visible_to_camera": true},
      {"type": "dome", "color": [0.1, 0.2, 0.3], "strength": 2}
    ],
    "render": {"resolution": [320, 200], "spp": 4, "max_depth": 3, "seed": 9, "shutter": 0.25, "motion_steps": 3,
               "filter": "gaussian", "clamp": 10, "transparent": true, "material_override": "white-clay",
               "studio_backdrop": false, "indirect_samples": 3, "sky_samples": 16, "hand_radius_px": 2}
  })");
  const render::RenderParts p = parse_render_parts(j, kScene);
  EXPECT_DOUBLE_EQ(p.camera.f_stop, 2.8);
  EXPECT_FALSE(p.lights.use_studio_rig);
  ASSERT_EQ(p.lights.punctual.size(), 3u);
  EXPECT_EQ(p.lights.punctual[1].type, render::PunctualLight::Type::Spot);
  EXPECT_NEAR(p.lights.punctual[1].direction.y, -1.0f, 1e-6f);
  EXPECT_NEAR(p.lights.punctual[1].outer_cone_rad, 30 * M_PI / 180, 1e-6);
  EXPECT_NEAR(p.lights.punctual[2].direction.y, -1.0f, 1e-6f);
  ASSERT_EQ(p.lights.areas.size(), 1u);
  EXPECT_TRUE(p.lights.areas[0].visible_to_camera);
  EXPECT_TRUE(p.environment_given);
  EXPECT_FLOAT_EQ(p.environment.strength, 2.0f);
  EXPECT_EQ(p.settings.width, 320);
  EXPECT_EQ(p.settings.motion_steps, 3);
  EXPECT_EQ(p.settings.filter, render::PixelFilter::Gaussian);
  EXPECT_FLOAT_EQ(p.settings.clamp, 10.0f);
  EXPECT_TRUE(p.settings.transparent);
  EXPECT_EQ(p.settings.material_override, render::MaterialOverride::kWhiteClay);
  EXPECT_FALSE(p.lights.studio_backdrop);
  EXPECT_EQ(p.settings.indirect_samples, 3);
  EXPECT_EQ(p.settings.sky_samples, 16);
  EXPECT_EQ(p.settings.hand_radius_px, 2);
}

TEST(RenderSceneJson, EnvironmentMapResolvesAgainstSceneFile) {
  std::filesystem::create_directories("/tmp/scenes/maps");
  std::ofstream("/tmp/scenes/maps/sky.exr") << "x";
  const render::RenderParts p = parse_render_parts(
      json::parse(R"({"environment": {"map": "maps/sky.exr", "strength": 0.5, "rotation_deg": 90}})"), kScene);
  EXPECT_EQ(p.environment.type, render::EnvironmentDesc::Type::Map);
  EXPECT_EQ(std::filesystem::path(p.environment.map_path), std::filesystem::path("/tmp/scenes/maps/sky.exr"));
  EXPECT_EQ(error_at(json::parse(R"({"environment": {"map": "maps/missing.exr"}})")), "/environment/map");
  std::filesystem::remove_all("/tmp/scenes/maps");
}

TEST(RenderSceneJson, ErrorsNameTheField) {
  EXPECT_EQ(error_at(json::parse(R"({"camera": {"fov_deg": "wide"}})")), "/camera/fov_deg");
  EXPECT_EQ(error_at(json::parse(R"({"camera": {"fov_deg": 0}})")), "/camera/fov_deg");
  EXPECT_EQ(error_at(json::parse(R"({"camera": {"fov": 30}})")), "/camera/fov");
  EXPECT_EQ(error_at(json::parse(R"({"camera": {"position": [0, 0]}})")), "/camera/position");
  EXPECT_EQ(error_at(json::parse(R"({"camera": {"position": [0, 0, 0], "look_at": [0, 0, 0]}})")), "/camera/look_at");
  EXPECT_EQ(error_at(json::parse(R"({"camera": {"gltf_camera": "cam", "fov_deg": 30}})")), "/camera/fov_deg");
  EXPECT_EQ(error_at(json::parse(R"({"render": {"spp": 0}})")), "/render/spp");
  EXPECT_EQ(error_at(json::parse(R"({"render": {"spp": 2.5}})")), "/render/spp");
  EXPECT_EQ(error_at(json::parse(R"({"render": {"resolution": [640]}})")), "/render/resolution");
  EXPECT_EQ(error_at(json::parse(R"({"render": {"resolution": [640, -1]}})")), "/render/resolution/1");
  EXPECT_EQ(error_at(json::parse(R"({"render": {"filter": "box"}})")), "/render/filter");
  EXPECT_EQ(error_at(json::parse(R"({"render": {"shutter": 1.5}})")), "/render/shutter");
  EXPECT_EQ(error_at(json::parse(R"({"render": {"material_override": "chrome"}})")), "/render/material_override");
  EXPECT_EQ(error_at(json::parse(R"({"render": {"samples": 4}})")), "/render/samples");
  EXPECT_EQ(error_at(json::parse(R"({"render": {"indirect_samples": 0}})")), "/render/indirect_samples");
  EXPECT_EQ(error_at(json::parse(R"({"render": {"indirect_samples": 17}})")), "/render/indirect_samples");
  EXPECT_EQ(error_at(json::parse(R"({"render": {"sky_samples": 0}})")), "/render/sky_samples");
  EXPECT_EQ(error_at(json::parse(R"({"render": {"sky_samples": 65}})")), "/render/sky_samples");
  EXPECT_EQ(error_at(json::parse(R"({"render": {"hand_radius_px": 17}})")), "/render/hand_radius_px");
  EXPECT_EQ(error_at(json::parse(R"({"lights": {"type": "point"}})")), "/lights");
  EXPECT_EQ(error_at(json::parse(R"({"lights": [{"type": "laser"}]})")), "/lights/0/type");
  EXPECT_EQ(error_at(json::parse(R"({"lights": [{"type": "point", "position": [0, 0, 0]}]})")), "/lights/0/intensity");
  EXPECT_EQ(error_at(json::parse(R"({"lights": [{"type": "point", "position": [0, 0, 0], "intensity": -1}]})")),
            "/lights/0/intensity");
  EXPECT_EQ(error_at(json::parse(R"({"lights": [{"type": "spot", "position": [0, 1, 0], "direction": [0, -1, 0],
             "intensity": 1, "inner_cone_deg": 40, "outer_cone_deg": 30}]})")),
            "/lights/0/inner_cone_deg");
  EXPECT_EQ(error_at(json::parse(R"({"lights": [{"type": "directional", "direction": [0, 0, 0], "intensity": 1}]})")),
            "/lights/0/direction");
  EXPECT_EQ(error_at(json::parse(R"({"lights": [{"type": "area", "position": [0, 1, 0], "look_at": [0, 0, 0],
             "size": [0, 1], "intensity": 1}]})")),
            "/lights/0/size/0");
  EXPECT_EQ(error_at(json::parse(R"({"environment": {"color": [1, 1, 1]}, "lights": [{"type": "dome"}]})")),
            "/lights/0");
  EXPECT_EQ(error_at(json::parse(R"({"environment": {"color": [1, -1, 1]}})")), "/environment/color/1");
  EXPECT_EQ(error_at(json::parse(R"({"environment": {"colour": [1, 1, 1]}})")), "/environment/colour");
  // NaN cannot be written in JSON text, but a document built in code can hold one.
  json nan_doc = {{"camera", {{"fov_deg", std::nan("")}}}};
  EXPECT_EQ(error_at(nan_doc), "/camera/fov_deg");
  // The message lists what is allowed.
  try {
    parse_render_parts(json::parse(R"({"render": {"samples": 4}})"), kScene);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("allowed: resolution, spp"), std::string::npos) << e.what();
  }
}

TEST(RenderSceneJson, EmptyLightsMeansNoRigAndStudioStringMeansRig) {
  EXPECT_FALSE(parse_render_parts(json::parse(R"({"lights": []})"), kScene).lights.use_studio_rig);
  EXPECT_TRUE(parse_render_parts(json::parse(R"({"lights": "studio"})"), kScene).lights.use_studio_rig);
}

}  // namespace
}  // namespace gt::pipeline
