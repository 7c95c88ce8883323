// Loading the scene file's non-render parts: hand model, gesture library, sequence, props, output.
// Errors name the scene file and JSON pointer, or the referenced file and its own field.
#include "io/scene_file.h"

#include "common/input_error.h"
#include "io/gltf_scene.h"
#include "motion/json_file.h"

#include <tiny_gltf.h>

#include <cmath>
#include <filesystem>
#include <numbers>

namespace gt::io {
namespace fs = std::filesystem;

std::string resolve_relative(const std::string& file, const std::string& relative) {
  const fs::path p(relative);
  if (p.is_absolute()) return p.lexically_normal().string();
  return (fs::path(file).parent_path() / p).lexically_normal().string();
}

namespace {

std::string require_string(const nlohmann::json& obj, const char* key, const std::string& file,
                           const std::string& ptr) {
  if (!obj.contains(key)) throw InputError(file, ptr + "/" + key, "missing (expected a path string)");
  if (!obj[key].is_string() || obj[key].get<std::string>().empty())
    throw InputError(file, ptr + "/" + key, "expected a non-empty string");
  return obj[key].get<std::string>();
}

Imath::V3d read_vec3(const nlohmann::json& v, const std::string& file, const std::string& ptr) {
  if (!v.is_array() || v.size() != 3) throw InputError(file, ptr, "expected an array of 3 numbers");
  Imath::V3d out;
  for (int i = 0; i < 3; ++i) {
    if (!v[i].is_number()) throw InputError(file, ptr + "/" + std::to_string(i), "expected a number");
    out[i] = v[i].get<double>();
    if (!std::isfinite(out[i])) throw InputError(file, ptr + "/" + std::to_string(i), "not finite");
  }
  return out;
}

OutputSettings parse_output(const nlohmann::json& doc, const std::string& file) {
  OutputSettings o;
  if (!doc.contains("output")) return o;
  const auto& j = doc["output"];
  const std::string p = "/output";
  if (!j.is_object()) throw InputError(file, p, "expected an object");
  reject_unknown_keys(j, {"folder", "name", "format", "png_bits", "view", "exposure", "compression", "labels", "noise_aovs"}, file, p);
  if (j.contains("folder")) o.folder = resolve_relative(file, require_string(j, "folder", file, p));
  if (j.contains("name")) o.name = require_string(j, "name", file, p);
  if (o.name.find('/') != std::string::npos) throw InputError(file, p + "/name", "a file name, not a path");
  if (j.contains("format")) {
    o.format = require_string(j, "format", file, p);
    if (o.format != "exr" && o.format != "png") throw InputError(file, p + "/format", "expected \"exr\" or \"png\"");
  }
  if (j.contains("png_bits")) {
    if (!j["png_bits"].is_number_integer() || (j["png_bits"] != 8 && j["png_bits"] != 16))
      throw InputError(file, p + "/png_bits", "expected 8 or 16");
    o.png_bits = j["png_bits"].get<int>();
  }
  if (j.contains("view")) {
    o.view = require_string(j, "view", file, p);
    if (o.view != "srgb" && o.view != "filmic") throw InputError(file, p + "/view", "expected \"srgb\" or \"filmic\"");
  }
  if (j.contains("exposure")) {
    if (!j["exposure"].is_number() || !std::isfinite(j["exposure"].get<double>()))
      throw InputError(file, p + "/exposure", "expected a number of stops");
    o.exposure = j["exposure"].get<double>();
  }
  if (j.contains("compression")) {
    o.compression = require_string(j, "compression", file, p);
    if (o.compression != "zip" && o.compression != "dwaa" && o.compression != "none")
      throw InputError(file, p + "/compression", "expected \"zip\", \"dwaa\" or \"none\"");
  }
  if (j.contains("labels")) {
    if (!j["labels"].is_boolean()) throw InputError(file, p + "/labels", "expected true or false");
    o.burn_labels = j["labels"].get<bool>();
  }
  if (j.contains("noise_aovs")) {
    if (!j["noise_aovs"].is_boolean()) throw InputError(file, p + "/noise_aovs", "expected true or false");
    o.noise_aovs = j["noise_aovs"].get<bool>();
  }
  return o;
}

}  // namespace

Imath::M44d parse_placement(const nlohmann::json& j, const std::string& file, const std::string& ptr) {
  reject_unknown_keys(j, {"gltf", "translation", "rotation_deg", "scale"}, file, ptr);
  Imath::M44d s, r, t;
  if (j.contains("scale")) {
    if (!j["scale"].is_number() || !(j["scale"].get<double>() > 0) || !std::isfinite(j["scale"].get<double>()))
      throw InputError(file, ptr + "/scale", "expected a positive number");
    const double k = j["scale"].get<double>();
    s.setScale(Imath::V3d(k, k, k));
  }
  if (j.contains("rotation_deg")) {
    const Imath::V3d e = read_vec3(j["rotation_deg"], file, ptr + "/rotation_deg") * (std::numbers::pi / 180.0);
    r.setEulerAngles(e);
  }
  if (j.contains("translation")) t.setTranslation(read_vec3(j["translation"], file, ptr + "/translation"));
  return s * r * t;
}

std::unique_ptr<Scene> load_scene(const std::string& path) {
  auto scene = std::make_unique<Scene>();
  scene->path = path;
  scene->doc = read_json_file(path);
  const auto& doc = scene->doc;
  if (!doc.is_object()) throw InputError(path, "/", "expected a scene object");
  reject_unknown_keys(doc,
                      {"description", "hand", "gestures", "decoding", "sequence", "props", "camera", "lights",
                       "environment", "render", "output"},
                      path, "");
  scene->hand_path = resolve_relative(path, require_string(doc, "hand", path, ""));
  scene->gestures_path = resolve_relative(path, require_string(doc, "gestures", path, ""));
  if (doc.contains("decoding")) scene->decoding_path = resolve_relative(path, require_string(doc, "decoding", path, ""));

  const tinygltf::Model model = load_gltf_model(scene->hand_path);
  scene->hand = skeleton_from_gltf(model, scene->hand_path);
  scene->library = motion::load_gesture_library(scene->gestures_path);
  if (!doc.contains("sequence")) throw InputError(path, "/sequence", "missing (expected the gesture sequence)");
  scene->sequence = motion::parse_sequence(doc["sequence"], scene->library, path, "/sequence");

  if (doc.contains("props")) {
    const auto& props = doc["props"];
    if (!props.is_array()) throw InputError(path, "/props", "expected an array of {\"gltf\": path, ...}");
    for (size_t i = 0; i < props.size(); ++i) {
      const std::string p = "/props/" + std::to_string(i);
      if (!props[i].is_object()) throw InputError(path, p, "expected {\"gltf\": path, \"translation\": [...]}");
      PropRef ref;
      ref.path = resolve_relative(path, require_string(props[i], "gltf", path, p));
      if (!fs::exists(ref.path)) throw InputError(path, p + "/gltf", "file not found: " + ref.path);
      ref.transform = parse_placement(props[i], path, p);
      scene->props.push_back(ref);
    }
  }
  scene->output = parse_output(doc, path);
  return scene;
}

}  // namespace gt::io
