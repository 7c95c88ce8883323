// Parses the render sections of a scene file (README "Scene file"): "camera", "lights", "environment",
// "render", with full validation. Every error is an InputError(scene file, JSON pointer, what was
// expected); unknown keys are rejected with the list of allowed keys. Paths resolve against the scene file.
#pragma once

#include "render/render_settings.h"

#include <nlohmann/json_fwd.hpp>

#include <string>

namespace gt::io {

using RenderSceneParts = render::RenderParts;

// scene: the whole scene document; scene_path: its file (for messages and relative paths).
// Missing sections take defaults (render_settings.h); "lights" missing (or "studio") = the studio rig.
render::RenderParts parse_render_parts(const nlohmann::json& scene, const std::string& scene_path);

}  // namespace gt::io
