// Loading a scene file: the whole document is read first (one root object tracks every key; the render
// sections are read by pipeline/render_sections), then each file it names is loaded exactly once.
// Errors name the scene file and JSON pointer, or the referenced file and its own field.
#include "pipeline/scene_file.h"

#include "common/input_error.h"
#include "common/json_reader.h"
#include "common/math.h"
#include "formats/gltf_file.h"
#include "pipeline/render_sections.h"

#include <filesystem>

namespace gt::pipeline {
namespace fs = std::filesystem;

std::string resolve_relative(const std::string& file, const std::string& relative) {
  const fs::path p(relative);
  if (p.is_absolute()) return p.lexically_normal().string();
  return (fs::path(file).parent_path() / p).lexically_normal().string();
}

namespace {

std::string path_string(const json::Value& v) { return v.nonempty_string("a non-empty path string"); }

OutputSettings parse_output(const json::Value& v) {
  OutputSettings o;
  json::Object j(v);
  const auto folder = j.find("folder"), name = j.find("name"), format = j.find("format"), bits = j.find("png_bits");
  const auto view = j.find("view"), exposure = j.find("exposure"), compression = j.find("compression");
  const auto labels = j.find("labels"), noise = j.find("noise_aovs");
  const auto denoise = j.find("denoise"), denoise_features = j.find("denoise_features");
  j.finish();
  if (folder) o.folder = resolve_relative(v.file(), path_string(*folder));
  if (name) {
    o.name = name->nonempty_string("a file name pattern such as \"frame.####\"");
    if (o.name.find('/') != std::string::npos) name->fail("a file name, not a path");
  }
  if (format) o.format = format->choice(formats::kImageFormatNames);
  if (bits) {
    if (!bits->raw().is_number_integer() || (bits->raw() != 8 && bits->raw() != 16)) bits->fail("expected 8 or 16");
    o.png_bits = static_cast<int>(bits->integer(8, 16));
  }
  if (view) o.view = view->choice(formats::kViewTransformNames);
  if (exposure) o.exposure = exposure->number();
  if (compression) o.compression = compression->choice(formats::kExrCompressionNames);
  if (labels) o.burn_labels = labels->boolean();
  if (noise) o.noise_aovs = noise->boolean();
  if (denoise) o.denoise = denoise->boolean();
  if (denoise_features) o.denoise_features = denoise_features->boolean();
  return o;
}

}  // namespace

Imath::M44d parse_placement(json::Object& j) {
  const auto scale = j.find("scale"), rotation = j.find("rotation_deg"), translation = j.find("translation");
  j.finish();
  Imath::M44d s, r, t;
  if (scale) {
    const double k = scale->number(json::Range::open_closed(0, std::numeric_limits<double>::max()));
    s.setScale(Imath::V3d(k, k, k));
  }
  if (rotation) r.setEulerAngles(rotation->vec3() * kDegToRad);
  if (translation) t.setTranslation(translation->vec3());
  return s * r * t;
}

std::unique_ptr<Scene> load_scene(const std::string& path) {
  auto scene = std::make_unique<Scene>();
  scene->path = path;
  const nlohmann::json doc = json::read_file(path);
  const json::Value rv = json::root(doc, path);
  if (!rv.is_object()) rv.fail("expected a scene object");
  json::Object root(rv);
  root.allow({"description"});

  // 1. The whole document: names, paths and values, no file opened yet.
  scene->hand_path = resolve_relative(path, path_string(root.at("hand", "the hand model glTF path")));
  scene->gestures_path = resolve_relative(path, path_string(root.at("gestures", "the gesture library path")));
  if (const auto d = root.find("decoding")) scene->decoding_path = resolve_relative(path, path_string(*d));
  const json::Value sequence = root.at("sequence", "the gesture sequence");
  if (const auto pv = root.find("props")) {
    if (!pv->is_array()) pv->fail("expected an array of {\"gltf\": path, ...}");
    const json::Array props(*pv);
    for (size_t i = 0; i < props.size(); ++i) {
      const json::Value item = props[i];
      if (!item.is_object()) item.fail("expected {\"gltf\": path, \"translation\": [...]}");
      json::Object o(item);
      const json::Value gltf = o.at("gltf", "a path string");
      Prop prop;
      prop.path = resolve_relative(path, path_string(gltf));
      prop.transform = parse_placement(o);
      if (!fs::exists(prop.path)) gltf.fail("file not found: " + prop.path);
      scene->props.push_back(std::move(prop));
    }
  }
  if (const auto o = root.find("output")) scene->output = parse_output(*o);
  parse_render_sections(root, scene->render);
  root.finish();

  // 2. The files it names, each read once.
  scene->hand_model = formats::load_gltf_model(scene->hand_path);
  scene->hand = formats::skeleton_from_gltf(scene->hand_model, scene->hand_path);
  scene->library = motion::load_gesture_library(scene->gestures_path);
  scene->sequence = motion::parse_sequence(sequence, scene->library);
  if (!scene->decoding_path.empty()) scene->decoding = decode::load_decoding_library(scene->decoding_path);
  for (Prop& p : scene->props) p.model = formats::load_gltf_model(p.path);
  return scene;
}

}  // namespace gt::pipeline
