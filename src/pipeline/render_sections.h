// The render sections of a scene file (README "Scene file"): "camera", "lights", "environment" and
// "render", read through the one JSON reader (common/json_reader.h): every error is InputError(scene
// file, JSON pointer, what was expected), unknown keys name the allowed ones. Paths resolve against the
// scene file.
#pragma once

#include "common/json_reader.h"
#include "render/render_settings.h"

#include <nlohmann/json.hpp>

#include <string>

namespace gt::pipeline {

// Reads the four sections from the scene's root object (which tracks them as known keys). Missing
// sections take defaults (render_settings.h); "lights" missing (or "studio") = the studio rig.
void parse_render_sections(json::Object& scene, render::RenderParts& parts);

// The same from a whole document, other keys ignored (tests, tools).
render::RenderParts parse_render_parts(const nlohmann::json& scene, const std::string& scene_path);

}  // namespace gt::pipeline
